#include "mast/dynamics/traffic/random_traffic.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>

namespace mast::dynamics::traffic {

namespace {

Vehicle of_class(bool car, const VehicleMix& mix) {
  Vehicle v;
  v.vehicle_class = car ? 0 : 1;
  v.length = car ? mix.car_length : mix.moto_length;
  v.width = car ? mix.car_width : mix.moto_width;
  return v;
}

bool apart(const Vehicle& a, const Vehicle& b, double gap) {
  return std::abs(a.x - b.x) >= (a.width + b.width) / 2 + gap ||
         std::abs(a.y - b.y) >= (a.length + b.length) / 2 + gap;
}

}  // namespace

TrafficScene random_scene(int n, double road_length, double road_width, const VehicleMix& mix,
                          double min_gap, double speed_min, double speed_max, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0, 1);
  TrafficScene scene;
  scene.road.width = road_width;
  scene.class_names = {"car", "motorcycle"};
  const int max_attempts = 2000;
  for (int i = 0; i < n; ++i) {
    Vehicle v = of_class(unit(rng) < mix.car_share, mix);
    bool placed = false;
    for (int attempt = 0; attempt < max_attempts && !placed; ++attempt) {
      v.x = v.width / 2 + unit(rng) * (road_width - v.width);
      v.y = unit(rng) * road_length;
      placed = std::all_of(scene.vehicles.begin(), scene.vehicles.end(),
                           [&](const Vehicle& o) { return apart(v, o, min_gap); });
    }
    if (!placed) {
      std::ostringstream msg;
      msg << "random_scene: vehicle " << i << " of " << n << " does not fit on " << road_length
          << " m x " << road_width << " m with gap " << min_gap << " m";
      throw std::runtime_error(msg.str());
    }
    v.vy = speed_min + unit(rng) * (speed_max - speed_min);
    scene.vehicles.push_back(v);
  }
  return scene;
}

TrafficScene grid_scene(int n, double road_length, double road_width, int columns,
                        const VehicleMix& mix, double jitter, double speed, std::uint64_t seed) {
  if (n < 1 || columns < 1) throw std::invalid_argument("grid_scene: n and columns must be >= 1");
  const int rows = (n + columns - 1) / columns;
  const double pitch = road_length / rows;
  const double longest = std::max(mix.car_length, mix.moto_length);
  if (!(pitch > longest + 2 * jitter)) {
    std::ostringstream msg;
    msg << "grid_scene: row pitch " << pitch << " m must exceed the longest vehicle (" << longest
        << " m) plus 2 jitter (" << 2 * jitter << " m)";
    throw std::invalid_argument(msg.str());
  }
  const double slot = road_width / columns;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0, 1);
  TrafficScene scene;
  scene.road.width = road_width;
  scene.class_names = {"car", "motorcycle"};
  scene.vehicles.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    Vehicle v = of_class(unit(rng) < mix.car_share, mix);
    const int row = i / columns, column = i % columns;
    const double slack = std::max(0.0, slot - v.width);
    v.x = column * slot + v.width / 2 + unit(rng) * slack;
    v.y = (row + 0.5) * pitch + (2 * unit(rng) - 1) * jitter;
    v.vy = speed;
    scene.vehicles.push_back(v);
  }
  return scene;
}

}  // namespace mast::dynamics::traffic
