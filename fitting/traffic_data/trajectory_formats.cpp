#include "mast/fitting/traffic_data/trajectory_formats.hpp"

#include <algorithm>
#include <cctype>
#include <map>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "mast/common/csv_fields.hpp"
#include "mast/common/text.hpp"

namespace mast::fitting {
namespace {

using common::shortest;
using K = OptionKind;

const std::vector<std::vector<ReaderOptionKey>>& all_keys() {
  static const std::vector<std::vector<ReaderOptionKey>> keys = {
      {},  // csv
      {{"lane_width_m", K::number, "m, > 0, default 3.5: x = (lane - 0.5) lane_width"},
       {"lanes", K::integer, ">= 0, default 0 (the largest lane seen): road_width = lanes lane_width"},
       {"follower_length_m", K::number, "m, > 0, default 4.5"},
       {"leader_length_m", K::number, "m, > 0, default 4.5 (every leader)"}},
      {{"road_section", K::text, "Road_Section to keep, default \"1_2\""},
       {"fps_hz", K::number, "Hz, > 0, default 29.97: t = Frame_Number / fps"},
       {"road_width_m", K::number, "m, >= 0, default 0 (the footprints' extent plus margins)"},
       {"margin_m", K::number, "m, >= 0, default 0.5: added outside the footprints"}},
      {{"location", K::text, "Location to keep (e.g. \"us-101\"); default: the file's only location"},
       {"frame_rate_hz", K::number, "Hz, > 0, default 10: t = Frame_ID / frame_rate"},
       {"t_min_s", K::number, "s, default -inf: keep rows with t >= t_min"},
       {"t_max_s", K::number, "s, default +inf: keep rows with t <= t_max"},
       {"vehicle_classes", K::integers, "v_Class values to keep (1 motorcycle, 2 car, 3 truck); default all"}},
      {{"driving_direction", K::text, "\"2\" (default; lower carriageway, towards +x), \"1\" (upper) or \"both\""}},
      {{"road_origin_m", K::numbers, "m, [x, y]: a point of the road's left edge (omit with road_direction: principal axis)"},
       {"road_direction", K::numbers, "[dx, dy]: the direction of travel, any length > 0"},
       {"vehicle_length_m", K::number, "m, > 0, default 5 (SUMO's default vType): front bumper to centre is half of it"},
       {"vehicle_width_m", K::number, "m, > 0, default 1.8"},
       {"vehicle_type_lengths_m", K::texts, "[\"TYPE=LENGTH\", ...]: lengths (m, > 0) of vType ids"},
       {"vehicle_type_widths_m", K::texts, "[\"TYPE=WIDTH\", ...]: widths (m, > 0) of vType ids"},
       {"road_width_m", K::number, "m, >= 0, default 0 (from the footprints)"},
       {"margin_m", K::number, "m, >= 0, default 0.5: added outside the footprints"}},
  };
  return keys;
}

double as_number(const ReaderOptionValue& v) {
  if (const double* d = std::get_if<double>(&v)) return *d;
  throw std::invalid_argument("must be a number");
}
const std::string& as_text(const ReaderOptionValue& v) {
  if (const std::string* s = std::get_if<std::string>(&v)) return *s;
  throw std::invalid_argument("must be a string");
}
const std::vector<double>& as_numbers(const ReaderOptionValue& v) {
  if (const auto* s = std::get_if<std::vector<double>>(&v)) return *s;
  throw std::invalid_argument("must be an array of numbers");
}
const std::vector<std::string>& as_texts(const ReaderOptionValue& v) {
  if (const auto* s = std::get_if<std::vector<std::string>>(&v)) return *s;
  throw std::invalid_argument("must be an array of strings");
}

double positive(const ReaderOptionValue& v, const char* unit) {
  const double d = as_number(v);
  if (!std::isfinite(d) || !(d > 0)) throw std::invalid_argument("must be finite and > 0 (" + std::string(unit) + ")");
  return d;
}
double non_negative(const ReaderOptionValue& v, const char* unit) {
  const double d = as_number(v);
  if (!std::isfinite(d) || d < 0) throw std::invalid_argument("must be finite and >= 0 (" + std::string(unit) + ")");
  return d;
}
double finite(const ReaderOptionValue& v, const char* unit) {
  const double d = as_number(v);
  if (!std::isfinite(d)) throw std::invalid_argument("must be finite (" + std::string(unit) + ")");
  return d;
}
int integer(double d, int min_value) {
  if (d != std::floor(d) || d < min_value || d > std::numeric_limits<int>::max())
    throw std::invalid_argument(shortest(d) + " is not an integer >= " + std::to_string(min_value));
  return static_cast<int>(d);
}
std::vector<double> pair(const ReaderOptionValue& v, const char* unit) {
  const auto& p = as_numbers(v);
  if (p.size() != 2 || !std::isfinite(p[0]) || !std::isfinite(p[1]))
    throw std::invalid_argument("must be two finite numbers [x, y] (" + std::string(unit) + ")");
  return p;
}

// ["car=4.5", "moto=2"]: a positive size in metres per vType id; `what` names it ("length").
std::map<std::string, double> per_type(const ReaderOptionValue& v, const std::string& what) {
  std::map<std::string, double> out;
  for (const std::string& item : as_texts(v)) {
    const std::size_t eq = item.rfind('=');
    double size = 0;
    const std::string type(common::trim(std::string_view(item).substr(0, eq == std::string::npos ? 0 : eq)));
    if (eq == std::string::npos || type.empty() ||
        !common::parse_number(common::trim(std::string_view(item).substr(eq + 1)), size) || !std::isfinite(size) ||
        !(size > 0)) {
      std::string upper = what;
      for (char& ch : upper) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
      throw std::invalid_argument("'" + item + "' is not TYPE=" + upper + " with a " + what + " > 0 (m)");
    }
    if (!out.emplace(type, size).second) throw std::invalid_argument("type '" + type + "' is given twice");
  }
  return out;
}

}  // namespace

const std::vector<std::string>& trajectory_format_names() {
  static const std::vector<std::string> names = {"csv", "fcdata", "songdo", "ngsim", "highd", "fcd"};
  return names;
}

std::string to_string(TrajectoryFormat format) {
  return trajectory_format_names()[static_cast<std::size_t>(format)];
}

TrajectoryFormat trajectory_format_from_name(const std::string& name) {
  const auto& names = trajectory_format_names();
  const auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end())
    throw std::invalid_argument("unknown trajectory format '" + name + "' (formats: " + common::join(names) + ")");
  return static_cast<TrajectoryFormat>(it - names.begin());
}

