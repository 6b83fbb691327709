#include "mast/fitting/traffic_data/trajectory_set.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include "mast/common/text.hpp"

namespace mast::fitting {
namespace {

constexpr const char* kOptionalColumns[] = {"vx", "vy", "length", "width", "class"};

using common::at_line;
using common::shortest;

// An integer-valued double in int range, else an error naming line, column and value.
int integer_value(double v, const std::string& source, std::size_t line, const std::string& name,
                  int min_value) {
  if (v != std::floor(v) || v < min_value || v > std::numeric_limits<int>::max()) {
    throw std::invalid_argument(at_line(source, line) + "column '" + name + "': " + shortest(v) +
                                " is not an integer >= " + std::to_string(min_value));
  }
  return static_cast<int>(v);
}

// Velocity by differences: central (exact for constant acceleration on any grid) inside,
// one-sided at the ends.
std::vector<double> differences(const std::vector<double>& t, const std::vector<double>& p) {
  const std::size_t n = t.size();
  std::vector<double> v(n, 0.0);
  if (n < 2) return v;
  v.front() = (p[1] - p[0]) / (t[1] - t[0]);
  v.back() = (p[n - 1] - p[n - 2]) / (t[n - 1] - t[n - 2]);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double h0 = t[i] - t[i - 1], h1 = t[i + 1] - t[i];
    const double d0 = (p[i] - p[i - 1]) / h0, d1 = (p[i + 1] - p[i]) / h1;
    v[i] = (h1 * d0 + h0 * d1) / (h0 + h1);
  }
  return v;
}

void check_sizes(const VehicleTrajectory& v, const std::string& source) {
  const auto bad = [&](const char* name, std::size_t size) {
    throw std::invalid_argument("trajectories " + source + ": vehicle " + std::to_string(v.id) +
                                ": '" + name + "' has " + std::to_string(size) +
                                " samples, 't' has " + std::to_string(v.t.size()));
  };
  if (v.x.size() != v.t.size()) bad("x", v.x.size());
  if (v.y.size() != v.t.size()) bad("y", v.y.size());
  if (!v.vx.empty() && v.vx.size() != v.t.size()) bad("vx", v.vx.size());
  if (!v.vy.empty() && v.vy.size() != v.t.size()) bad("vy", v.vy.size());
}

}  // namespace

const VehicleTrajectory& TrajectorySet::vehicle(int id) const {
  const auto it = std::lower_bound(vehicles.begin(), vehicles.end(), id,
                                   [](const VehicleTrajectory& v, int i) { return v.id < i; });
  if (it == vehicles.end() || it->id != id) {
    std::vector<int> ids;
    for (const auto& v : vehicles) ids.push_back(v.id);
    throw std::out_of_range("no vehicle " + std::to_string(id) + " in " +
                            (source.empty() ? std::string("trajectory set") : source) +
                            " (ids: " + common::join(ids) + ")");
  }
  return *it;
}

