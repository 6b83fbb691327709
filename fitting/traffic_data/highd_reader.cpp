#include "mast/fitting/traffic_data/highd_reader.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <stdexcept>
#include <vector>

#include "mast/common/csv_fields.hpp"
#include "mast/common/text.hpp"
#include "mast/fitting/traffic_data/row_fields.hpp"

namespace mast::fitting {
namespace {

using common::at_line;
using common::shortest;

// Calls row(fields, indices of `columns`) for every data row of a headed CSV file, line by line.
void read_headed(const std::filesystem::path& file, const std::string& missing_hint,
                 const std::vector<std::string>& columns,
                 const std::function<void(const RowFields&, const std::vector<std::size_t>&)>& row,
                 std::size_t* header_line = nullptr) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::invalid_argument(file.string() + ": cannot open " + missing_hint);
  const std::string source = file.string();
  common::CsvHeader header;
  std::vector<std::size_t> index;
  common::for_each_stream_line(in, [&](std::string_view line, std::size_t line_no) {
    if (common::is_blank(line)) return;
    auto fields = common::split_csv(line, source, line_no);
    if (header.line() == 0) {
      header = common::CsvHeader(std::move(fields), source, line_no);
      for (const auto& c : columns) index.push_back(header.require(c, columns));
      if (header_line) *header_line = line_no;
      return;
    }
    if (fields.size() != header.size()) {
      throw std::invalid_argument(at_line(source, line_no) + std::to_string(fields.size()) +
                                  " fields, header has " + std::to_string(header.size()));
    }
    row(RowFields(fields, header.names(), source, line_no), index);
  });
  if (header.line() == 0) throw std::invalid_argument(source + ": empty file, expected a header line");
}

std::vector<double> lane_markings(const RowFields& f, std::size_t c) {
  std::vector<double> out;
  const std::string& s = f.text(c);
  std::size_t b = 0;
  bool ok = true;
  while (ok) {
    const std::size_t e = s.find(';', b);
    const auto part = common::trim(std::string_view(s).substr(b, e == std::string::npos ? std::string::npos : e - b));
    double v = 0;
    ok = common::parse_number(part, v) && std::isfinite(v) && (out.empty() || v > out.back());
    out.push_back(v);
    if (e == std::string::npos) break;
    b = e + 1;
  }
  if (!ok || out.size() < 2) f.fail(c, "'" + s + "' is not two or more increasing numbers (m) separated by ';'");
  return out;
}

struct Meta {
  double length = 0, width = 0;
  int cls = 0, direction = 0;
  std::size_t line = 0;
};

struct Row {
  long long frame = 0;
  double x = 0, y = 0, w = 0, h = 0, vx = 0, vy = 0;  // image frame
  std::size_t line = 0;
};

bool keeps(HighdDirections d, int direction) {
  return d == HighdDirections::both || (d == HighdDirections::lower ? direction == 2 : direction == 1);
}

}  // namespace

HighdDirections highd_directions_from_text(const std::string& text) {
  if (text == "2") return HighdDirections::lower;
  if (text == "1") return HighdDirections::upper;
  if (text == "both") return HighdDirections::both;
  throw std::invalid_argument("highD directions '" + text + "': expected \"2\" (lower carriageway, towards +x), "
                              "\"1\" (upper, towards -x) or \"both\"");
}

namespace {
std::filesystem::path beside(const std::filesystem::path& tracks, const std::string& suffix) {
  const std::string name = tracks.filename().string();
  const std::string tail = "_tracks.csv";
  if (name.size() <= tail.size() || name.compare(name.size() - tail.size(), tail.size(), tail) != 0) {
    throw std::invalid_argument(tracks.string() + ": a highD tracks file is named XX_tracks.csv, so that "
                                "XX_tracksMeta.csv and XX_recordingMeta.csv can be found beside it");
  }
  return tracks.parent_path() / (name.substr(0, name.size() - tail.size()) + suffix);
}
}  // namespace

std::filesystem::path highd_tracks_meta_path(const std::filesystem::path& tracks) {
  return beside(tracks, "_tracksMeta.csv");
}
std::filesystem::path highd_recording_meta_path(const std::filesystem::path& tracks) {
  return beside(tracks, "_recordingMeta.csv");
}

