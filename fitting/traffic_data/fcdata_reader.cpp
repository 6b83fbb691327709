#include "mast/fitting/traffic_data/fcdata_reader.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "mast/common/csv_fields.hpp"
#include "mast/common/text.hpp"

namespace mast::fitting {
namespace {

using common::at_line;
using common::for_each_line;
using common::shortest;

constexpr const char* kFcdataFields[] = {"t[s]",   "pos[m]", "v[m/s]", "lane",
                                         "gap[m]", "ID",     "leadID", "leadCl"};
constexpr std::size_t kFcdataFieldCount = 8;

std::string field_name(std::size_t k) {
  return "field " + std::to_string(k + 1) + " '" + kFcdataFields[k] + "'";
}

int integer_field(double v, const std::string& source, std::size_t line, std::size_t k,
                  int min_value) {
  if (v != std::floor(v) || v < min_value || v > std::numeric_limits<int>::max()) {
    throw std::invalid_argument(at_line(source, line) + field_name(k) + ": " + shortest(v) +
                                " is not an integer >= " + std::to_string(min_value));
  }
  return static_cast<int>(v);
}

void check_option(double v, const char* name, const std::string& source) {
  if (!std::isfinite(v) || !(v > 0)) {
    throw std::invalid_argument(source + ": FCdata option " + name + " = " + shortest(v) +
                                " m must be finite and > 0");
  }
}

}  // namespace

TrajectorySet parse_fcdata(const std::string& text, const std::string& source,
                           const FcdataOptions& options) {
  check_option(options.lane_width, "lane_width", source);
  check_option(options.follower_length, "follower_length", source);
  check_option(options.leader_length, "leader_length", source);
  if (options.lanes < 0) {
    throw std::invalid_argument(source + ": FCdata option lanes = " +
                                std::to_string(options.lanes) + " must be >= 0 (0: from the data)");
  }

  VehicleTrajectory follower;
  bool have_follower = false;
  std::map<int, VehicleTrajectory> leaders;
  int max_lane = 0;
  for_each_line(text, [&](std::string_view line, std::size_t line_no) {
    const auto fields = common::split_whitespace(line);
    if (fields.empty() || fields.front().front() == '#') return;
    if (fields.size() != kFcdataFieldCount) {
      throw std::invalid_argument(at_line(source, line_no) + std::to_string(fields.size()) +
                                  " fields, expected " + std::to_string(kFcdataFieldCount) +
                                  " (t[s] pos[m] v[m/s] lane gap[m] ID leadID leadCl)");
    }
    double f[kFcdataFieldCount];
    for (std::size_t k = 0; k < kFcdataFieldCount; ++k) {
      const std::string& s = fields[k];
      if (!common::parse_number(s, f[k])) {
        throw std::invalid_argument(at_line(source, line_no) + field_name(k) + ": '" + s +
                                    "' is not a number");
      }
      if (!std::isfinite(f[k])) {
        throw std::invalid_argument(at_line(source, line_no) + field_name(k) + ": value " + s +
                                    " is not finite");
      }
    }
    const double t = f[0], front = f[1], v = f[2], gap = f[4];
    const int lane = integer_field(f[3], source, line_no, 3, 1);
    const int id = integer_field(f[5], source, line_no, 5, std::numeric_limits<int>::min());
    const int lead_id = integer_field(f[6], source, line_no, 6, std::numeric_limits<int>::min());
    const int lead_class = integer_field(f[7], source, line_no, 7, 0);
    if (options.lanes > 0 && lane > options.lanes) {
      throw std::invalid_argument(at_line(source, line_no) + field_name(3) + ": lane " +
                                  std::to_string(lane) +
                                  " is beyond the option lanes = " + std::to_string(options.lanes));
    }
    if (!have_follower) {
      follower.id = id;
      follower.length = options.follower_length;
      follower.vehicle_class = 0;
      have_follower = true;
    } else {
      if (id != follower.id) {
        throw std::invalid_argument(
            at_line(source, line_no) + field_name(5) + ": " + std::to_string(id) +
            " differs from the follower " + std::to_string(follower.id) + " on line " +
            std::to_string(follower.line.front()) + "; a .FCdata file holds one follower");
      }
      if (!(t > follower.t.back())) {
        throw std::invalid_argument(at_line(source, line_no) + field_name(0) + ": " + shortest(t) +
                                    " s is not after " + shortest(follower.t.back()) + " s on line " +
                                    std::to_string(follower.line.back()) +
                                    "; time must be strictly increasing");
      }
    }
    if (lead_id == id) {
      throw std::invalid_argument(at_line(source, line_no) + field_name(6) + ": the leader " +
                                  std::to_string(lead_id) + " is the follower itself");
    }
    max_lane = std::max(max_lane, lane);
    const double x = (lane - 0.5) * options.lane_width;
    follower.t.push_back(t);
    follower.x.push_back(x);
    follower.y.push_back(front - options.follower_length / 2);
    follower.vy.push_back(v);
    follower.line.push_back(line_no);

    auto [it, fresh] = leaders.try_emplace(lead_id);
    VehicleTrajectory& leader = it->second;
    if (fresh) {
      leader.id = lead_id;
      leader.length = options.leader_length;
      leader.vehicle_class = lead_class;  // the first line's class, like other constant columns
    }
    leader.t.push_back(t);
    leader.x.push_back(x);  // the leader is in the follower's lane by definition
    leader.y.push_back(front + gap + options.leader_length / 2);
    leader.line.push_back(line_no);
  });
  if (!have_follower) {
    throw std::invalid_argument(source +
                                ": no data lines (expected t[s] pos[m] v[m/s] lane "
                                "gap[m] ID leadID leadCl)");
  }
  if (follower.size() < 2) {
    throw std::invalid_argument(at_line(source, follower.line.front()) +
                                "a single data line; a trajectory needs at least 2");
  }
  TrajectorySet set;
  set.source = source;
  set.road_width = (options.lanes > 0 ? options.lanes : max_lane) * options.lane_width;
  set.class_names = {"unknown", "motorcycle", "car", "truck"};
  for (auto& [lead_id, leader] : leaders) {
    if (leader.size() < 2) {
      throw std::invalid_argument(at_line(source, leader.line.front()) + field_name(6) + ": leader " +
                                  std::to_string(lead_id) +
                                  " appears on this line only; a trajectory needs at least 2 "
                                  "samples");
    }
  }
  // Ascending id: the follower among the leaders.
  leaders.emplace(follower.id, std::move(follower));
  for (auto& [id, v] : leaders) set.vehicles.push_back(std::move(v));
  estimate_velocities(set);
  return set;
}

TrajectorySet read_fcdata(const std::filesystem::path& file, const FcdataOptions& options) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::invalid_argument(file.string() + ": cannot open .FCdata file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_fcdata(text.str(), file.string(), options);
}

}  // namespace mast::fitting
