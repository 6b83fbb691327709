#pragma once
// The lane-less scale case (docs/traffic.md): a straight one-way road 12 m wide, vehicles three
// abreast on a jittered grid with road_per_vehicle metres of road each (2 m: 10,000 vehicles on
// 20 km), 70 % cars 4.5 m x 1.8 m and 30 % motorcycles 2.0 m x 0.8 m, all at 10 m/s; drivers
// look 30 m ahead in a 60-degree cone and across the road in 120-degree cones; the model's gains
// below, 10 Hz graph updates. The same scene runs in SUMO (scripts/bench/sumo_scale_case.py),
// in the benchmarks (tests/benchmarks/bench_traffic.cpp) and in `mast traffic-scale`.
#include <cstdint>

#include "mast/dynamics/traffic/lane_less_simulation.hpp"

namespace mast::dynamics::traffic {

inline constexpr double kScaleRoadPerVehicle = 2.0;  // m

/// n vehicles on n x road_per_vehicle metres (grid_scene with 3 columns, 0.5 m jitter).
TrafficScene scale_case_scene(int n, double road_per_vehicle = kScaleRoadPerVehicle, std::uint64_t seed = 1);

/// The cones and the model; duration s, no samples but the first and last (output_interval 0).
LaneLessOptions scale_case_options(double duration);

}  // namespace mast::dynamics::traffic
