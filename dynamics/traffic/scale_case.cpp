#include "mast/dynamics/traffic/scale_case.hpp"

#include <cmath>

#include "mast/dynamics/traffic/random_traffic.hpp"

namespace mast::dynamics::traffic {

TrafficScene scale_case_scene(int n, double road_per_vehicle, std::uint64_t seed) {
  return grid_scene(n, road_per_vehicle * n, 12, 3, VehicleMix{}, 0.5, 10, seed);
}

LaneLessOptions scale_case_options(double duration) {
  LaneLessOptions o;
  o.cones.aov_y = 60 * M_PI / 180;
  o.cones.range_y = 30;  // m: a driver looks 30 m ahead
  o.cones.aov_x = 120 * M_PI / 180;
  o.free_vehicles = FreeVehicles::preferred_speed;
  o.gains.k_y = 1, o.gains.b_y = 1.5, o.gains.g_y = 4, o.gains.k_tilde = 0.2;
  o.gains.k_x = 1, o.gains.b_x = 1.5, o.gains.v_y0 = 10;
  o.duration = duration;
  o.step = 0.1;
  o.output_interval = 0;
  return o;
}

}  // namespace mast::dynamics::traffic
