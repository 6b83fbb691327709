#include "mast/fitting/traffic_data/ngsim_reader.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <stdexcept>
#include <vector>

#include "mast/common/csv_fields.hpp"
#include "mast/common/text.hpp"
#include "mast/fitting/traffic_data/row_fields.hpp"

namespace mast::fitting {
namespace {

using common::at_line;
using common::shortest;

enum Col { kId, kFrame, kX, kY, kLength, kWidth, kClass, kNumCols };
constexpr const char* kColNames[kNumCols] = {"Vehicle_ID", "Frame_ID", "Local_X", "Local_Y",
                                             "v_length",   "v_Width",  "v_Class"};
// The columns of the original release, which has no header line.
const std::vector<std::string> kClassicColumns = {
    "Vehicle_ID", "Frame_ID", "Total_Frames", "Global_Time", "Local_X",   "Local_Y",
    "Global_X",   "Global_Y", "v_Length",     "v_Width",     "v_Class",   "v_Vel",
    "v_Acc",      "Lane_ID",  "Preceding",    "Following",   "Space_Headway", "Time_Headway"};

bool same_name(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char p, char q) {
           return std::tolower(static_cast<unsigned char>(p)) == std::tolower(static_cast<unsigned char>(q));
         });
}

std::size_t find_column(const std::vector<std::string>& names, std::string_view name) {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (same_name(names[i], name)) return i;
  return std::string::npos;
}

struct Row {
  long long frame = 0;
  double x_ft = 0, y_front_ft = 0;
  std::size_t line = 0;
};

struct Vehicle {
  std::vector<Row> rows;
  double length_ft = 0, width_ft = 0;
  int cls = 0;
};

void check_options(const NgsimOptions& o, const std::string& source) {
  if (!std::isfinite(o.frame_rate) || !(o.frame_rate > 0)) {
    throw std::invalid_argument(source + ": NGSIM option frame_rate = " + shortest(o.frame_rate) +
                                " Hz must be finite and > 0");
  }
  if (std::isnan(o.t_min) || std::isnan(o.t_max) || !(o.t_min <= o.t_max)) {
    throw std::invalid_argument(source + ": NGSIM options t_min = " + shortest(o.t_min) + " s, t_max = " +
                                shortest(o.t_max) + " s: need t_min <= t_max");
  }
  for (int c : o.vehicle_classes) {
    if (c < 0) {
      throw std::invalid_argument(source + ": NGSIM option vehicle_classes: " + std::to_string(c) +
                                  " is not a class >= 0");
    }
  }
}

}  // namespace