const std::vector<ReaderOptionKey>& reader_option_keys(TrajectoryFormat format) {
  return all_keys()[static_cast<std::size_t>(format)];
}

std::vector<TrajectoryFormat> formats_with_option(const std::string& key) {
  std::vector<TrajectoryFormat> out;
  for (std::size_t f = 0; f < all_keys().size(); ++f)
    for (const auto& k : all_keys()[f])
      if (k.name == key) out.push_back(static_cast<TrajectoryFormat>(f));
  return out;
}

void set_reader_option(TrajectoryReaderOptions& o, TrajectoryFormat format, const std::string& key,
                       const ReaderOptionValue& v) {
  using F = TrajectoryFormat;
  switch (format) {
    case F::csv:
      break;
    case F::fcdata:
      if (key == "lane_width_m") return void(o.fcdata.lane_width = positive(v, "m"));
      if (key == "lanes") return void(o.fcdata.lanes = integer(as_number(v), 0));
      if (key == "follower_length_m") return void(o.fcdata.follower_length = positive(v, "m"));
      if (key == "leader_length_m") return void(o.fcdata.leader_length = positive(v, "m"));
      break;
    case F::songdo:
      if (key == "road_section") return void(o.songdo.road_section = as_text(v));
      if (key == "fps_hz") return void(o.songdo.fps = positive(v, "Hz"));
      if (key == "road_width_m") return void(o.songdo.road_width = non_negative(v, "m"));
      if (key == "margin_m") return void(o.songdo.margin = non_negative(v, "m"));
      break;
    case F::ngsim:
      if (key == "location") return void(o.ngsim.location = as_text(v));
      if (key == "frame_rate_hz") return void(o.ngsim.frame_rate = positive(v, "Hz"));
      if (key == "t_min_s") return void(o.ngsim.t_min = finite(v, "s"));
      if (key == "t_max_s") return void(o.ngsim.t_max = finite(v, "s"));
      if (key == "vehicle_classes") {
        o.ngsim.vehicle_classes.clear();
        for (double d : as_numbers(v)) o.ngsim.vehicle_classes.push_back(integer(d, 0));
        return;
      }
      break;
    case F::highd:
      if (key == "driving_direction") return void(o.highd.directions = highd_directions_from_text(as_text(v)));
      break;
    case F::fcd:
      if (key == "road_origin_m") return void(o.fcd.road_origin = pair(v, "m"));
      if (key == "road_direction") {
        o.fcd.road_direction = pair(v, "direction");
        if (std::hypot(o.fcd.road_direction[0], o.fcd.road_direction[1]) == 0)
          throw std::invalid_argument("must have a length > 0");
        return;
      }
      if (key == "vehicle_length_m") return void(o.fcd.default_length = positive(v, "m"));
      if (key == "vehicle_width_m") return void(o.fcd.default_width = positive(v, "m"));
      if (key == "road_width_m") return void(o.fcd.road_width = non_negative(v, "m"));
      if (key == "margin_m") return void(o.fcd.margin = non_negative(v, "m"));
      if (key == "vehicle_type_lengths_m") return void(o.fcd.type_lengths = per_type(v, "length"));
      if (key == "vehicle_type_widths_m") return void(o.fcd.type_widths = per_type(v, "width"));
      break;
  }
  throw std::invalid_argument("'" + key + "' is not an option of the " + to_string(format) + " format (options: " +
                              [&] {
                                std::vector<std::string> names;
                                for (const auto& k : reader_option_keys(format)) names.push_back(k.name);
                                return names.empty() ? std::string("none") : common::join(names);
                              }() +
                              ")");
}

TrajectorySet read_trajectory_data(TrajectoryFormat format, const std::filesystem::path& path,
                                   const TrajectoryReaderOptions& o) {
  switch (format) {
    case TrajectoryFormat::csv: return read_trajectories(path);
    case TrajectoryFormat::fcdata: return read_fcdata(path, o.fcdata);
    case TrajectoryFormat::songdo: return read_songdo(path, o.songdo);
    case TrajectoryFormat::ngsim: return read_ngsim(path, o.ngsim);
    case TrajectoryFormat::highd: return read_highd(path, o.highd);
    case TrajectoryFormat::fcd: return read_fcd(path, o.fcd);
  }
  throw std::invalid_argument("read_trajectory_data: unknown format");
}

}  // namespace mast::fitting
