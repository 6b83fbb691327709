#include "mast/experiments/traffic/traffic_config.hpp"

#include <cmath>
#include <limits>
#include <sstream>

#include "mast/experiments/results/json_number.hpp"

namespace mast::experiments::traffic {

namespace tr = dynamics::traffic;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
const Range kAngle{0.0, 180.0, false, false};  // degrees: a cone of 180 or more sees behind

double degrees(double rad) { return rad * 180 / M_PI; }

void read_vehicle(const ConfigTable& t, int index, TrafficConfig& c) {
  tr::Vehicle v;
  const double d = c.scene.road.width;
  v.length = t.number_or("length_m", 4.5, Range::positive());
  v.width = t.number_or("width_m", 1.8, Range::positive());
  v.x = t.number("x_m", Range::any());
  v.y = t.number("y_m", Range::any());
  if (v.left() < 0 || v.right() > d) {
    std::ostringstream what;
    what << "puts the footprint (width " << v.width << " m) at [" << v.left() << ", " << v.right()
         << "] m across the road, outside [0, " << d << "] m (road.width_m)";
    t.fail("x_m", what.str());
  }
  v.vx = t.number_or("vx_mps", 0.0, Range::any());
  v.vy = t.number_or("vy_mps", 0.0, Range::any());
  v.modelled = t.boolean_or("modelled", true);
  const std::string cls = t.string_or("class", "car");
  int k = 0;
  while (k < static_cast<int>(c.scene.class_names.size()) && c.scene.class_names[static_cast<std::size_t>(k)] != cls) ++k;
  if (k == static_cast<int>(c.scene.class_names.size())) c.scene.class_names.push_back(cls);
  v.vehicle_class = k;
  if (t.has("track_t_s")) {
    if (v.modelled) t.fail("track_t_s", "is only for unmodelled vehicles (modelled = false)");
    tr::UnmodelledTrack track;
    track.vehicle = index;
    track.t = t.numbers("track_t_s", Range::any(), 1);
    track.x = t.numbers("track_x_m", Range::any(), track.t.size(), track.t.size());
    track.y = t.numbers("track_y_m", Range::any(), track.t.size(), track.t.size());
    for (std::size_t q = 1; q < track.t.size(); ++q)
      if (!(track.t[q] > track.t[q - 1])) t.fail("track_t_s", "must increase strictly");
    c.tracks.push_back(std::move(track));
  }
  c.scene.vehicles.push_back(v);
}

}  // namespace