TrajectorySet parse_ngsim(std::istream& in, const std::string& source, const NgsimOptions& options) {
  check_options(options, source);
  std::vector<std::string> names;  // the header's spelling, for messages
  std::size_t header_line = 0;
  bool have_header = false, comma = true;
  std::size_t index[kNumCols];
  std::size_t location_col = std::string::npos;
  std::set<std::string> locations, kept_locations;
  std::map<int, Vehicle> vehicles;
  Vehicle* last = nullptr;  // rows of one vehicle usually follow each other
  int last_id = 0;
  const std::vector<std::string> required(std::begin(kColNames), std::end(kColNames));

  const auto data_row = [&](const std::vector<std::string>& fields, std::size_t line_no) {
    if (fields.size() != names.size()) {
      throw std::invalid_argument(at_line(source, line_no) + std::to_string(fields.size()) +
                                  " fields, header has " + std::to_string(names.size()));
    }
    const RowFields f(fields, names, source, line_no);
    if (location_col != std::string::npos) {
      const std::string& loc = f.text(location_col);
      locations.insert(loc);
      if (!options.location.empty() && loc != options.location) return;
      kept_locations.insert(loc);
    }
    const int id = static_cast<int>(f.integer(index[kId], std::numeric_limits<int>::min()));
    Row row;
    row.frame = f.integer(index[kFrame], 0);
    row.x_ft = f.number(index[kX]);
    row.y_front_ft = f.number(index[kY]);
    row.line = line_no;
    const double length = f.positive(index[kLength], "ft");
    const double width = f.positive(index[kWidth], "ft");
    const int cls = static_cast<int>(f.integer(index[kClass], 0));
    const double t = static_cast<double>(row.frame) / options.frame_rate;
    if (t < options.t_min || t > options.t_max) return;
    if (!options.vehicle_classes.empty() &&
        std::find(options.vehicle_classes.begin(), options.vehicle_classes.end(), cls) ==
            options.vehicle_classes.end()) {
      return;
    }
    if (last == nullptr || last_id != id) {
      last = &vehicles[id];
      last_id = id;
    }
    if (last->rows.empty()) {
      last->length_ft = length, last->width_ft = width, last->cls = cls;
    }
    last->rows.push_back(row);
  };

  common::for_each_stream_line(in, [&](std::string_view line, std::size_t line_no) {
    if (common::is_blank(line)) return;
    if (!have_header) {
      have_header = true;
      header_line = line_no;
      comma = line.find(',') != std::string_view::npos;
      auto fields = comma ? common::split_csv(line, source, line_no) : common::split_whitespace(line);
      double first = 0;
      std::string head = fields.empty() ? std::string() : fields.front();
      if (head.rfind("\xEF\xBB\xBF", 0) == 0) head.erase(0, 3);
      const bool numeric = common::parse_number(head, first);
      if (!numeric) {
        // Through CsvHeader for its checks (byte order mark, a name given twice).
        names = common::CsvHeader(std::move(fields), source, line_no).names();
      } else {
        names = kClassicColumns;
      }
      for (int c = 0; c < kNumCols; ++c) {
        index[c] = find_column(names, kColNames[c]);
        if (index[c] == std::string::npos) {
          throw std::invalid_argument(at_line(source, line_no) + common::missing_column(kColNames[c], names, required));
        }
      }
      location_col = find_column(names, "Location");
      if (!numeric) return;
      data_row(fields, line_no);
      return;
    }
    data_row(comma ? common::split_csv(line, source, line_no) : common::split_whitespace(line), line_no);
  });
  if (!have_header) throw std::invalid_argument(source + ": empty file, expected an NGSIM header line");

  const auto location_list = [&] { return common::join(std::vector<std::string>(locations.begin(), locations.end())); };
  if (!options.location.empty()) {
    if (location_col == std::string::npos) {
      throw std::invalid_argument(at_line(source, header_line) + "no column 'Location' to select location '" +
                                  options.location + "' (header: " + common::join(names) + ")");
    }
    if (kept_locations.empty()) {
      throw std::invalid_argument(at_line(source, header_line) + "column 'Location': no row of location '" +
                                  options.location + "' (locations: " + location_list() + ")");
    }
  } else if (kept_locations.size() > 1) {
    throw std::invalid_argument(at_line(source, header_line) + "column 'Location': rows of " +
                                std::to_string(kept_locations.size()) + " locations (" + location_list() +
                                "), whose Vehicle_IDs are unrelated; choose one with the option location");
  }

  TrajectorySet set;
  set.source = source;
  set.class_names = {"unknown", "motorcycle", "car", "truck"};
  for (auto& [id, v] : vehicles) {
    std::stable_sort(v.rows.begin(), v.rows.end(), [](const Row& a, const Row& b) { return a.frame < b.frame; });
    for (std::size_t i = 1; i < v.rows.size(); ++i) {
      if (v.rows[i].frame == v.rows[i - 1].frame) {
        const std::size_t a = std::min(v.rows[i - 1].line, v.rows[i].line);
        const std::size_t b = std::max(v.rows[i - 1].line, v.rows[i].line);
        throw std::invalid_argument(at_line(source, b) + "column '" + names[index[kFrame]] + "': vehicle " +
                                    std::to_string(id) + " has frame " + std::to_string(v.rows[i].frame) +
                                    " twice, on lines " + std::to_string(a) + " and " + std::to_string(b));
      }
    }
    if (v.rows.size() < 2) continue;
    VehicleTrajectory out;
    out.id = id;
    out.length = v.length_ft * kFootInMetres;
    out.width = v.width_ft * kFootInMetres;
    out.vehicle_class = v.cls;
    for (const Row& r : v.rows) {
      out.t.push_back(static_cast<double>(r.frame) / options.frame_rate);
      out.x.push_back(r.x_ft * kFootInMetres);
      out.y.push_back((r.y_front_ft - v.length_ft / 2) * kFootInMetres);
      out.line.push_back(r.line);
    }
    set.vehicles.push_back(std::move(out));
  }
  if (set.vehicles.empty()) {
    std::string classes = "every class";
    if (!options.vehicle_classes.empty()) classes = "classes " + common::join(options.vehicle_classes);
    throw std::invalid_argument(at_line(source, header_line) + "no vehicle with 2 or more samples" +
                                (options.location.empty() ? std::string() : " of location '" + options.location + "'") +
                                " with t in [" + shortest(options.t_min) + ", " + shortest(options.t_max) +
                                "] s and " + classes);
  }
  estimate_velocities(set);
  return set;
}

TrajectorySet read_ngsim(const std::filesystem::path& file, const NgsimOptions& options) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::invalid_argument(file.string() + ": cannot open NGSIM trajectory file");
  return parse_ngsim(in, file.string(), options);
}

}  // namespace mast::fitting
