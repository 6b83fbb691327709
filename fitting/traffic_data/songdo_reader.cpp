#include "mast/fitting/traffic_data/songdo_reader.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "mast/common/csv_fields.hpp"
#include "mast/common/text.hpp"
#include "mast/fitting/traffic_data/road_axis.hpp"

namespace mast::fitting {
namespace {

using common::at_line;
using common::for_each_line;
using common::shortest;

enum Col { kId, kFrame, kX, kY, kLength, kWidth, kClass, kSection, kNumCols };
constexpr const char* kColNames[kNumCols] = {"Vehicle_ID",    "Frame_Number",   "Local_X",
                                             "Local_Y",       "Vehicle_Length", "Vehicle_Width",
                                             "Vehicle_Class", "Road_Section"};

struct Row {
  int id = 0;
  long frame = 0;
  double px = 0, py = 0;  // Local_X, Local_Y
  std::size_t line = 0;
};

struct Vehicle {
  std::vector<Row> rows;
  double length = 0, width = 0;  // 0: not seen yet
  int cls = -1;                  // -1: not seen yet
};

class Fields {
 public:
  Fields(const std::vector<std::string>& f, const std::size_t* index, const std::string& source,
         std::size_t line)
      : f_(f), index_(index), source_(source), line_(line) {}

  const std::string& text(Col c) const { return f_[index_[c]]; }
  bool empty(Col c) const { return text(c).empty(); }

  double number(Col c) const {
    const std::string& s = text(c);
    if (s.empty()) fail(c, "is empty");
    double v = 0;
    if (!common::parse_number(s, v)) fail(c, "'" + s + "' is not a number");
    if (!std::isfinite(v)) fail(c, "value " + s + " is not finite");
    return v;
  }

  long integer(Col c, long min_value) const {
    const double v = number(c);
    if (v != std::floor(v) || v < static_cast<double>(min_value) ||
        v > std::numeric_limits<int>::max()) {
      fail(c, shortest(v) + " is not an integer >= " + std::to_string(min_value));
    }
    return static_cast<long>(v);
  }

  [[noreturn]] void fail(Col c, const std::string& what) const {
    throw std::invalid_argument(at_line(source_, line_) + "column '" + kColNames[c] + "': " + what);
  }