TrajectorySet parse_trajectories(const std::string& text, const std::string& source) {
  const common::CsvTable table = common::CsvTable::parse(text, source);
  table.require_columns(std::vector<std::string>(std::begin(kTrajectoryColumns), std::end(kTrajectoryColumns)), source);
  std::size_t col_req[4];
  for (std::size_t k = 0; k < 4; ++k) col_req[k] = table.find(kTrajectoryColumns[k]);
  std::size_t col_opt[5];
  for (std::size_t k = 0; k < 5; ++k) col_opt[k] = table.find(kOptionalColumns[k]);
  const std::size_t n = table.rows();
  if (n == 0) {
    throw std::invalid_argument(at_line(source, table.header_line()) +
                                "no trajectory rows after the header");
  }
  const auto& cols = table.columns();
  const auto column = [&](std::size_t c) -> const std::vector<double>& {
    return table.column(cols[c]);
  };

  std::map<int, VehicleTrajectory> by_id;
  for (std::size_t r = 0; r < n; ++r) {
    const std::size_t line = table.source_line(r);
    // Every value used must be finite, whatever column it is in.
    for (std::size_t c : col_req) {
      const double v = column(c)[r];
      if (!std::isfinite(v)) {
        throw std::invalid_argument(at_line(source, line) + "column '" + cols[c] + "': value " +
                                    shortest(v) + " is not finite");
      }
    }
    for (std::size_t c : col_opt) {
      if (c == std::string::npos) continue;
      const double v = column(c)[r];
      if (!std::isfinite(v)) {
        throw std::invalid_argument(at_line(source, line) + "column '" + cols[c] + "': value " +
                                    shortest(v) + " is not finite");
      }
    }
    const int id =
        integer_value(column(col_req[0])[r], source, line, "id", std::numeric_limits<int>::min());
    const double t = column(col_req[1])[r];
    double length = 4.5, width = 1.8;
    int cls = 0;
    if (col_opt[2] != std::string::npos) length = column(col_opt[2])[r];
    if (col_opt[3] != std::string::npos) width = column(col_opt[3])[r];
    if (col_opt[4] != std::string::npos)
      cls = integer_value(column(col_opt[4])[r], source, line, "class", 0);
    if (!(length > 0)) {
      throw std::invalid_argument(at_line(source, line) + "column 'length': " + shortest(length) +
                                  " m is not > 0");
    }
    if (!(width > 0)) {
      throw std::invalid_argument(at_line(source, line) + "column 'width': " + shortest(width) +
                                  " m is not > 0");
    }

    auto [it, fresh] = by_id.try_emplace(id);
    VehicleTrajectory& v = it->second;
    if (fresh) {
      // Per-vehicle constants come from the vehicle's first row; later rows may differ (real
      // data jitter) and are not checked against it.
      v.id = id;
      v.length = length;
      v.width = width;
      v.vehicle_class = cls;
    } else if (!(t > v.t.back())) {
      throw std::invalid_argument(
          at_line(source, line) + "column 't': " + shortest(t) + " s is not after " + shortest(v.t.back()) +
          " s on line " + std::to_string(v.line.back()) + " (vehicle " + std::to_string(id) +
          "); time must be strictly increasing within a vehicle");
    }
    v.t.push_back(t);
    v.x.push_back(column(col_req[2])[r]);
    v.y.push_back(column(col_req[3])[r]);
    if (col_opt[0] != std::string::npos) v.vx.push_back(column(col_opt[0])[r]);
    if (col_opt[1] != std::string::npos) v.vy.push_back(column(col_opt[1])[r]);
    v.line.push_back(line);
  }

  TrajectorySet set;
  set.source = source;
  for (auto& [id, v] : by_id) {
    if (v.size() < 2) {
      throw std::invalid_argument(at_line(source, v.line.front()) + "column 'id': vehicle " +
                                  std::to_string(id) +
                                  " has a single sample; a trajectory needs at least 2");
    }
    set.vehicles.push_back(std::move(v));
  }
  return set;
}

