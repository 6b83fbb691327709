#pragma once
// Case S3 of thesis 8.4.2 (Fig. 8.9b) as tests and benchmarks of the identification use it:
// five modelled cars and a replayed slow truck on a 12 m road, the sparse-regime gains of
// experiments/traffic/sparse_overtaking.toml, 15 s at 10 Hz. Same scene as
// experiments/traffic_fit/identifiability.toml.
#include <cmath>

#include "mast/dynamics/traffic/lane_less_simulation.hpp"

namespace mast::testing {

inline dynamics::traffic::TrafficScene s3_scene() {
  namespace tr = dynamics::traffic;
  tr::TrafficScene s;
  s.road.width = 12;
  auto car = [](double x, double y, double vy, bool modelled = true) {
    tr::Vehicle v;
    v.x = x, v.y = y, v.vy = vy, v.modelled = modelled;
    return v;
  };
  s.vehicles = {car(5.0, 70, 14), car(9.6, 45, 10, false), car(10.8, 26, 12), car(6.5, 31, 13),
                car(3.0, 6, 13), car(8.0, 12, 12.5)};
  s.vehicles[1].length = 8, s.vehicles[1].width = 2.5;
  return s;
}

inline dynamics::traffic::LaneLessOptions s3_options() {
  dynamics::traffic::LaneLessOptions o;
  o.cones.aov_y = 30.0 * M_PI / 180;
  o.gains.k_y = 0.4, o.gains.b_y = 1.2, o.gains.g_y = 5, o.gains.k_tilde = 0.3;
  o.gains.k_x = 0.6, o.gains.b_x = 1.4, o.gains.m = 0.2, o.gains.v_y0 = 14;
  o.duration = 15;
  o.step = 0.1;
  return o;
}

}  // namespace mast::testing