 private:
  const std::vector<std::string>& f_;
  const std::size_t* index_;
  const std::string& source_;
  std::size_t line_;
};

}  // namespace

TrajectorySet parse_songdo(const std::string& text, const std::string& source,
                           const SongdoOptions& options, SongdoProjection* projection) {
  if (!std::isfinite(options.fps) || !(options.fps > 0)) {
    throw std::invalid_argument(source + ": Songdo option fps = " + shortest(options.fps) +
                                " Hz must be finite and > 0");
  }
  if (!std::isfinite(options.road_width) || options.road_width < 0) {
    throw std::invalid_argument(source + ": Songdo option road_width = " + shortest(options.road_width) +
                                " m must be finite and >= 0");
  }
  if (!std::isfinite(options.margin) || options.margin < 0) {
    throw std::invalid_argument(source + ": Songdo option margin = " + shortest(options.margin) +
                                " m must be finite and >= 0");
  }

  common::CsvHeader header;
  std::size_t index[kNumCols];
  std::map<int, Vehicle> vehicles;
  std::set<std::string> sections;
  const std::vector<std::string> required(std::begin(kColNames), std::end(kColNames));
  for_each_line(text, [&](std::string_view line, std::size_t line_no) {
    if (common::is_blank(line)) return;
    auto fields = common::split_csv(line, source, line_no);
    if (header.line() == 0) {
      header = common::CsvHeader(std::move(fields), source, line_no);
      for (int c = 0; c < kNumCols; ++c) index[c] = header.require(kColNames[c], required);
      return;
    }
    if (fields.size() != header.size()) {
      throw std::invalid_argument(at_line(source, line_no) + std::to_string(fields.size()) +
                                  " fields, header has " + std::to_string(header.size()));
    }
    const Fields f(fields, index, source, line_no);
    if (!f.empty(kSection)) sections.insert(f.text(kSection));
    if (f.text(kSection) != options.road_section) return;
    Row row;
    row.id = static_cast<int>(f.integer(kId, std::numeric_limits<int>::min()));
    row.frame = f.integer(kFrame, 0);
    row.px = f.number(kX);
    row.py = f.number(kY);
    row.line = line_no;
    Vehicle& v = vehicles[row.id];
    if (!v.rows.empty() && row.frame <= v.rows.back().frame) {
      f.fail(kFrame, std::to_string(row.frame) + " is not after frame " +
                         std::to_string(v.rows.back().frame) + " on line " +
                         std::to_string(v.rows.back().line) + " (vehicle " +
                         std::to_string(row.id) + "); frames must be strictly increasing");
    }
    // Per-vehicle constants: the first non-empty value; later ones may jitter and are ignored.
    if (!f.empty(kLength)) {
      const double len = f.number(kLength);
      if (!(len > 0)) f.fail(kLength, shortest(len) + " m is not > 0");
      if (v.length == 0) v.length = len;
    }
    if (!f.empty(kWidth)) {
      const double wid = f.number(kWidth);
      if (!(wid > 0)) f.fail(kWidth, shortest(wid) + " m is not > 0");
      if (v.width == 0) v.width = wid;
    }
    if (!f.empty(kClass)) {
      const int cls = static_cast<int>(f.integer(kClass, 0));
      if (v.cls < 0) v.cls = cls;
    }
    v.rows.push_back(row);
  });
  if (header.line() == 0) throw std::invalid_argument(source + ": empty file, expected a header line");

  // Vehicles with fewer than 2 samples are dropped before the axis is fitted.
  for (auto it = vehicles.begin(); it != vehicles.end();) {
    if (it->second.rows.size() < 2)
      it = vehicles.erase(it);
    else
      ++it;
  }
  if (vehicles.empty()) {
    throw std::invalid_argument(at_line(source, header.line()) +
                                "column 'Road_Section': no vehicle "
                                "with 2 or more samples in section '" +
                                options.road_section + "' (sections: " + common::join(std::vector<std::string>(sections.begin(), sections.end())) + ")");
  }

  // Principal axis of the section's points, oriented along the mean motion.
  std::vector<double> px, py;
  double mx = 0, my = 0;
  for (const auto& [id, v] : vehicles) {
    for (const auto& r : v.rows) px.push_back(r.px), py.push_back(r.py);
    mx += v.rows.back().px - v.rows.front().px;
    my += v.rows.back().py - v.rows.front().py;
  }
  const RoadAxis axis = principal_road_axis(px, py, mx, my);
  FootprintExtent extent;
  for (const auto& [id, v] : vehicles) {
    const double half = (v.width > 0 ? v.width : 1.8) / 2;
    for (const auto& r : v.rows) extent.add(axis, r.px, r.py, half);
  }
  const double y_min = extent.along_min, left = extent.left, right = extent.right;
  const double left_edge = left + options.margin;

  TrajectorySet set;
  set.source = source;
  set.road_width = options.road_width > 0 ? options.road_width : left - right + 2 * options.margin;
  set.class_names = {"car", "bus", "truck", "motorcycle"};
  for (const auto& [id, v] : vehicles) {
    VehicleTrajectory out;
    out.id = id;
    out.length = v.length > 0 ? v.length : 4.5;
    out.width = v.width > 0 ? v.width : 1.8;
    out.vehicle_class = v.cls >= 0 ? v.cls : 0;
    for (const auto& r : v.rows) {
      out.t.push_back(static_cast<double>(r.frame) / options.fps);
      out.y.push_back(axis.along(r.px, r.py) - y_min);
      out.x.push_back(left_edge - axis.across(r.px, r.py));
      out.line.push_back(r.line);
    }
    set.vehicles.push_back(std::move(out));
  }
  estimate_velocities(set);
  if (projection) {
    *projection = SongdoProjection{axis.centre_x, axis.centre_y, axis.axis_x,   axis.axis_y,
                                   axis.normal_x, axis.normal_y, y_min,         left_edge};
  }
  return set;
}

TrajectorySet read_songdo(const std::filesystem::path& file, const SongdoOptions& options,
                          SongdoProjection* projection) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::invalid_argument(file.string() + ": cannot open Songdo CSV");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_songdo(text.str(), file.string(), options, projection);
}

}  // namespace mast::fitting