TrafficConfig read_traffic_config(const ConfigTable& root) {
  TrafficConfig c;
  const ConfigTable road = root.table("road");
  c.scene.road.width = road.number("width_m", Range::positive());

  auto& o = c.options;
  const ConfigTable cones = root.table("cones");
  o.cones.aov_y = cones.number("aov_y_deg", kAngle) * M_PI / 180;
  o.cones.range_y = cones.number_or("range_y_m", kInf, Range::positive());
  o.cones.aov_x = cones.number("aov_x_deg", kAngle) * M_PI / 180;
  o.cones.range_x = cones.number_or("range_x_m", kInf, Range::positive());

  const ConfigTable model = root.table("model");
  auto& g = o.gains;
  g.k_y = model.number("k_y", Range::positive());
  g.b_y = model.number("b_y", Range::positive());
  g.g_y = model.number("g_y_m", Range::non_negative());
  g.k_tilde = model.number_or("k_tilde_s", 0.0, Range::non_negative());
  g.k_x = model.number("k_x", Range::positive());
  g.b_x = model.number("b_x", Range::positive());
  g.m = model.number_or("m_per_s", 0.0, Range::non_negative());
  g.v_y0 = model.number("v_y0_mps", Range::any());
  g.vx_smoothing = model.number_or("vx_smoothing_mps", 0.0, Range::non_negative());
  o.leader_y0 = model.number_or("leader_y0_m", std::numeric_limits<double>::quiet_NaN(), Range::any());
  o.free_vehicles = model.choice_or("free_vehicles", "error", {"error", "preferred_speed"}) == "error"
                        ? tr::FreeVehicles::error
                        : tr::FreeVehicles::preferred_speed;
  o.min_distance = model.number_or("min_distance_m", 0.1, Range::positive());

  const ConfigTable sim = root.table("simulation");
  o.duration = sim.number("duration_s", Range{0.0, 1e5, false, true});
  o.step = sim.number_or("step_s", 0.1, Range{0.0, 10.0, false, true});
  o.substeps = static_cast<int>(sim.integer_or("substeps", 1, Range::between(1, 1000)));
  o.output_interval = sim.number_or("output_interval_s", o.step, Range::non_negative());
  if (o.output_interval > 0) {
    const double ratio = o.output_interval / o.step;
    if (std::abs(ratio - std::round(ratio)) > 1e-9 * ratio || std::round(ratio) < 1)
      sim.fail("output_interval_s", "must be a positive multiple of simulation.step_s");
  }
  if (o.duration / o.step > 1e7) sim.fail("step_s", "gives more than 1e7 graph updates");
  o.fixed_graph = sim.boolean_or("fixed_graph", false);
  o.min_hold = sim.number_or("min_hold_s", 0.0, Range::non_negative());
  o.reweight_every_step = sim.boolean_or("reweight_every_step", !o.fixed_graph);
  o.keep_graphs = true;
  o.threads = static_cast<int>(sim.integer_or("threads", 0, Range::between(0, 1024)));
  o.cone_skin = sim.number_or("cone_skin_m", 0.0, Range{0.0, 1e3, true, true});

  const std::vector<ConfigTable> vehicles = root.tables("vehicles");
  if (vehicles.empty()) root.fail("vehicles", "needs at least one [[vehicles]] table");
  for (std::size_t i = 0; i < vehicles.size(); ++i) {
    read_vehicle(vehicles[i], static_cast<int>(i), c);
    vehicles[i].finish();
  }
  return c;
}

nlohmann::json TrafficConfig::inputs() const {
    const auto& o = options;
  nlohmann::json vehicles = nlohmann::json::array();
  for (const auto& v : scene.vehicles)
    vehicles.push_back({{"x_m", v.x}, {"y_m", v.y}, {"vx_mps", v.vx}, {"vy_mps", v.vy},
                        {"length_m", v.length}, {"width_m", v.width},
                        {"class", scene.class_names.empty() ? "car" : scene.class_names[static_cast<std::size_t>(v.vehicle_class)]},
                        {"modelled", v.modelled}});
  return {{"road", {{"width_m", scene.road.width}}},
          {"cones",
           {{"aov_y_deg", degrees(o.cones.aov_y)},
            {"range_y_m", number_or_null(std::isinf(o.cones.range_y) ? NAN : o.cones.range_y)},
            {"aov_x_deg", degrees(o.cones.aov_x)},
            {"range_x_m", number_or_null(std::isinf(o.cones.range_x) ? NAN : o.cones.range_x)}}},
          {"model",
           {{"k_y", o.gains.k_y}, {"b_y", o.gains.b_y}, {"g_y_m", o.gains.g_y},
            {"k_tilde_s", o.gains.k_tilde}, {"k_x", o.gains.k_x}, {"b_x", o.gains.b_x},
            {"m_per_s", o.gains.m}, {"v_y0_mps", o.gains.v_y0},
            {"leader_y0_m", number_or_null(o.leader_y0)},
            {"free_vehicles", o.free_vehicles == tr::FreeVehicles::error ? "error" : "preferred_speed"},
            {"min_distance_m", o.min_distance}}},
          {"simulation",
           {{"duration_s", o.duration}, {"step_s", o.step}, {"substeps", o.substeps},
            {"output_interval_s", o.output_interval}, {"fixed_graph", o.fixed_graph},
            {"min_hold_s", o.min_hold}, {"reweight_every_step", o.reweight_every_step},
            {"threads", o.threads}, {"cone_skin_m", o.cone_skin}}},
          {"vehicles", vehicles},
          {"tracks", static_cast<int>(tracks.size())}};
}

}  // namespace mast::experiments::traffic