TrajectorySet read_trajectories(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::invalid_argument(file.string() + ": cannot open trajectory file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_trajectories(text.str(), file.string());
}

common::CsvTable to_table(const TrajectorySet& set) {
  // vx (vy) is written when every vehicle has it, left out when none has; a mix cannot be
  // written as one numeric column and is an error.
  bool any_vx = false, all_vx = true, any_vy = false, all_vy = true;
  for (const auto& v : set.vehicles) {
    check_sizes(v, set.source);
    any_vx = any_vx || !v.vx.empty();
    all_vx = all_vx && !v.vx.empty();
    any_vy = any_vy || !v.vy.empty();
    all_vy = all_vy && !v.vy.empty();
  }
  if ((any_vx && !all_vx) || (any_vy && !all_vy)) {
    throw std::invalid_argument("trajectories " + set.source +
                                ": some vehicles have velocities and some do not; call "
                                "estimate_velocities before to_table");
  }
  const bool with_vx = any_vx, with_vy = any_vy;
  std::vector<std::string> cols(std::begin(kTrajectoryColumns), std::end(kTrajectoryColumns));
  if (with_vx) cols.push_back("vx");
  if (with_vy) cols.push_back("vy");
  for (const char* c : {"length", "width", "class"}) cols.push_back(c);
  common::CsvTable table(cols);
  std::vector<const VehicleTrajectory*> order;
  for (const auto& v : set.vehicles) order.push_back(&v);
  std::stable_sort(
      order.begin(), order.end(),
      [](const VehicleTrajectory* a, const VehicleTrajectory* b) { return a->id < b->id; });
  std::vector<double> row;
  for (const auto* v : order) {
    for (std::size_t i = 0; i < v->size(); ++i) {
      row = {static_cast<double>(v->id), v->t[i], v->x[i], v->y[i]};
      if (with_vx) row.push_back(v->vx[i]);
      if (with_vy) row.push_back(v->vy[i]);
      row.push_back(v->length);
      row.push_back(v->width);
      row.push_back(static_cast<double>(v->vehicle_class));
      table.add_row(row);
    }
  }
  return table;
}

void estimate_velocities(TrajectorySet& set) {
  for (auto& v : set.vehicles) {
    check_sizes(v, set.source);
    if (v.size() < 2) {
      throw std::invalid_argument("trajectories " + set.source + ": vehicle " +
                                  std::to_string(v.id) + " has " + std::to_string(v.size()) +
                                  " samples; velocities need at least 2");
    }
    if (v.vx.empty()) v.vx = differences(v.t, v.x);
    if (v.vy.empty()) v.vy = differences(v.t, v.y);
  }
}

TrajectorySet resample(const TrajectorySet& set, double dt, double t0) {
  if (!std::isfinite(dt) || !(dt > 0)) {
    throw std::invalid_argument("resample " + set.source + ": dt = " + shortest(dt) +
                                " s must be finite and > 0");
  }
  if (!std::isfinite(t0)) {
    throw std::invalid_argument("resample " + set.source + ": t0 = " + shortest(t0) +
                                " s must be finite");
  }
  TrajectorySet out;
  out.source = set.source;
  out.road_width = set.road_width;
  out.class_names = set.class_names;
  out.names = set.names;
  for (const auto& v : set.vehicles) {
    check_sizes(v, set.source);
    if (v.size() < 2) continue;
    // Grid indices of the first point at or after t.front() and the last at or before t.back();
    // a relative slack of 1e-9 dt keeps a sample that lies on the grid up to rounding.
    const double slack = 1e-9;
    const double k0 = std::ceil((v.t.front() - t0) / dt - slack);
    const double k1 = std::floor((v.t.back() - t0) / dt + slack);
    if (!(k1 >= k0 + 1)) continue;
    VehicleTrajectory r;
    r.id = v.id;
    r.length = v.length;
    r.width = v.width;
    r.vehicle_class = v.vehicle_class;
    const bool has_vx = !v.vx.empty(), has_vy = !v.vy.empty();
    std::size_t j = 0;  // v.t[j] <= tk < v.t[j+1], clamped to the last interval
    for (double k = k0; k <= k1; k += 1) {
      const double tk = t0 + k * dt;
      while (j + 2 < v.size() && v.t[j + 1] <= tk) ++j;
      const double a = v.t[j], b = v.t[j + 1];
      const double w = std::clamp((tk - a) / (b - a), 0.0, 1.0);
      const auto lerp = [&](const std::vector<double>& p) { return p[j] + w * (p[j + 1] - p[j]); };
      r.t.push_back(tk);
      r.x.push_back(lerp(v.x));
      r.y.push_back(lerp(v.y));
      if (has_vx) r.vx.push_back(lerp(v.vx));
      if (has_vy) r.vy.push_back(lerp(v.vy));
      r.line.push_back(v.line.size() == v.size() ? v.line[w < 1 ? j : j + 1] : 0);
    }
    out.vehicles.push_back(std::move(r));
  }
  estimate_velocities(out);
  return out;
}

}  // namespace mast::fitting
