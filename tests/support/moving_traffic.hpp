#pragma once
// Scenes and options shared by the tests that compare lane-less runs bit for bit (threads,
// road segments): vehicles three abreast with random speeds and lateral drifts, so that they
// overtake and the graphs switch, with the scale case's cones and gains (range 30 m ahead).
#include <cstdint>
#include <random>

#include "mast/dynamics/traffic/lane_less_simulation.hpp"
#include "mast/dynamics/traffic/random_traffic.hpp"

namespace mast::testing {

struct MovingTraffic {
  int vehicles = 900;
  double road_per_row = 6.5;             // m per row of three
  double speed_min = 6, speed_span = 8;  // m/s: v_y uniform in [min, min + span]
  double modelled_share = 1;             // the rest are unmodelled (at their scene velocity)
};

inline dynamics::traffic::TrafficScene moving_scene(std::uint64_t seed, const MovingTraffic& m = {}) {
  namespace tr = dynamics::traffic;
  tr::TrafficScene s = tr::grid_scene(m.vehicles, m.road_per_row * m.vehicles / 3, 12, 3, tr::VehicleMix{}, 0.5, 10, seed);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0, 1);
  for (tr::Vehicle& v : s.vehicles) {
    v.vy = m.speed_min + m.speed_span * unit(rng);
    v.vx = unit(rng) - 0.5;
    if (m.modelled_share < 1) v.modelled = unit(rng) < m.modelled_share;
  }
  return s;
}

/// 2 s at 10 Hz, 2 RK4 substeps, a sample at every update, m = 0.2.
inline dynamics::traffic::LaneLessOptions moving_options(int threads) {
  namespace tr = dynamics::traffic;
  tr::LaneLessOptions o;
  o.cones.aov_y = 60 * M_PI / 180;
  o.cones.range_y = 30;
  o.cones.aov_x = 120 * M_PI / 180;
  o.free_vehicles = tr::FreeVehicles::preferred_speed;
  o.gains.k_y = 1, o.gains.b_y = 1.5, o.gains.g_y = 4, o.gains.k_tilde = 0.2;
  o.gains.m = 0.2;
  o.duration = 2;
  o.step = 0.1;
  o.substeps = 2;
  o.output_interval = 0.1;
  o.threads = threads;
  return o;
}

}  // namespace mast::testing
