#pragma once
// Config tables of the lane-less traffic experiments (thesis 7-8), read into the
// dynamics/traffic types. Units in the key names; angles in degrees only in keys ending _deg.
//   [road]        width_m = 12
//   [cones]       aov_y_deg (0, 180), range_y_m (> 0, omit: unbounded), aov_x_deg (0, 180),
//                 range_x_m (> 0, omit: across the road)
//   [model]       k_y (1/s^2), b_y (1/s), g_y_m, k_tilde_s, k_x (1/s^2), b_x (1/s), m_per_s,
//                 v_y0_mps, leader_y0_m (omit: g_y + k~ v_y0 ahead of the foremost modelled
//                 vehicle), free_vehicles = "error" | "preferred_speed", min_distance_m
//   [simulation]  duration_s, step_s (graph update period), substeps, output_interval_s,
//                 fixed_graph, min_hold_s (hysteresis), reweight_every_step, threads (0: one
//                 per core; the run does not depend on it), cone_skin_m (>= 0, the cones'
//                 Verlet skin; 0: candidates from scratch at every step)
//   [[vehicles]]  x_m, y_m (centre), vx_mps, vy_mps, length_m, width_m, class (a name),
//                 modelled (default true); unmodelled ones may give a track:
//                 track_t_s, track_x_m, track_y_m (same lengths, t increasing)
// A footprint must lie on the road: 0 <= x_m - width_m/2 and x_m + width_m/2 <= width_m of
// [road]; the message names the file, line, key, value and the limit.
#include <nlohmann/json.hpp>
#include <vector>

#include "mast/dynamics/traffic/lane_less_simulation.hpp"
#include "mast/experiments/config/config_table.hpp"

namespace mast::experiments::traffic {

struct TrafficConfig {
  dynamics::traffic::TrafficScene scene;
  std::vector<dynamics::traffic::UnmodelledTrack> tracks;
  dynamics::traffic::LaneLessOptions options;

  nlohmann::json inputs() const;
};

/// Reads [road], [cones], [model], [simulation] and [[vehicles]] from the config root.
TrafficConfig read_traffic_config(const ConfigTable& root);

}  // namespace mast::experiments::traffic
