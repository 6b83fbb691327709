#pragma once
// Random traffic scenes for tests, benchmarks and the scale experiment. Seeded (std::mt19937_64)
// so that a seed gives the same scene everywhere.
#include <cstdint>

#include "mast/dynamics/traffic/traffic_scene.hpp"

namespace mast::dynamics::traffic {

struct VehicleMix {
  double car_share = 0.7;                        // the rest are motorcycles
  double car_length = 4.5, car_width = 1.8;      // m
  double moto_length = 2.0, moto_width = 0.8;    // m
};

/// n vehicles with footprints inside the road, centres uniform in [0, road_length] along Y,
/// no two footprints closer than min_gap (m) in both directions at once (rejection sampling;
/// throws std::runtime_error when n does not fit after many attempts). Speeds are v_y uniform in
/// [speed_min, speed_max], v_x = 0. Classes: 0 = car, 1 = motorcycle.
TrafficScene random_scene(int n, double road_length, double road_width, const VehicleMix& mix,
                          double min_gap, double speed_min, double speed_max, std::uint64_t seed);

/// n vehicles on a jittered grid of `columns` slots across the road and ceil(n / columns) rows
/// spread evenly over road_length, each jittered by up to +-jitter (m) along Y and by the slot's
/// slack across, kept apart by construction (the row pitch must exceed the longest vehicle plus
/// 2 jitter; std::invalid_argument otherwise). For the large scale case, where rejection
/// sampling would be slow. Speed v_y = speed for all.
TrafficScene grid_scene(int n, double road_length, double road_width, int columns,
                        const VehicleMix& mix, double jitter, double speed, std::uint64_t seed);

}  // namespace mast::dynamics::traffic