TrajectorySet read_highd(const std::filesystem::path& tracks, const HighdOptions& options) {
  const auto tracks_meta = highd_tracks_meta_path(tracks), recording_meta = highd_recording_meta_path(tracks);
  const std::string hint = " beside " + tracks.string();

  double frame_rate = 0;
  std::vector<double> upper, lower;
  std::size_t recordings = 0;
  read_headed(recording_meta, "highD recording meta file" + hint,
              {"frameRate", "upperLaneMarkings", "lowerLaneMarkings"},
              [&](const RowFields& f, const std::vector<std::size_t>& c) {
                if (++recordings > 1) f.fail(c[0], "a second recording row; the file describes one recording");
                frame_rate = f.positive(c[0], "Hz");
                upper = lane_markings(f, c[1]);
                lower = lane_markings(f, c[2]);
              });
  if (recordings == 0) throw std::invalid_argument(recording_meta.string() + ": no recording row after the header");

  std::map<int, Meta> meta;
  std::vector<std::string> class_names;
  read_headed(tracks_meta, "highD tracks meta file" + hint, {"id", "width", "height", "class", "drivingDirection"},
              [&](const RowFields& f, const std::vector<std::size_t>& c) {
                const int id = static_cast<int>(f.integer(c[0], std::numeric_limits<int>::min()));
                Meta m;
                m.line = f.line();
                m.length = f.positive(c[1], "m");
                m.width = f.positive(c[2], "m");
                const std::string& cls = f.text(c[3]);
                if (cls.empty()) f.fail(c[3], "is empty");
                const auto it = std::find(class_names.begin(), class_names.end(), cls);
                m.cls = static_cast<int>(it - class_names.begin());
                if (it == class_names.end()) class_names.push_back(cls);
                const auto d = f.integer(c[4], 1);
                if (d != 1 && d != 2) f.fail(c[4], std::to_string(d) + " is not 1 (towards -x) or 2 (towards +x)");
                m.direction = static_cast<int>(d);
                const auto [at, fresh] = meta.emplace(id, m);
                if (!fresh) f.fail(c[0], "vehicle " + std::to_string(id) + " again; first on line " + std::to_string(at->second.line));
              });

  std::map<int, std::vector<Row>> rows;
  double x_extent = -std::numeric_limits<double>::infinity();
  std::size_t tracks_header = 0;
  read_headed(
      tracks, "highD tracks file", {"frame", "id", "x", "y", "width", "height", "xVelocity", "yVelocity"},
      [&](const RowFields& f, const std::vector<std::size_t>& c) {
        Row r;
        r.frame = f.integer(c[0], 0);
        const int id = static_cast<int>(f.integer(c[1], std::numeric_limits<int>::min()));
        r.x = f.number(c[2]);
        r.y = f.number(c[3]);
        r.w = f.positive(c[4], "m");
        r.h = f.positive(c[5], "m");
        r.vx = f.number(c[6]);
        r.vy = f.number(c[7]);
        r.line = f.line();
        const auto m = meta.find(id);
        if (m == meta.end()) {
          f.fail(c[1], "vehicle " + std::to_string(id) + " has no row in " + tracks_meta.filename().string());
        }
        x_extent = std::max(x_extent, r.x + r.w);
        if (!keeps(options.directions, m->second.direction)) return;
        auto& v = rows[id];
        if (!v.empty() && r.frame <= v.back().frame) {
          f.fail(c[0], std::to_string(r.frame) + " is not after frame " + std::to_string(v.back().frame) + " on line " +
                           std::to_string(v.back().line) + " (vehicle " + std::to_string(id) +
                           "); frames must be strictly increasing");
        }
        v.push_back(r);
      },
      &tracks_header);

  const double w_lower = lower.back() - lower.front(), w_upper = upper.back() - upper.front();
  TrajectorySet set;
  set.source = tracks.string();
  set.class_names = class_names;
  set.road_width = options.directions == HighdDirections::lower   ? w_lower
                   : options.directions == HighdDirections::upper ? w_upper
                                                                  : w_lower + w_upper;
  const double upper_shift = options.directions == HighdDirections::both ? w_lower : 0.0;
  for (const auto& [id, v] : rows) {
    if (v.size() < 2) continue;
    const Meta& m = meta.at(id);
    VehicleTrajectory out;
    out.id = id;
    out.length = m.length;
    out.width = m.width;
    out.vehicle_class = m.cls;
    for (const Row& r : v) {
      const double xc = r.x + r.w / 2, yc = r.y + r.h / 2;
      out.t.push_back(static_cast<double>(r.frame) / frame_rate);
      if (m.direction == 2) {
        out.y.push_back(xc);
        out.x.push_back(yc - lower.front());
        out.vy.push_back(r.vx);
        out.vx.push_back(r.vy);
      } else {
        out.y.push_back(x_extent - xc);
        out.x.push_back(upper_shift + (upper.back() - yc));
        out.vy.push_back(-r.vx);
        out.vx.push_back(-r.vy);
      }
      out.line.push_back(r.line);
    }
    set.vehicles.push_back(std::move(out));
  }
  if (set.vehicles.empty()) {
    const char* which = options.directions == HighdDirections::lower   ? "drivingDirection 2"
                        : options.directions == HighdDirections::upper ? "drivingDirection 1"
                                                                       : "either drivingDirection";
    throw std::invalid_argument(at_line(tracks.string(), tracks_header) + "no vehicle with 2 or more samples in " + which);
  }
  return set;
}

}  // namespace mast::fitting
