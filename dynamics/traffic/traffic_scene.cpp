#include "mast/dynamics/traffic/traffic_scene.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace mast::dynamics::traffic {

namespace {

[[noreturn]] void fail(int i, const char* what, double value, const std::string& limit) {
  std::ostringstream msg;
  msg << "traffic scene: vehicle " << i << ": " << what << " = " << value << " " << limit;
  throw std::invalid_argument(msg.str());
}

}  // namespace

void validate_scene(const TrafficScene& scene, bool on_road) {
  const double d = scene.road.width;
  if (!(std::isfinite(d) && d > 0)) {
    std::ostringstream msg;
    msg << "traffic scene: road width = " << d << " m must be positive and finite";
    throw std::invalid_argument(msg.str());
  }
  for (int i = 0; i < scene.size(); ++i) {
    const Vehicle& v = scene.vehicles[static_cast<std::size_t>(i)];
    if (!std::isfinite(v.x)) fail(i, "x", v.x, "m must be finite");
    if (!std::isfinite(v.y)) fail(i, "y", v.y, "m must be finite");
    if (!std::isfinite(v.vx)) fail(i, "vx", v.vx, "m/s must be finite");
    if (!std::isfinite(v.vy)) fail(i, "vy", v.vy, "m/s must be finite");
    if (!(std::isfinite(v.length) && v.length > 0)) fail(i, "length", v.length, "m must be > 0");
    if (!(std::isfinite(v.width) && v.width > 0)) fail(i, "width", v.width, "m must be > 0");
    if (on_road && v.left() < 0) {
      std::ostringstream limit;
      limit << "m: the footprint's left side x - width/2 = " << v.left()
            << " m is outside the road (must be >= 0)";
      fail(i, "x", v.x, limit.str());
    }
    if (on_road && v.right() > d) {
      std::ostringstream limit;
      limit << "m: the footprint's right side x + width/2 = " << v.right()
            << " m is outside the road (must be <= road width " << d << " m)";
      fail(i, "x", v.x, limit.str());
    }
    if (!scene.class_names.empty() &&
        (v.vehicle_class < 0 || v.vehicle_class >= static_cast<int>(scene.class_names.size()))) {
      std::ostringstream limit;
      limit << "is not a class index in [0, " << scene.class_names.size() << ")";
      fail(i, "vehicle_class", v.vehicle_class, limit.str());
    }
  }
}

OffRoad farthest_off_road(const TrafficScene& scene) {
  OffRoad out;
  for (int i = 0; i < scene.size(); ++i) {
    const Vehicle& v = scene.vehicles[static_cast<std::size_t>(i)];
    const double reach = std::max(-v.left(), v.right() - scene.road.width);
    if (reach > out.reach) out.reach = reach, out.vehicle = i;
  }
  return out;
}

double off_road(const TrafficScene& scene) { return farthest_off_road(scene).reach; }

}  // namespace mast::dynamics::traffic
