#include "mast/dynamics/frames/geodetic.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <string>
#include "mast/common/text.hpp"

namespace mast::dynamics {
namespace {

constexpr double kPi = std::numbers::pi;

// Throws unless |value| <= limit (rad); e.g. "reference latitude = 1.7 rad (97.4 deg) is outside
// [-pi/2, pi/2] rad ([-90, 90] deg)".
void check_angle(const char* what, const char* quantity, double value, double limit,
                 const char* limit_text) {
  if (std::isfinite(value) && std::abs(value) <= limit) return;
  throw std::invalid_argument(std::string(what) + " " + quantity + " = " + common::shortest(value) + " rad (" +
                              common::shortest(rad_to_deg(value)) + " deg) is " +
                              (std::isfinite(value) ? "outside " : "not finite; it must lie in ") +
                              limit_text);
}

}  // namespace

Geodetic geodetic_from_deg(double latitude_deg, double longitude_deg, double height) {
  const Geodetic p{deg_to_rad(latitude_deg), deg_to_rad(longitude_deg), height};
  check_geodetic(p);
  return p;
}

void check_geodetic(const Geodetic& p, const char* what) {
  check_angle(what, "latitude", p.latitude, kPi / 2, "[-pi/2, pi/2] rad ([-90, 90] deg)");
  check_angle(what, "longitude", p.longitude, kPi, "[-pi, pi] rad ([-180, 180] deg)");
  if (!std::isfinite(p.height)) {
    throw std::invalid_argument(std::string(what) + " height = " + common::shortest(p.height) +
                                " m is not finite");
  }
}

double prime_vertical_radius(double latitude) {
  const double s = std::sin(latitude);
  return Wgs84::equatorial_radius / std::sqrt(1.0 - Wgs84::eccentricity_squared * s * s);
}

double meridian_radius(double latitude) {
  const double s = std::sin(latitude);
  const double w2 = 1.0 - Wgs84::eccentricity_squared * s * s;
  return prime_vertical_radius(latitude) * (1.0 - Wgs84::eccentricity_squared) / w2;
}

Eigen::Vector3d geodetic_to_ecef(const Geodetic& p) {
  check_geodetic(p);
  const double n = prime_vertical_radius(p.latitude);
  const double r = (n + p.height) * std::cos(p.latitude);
  return {r * std::cos(p.longitude), r * std::sin(p.longitude),
          (n * (1.0 - Wgs84::eccentricity_squared) + p.height) * std::sin(p.latitude)};
}

Geodetic ecef_to_geodetic(const Eigen::Vector3d& ecef) {
  if (!ecef.allFinite()) {
    throw std::invalid_argument("ECEF point (" + common::shortest(ecef.x()) + ", " + common::shortest(ecef.y()) + ", " +
                                common::shortest(ecef.z()) + ") m is not finite");
  }
  if (ecef.norm() < 1e3) {
    throw std::invalid_argument("ECEF point at " + common::shortest(ecef.norm()) +
                                " m from the Earth's centre: latitude undefined below 1000 m");
  }
  const double e2 = Wgs84::eccentricity_squared;
  const double p = std::hypot(ecef.x(), ecef.y());
  // The normal through the point meets the polar axis e^2 N sin(lat) below the centre, so
  // tan(lat) = (z + e^2 N sin(lat)) / p; iterate from the geocentric latitude.
  double lat = std::atan2(ecef.z(), p * (1.0 - e2));
  for (int i = 0; i < 50; ++i) {
    const double next = std::atan2(ecef.z() + e2 * prime_vertical_radius(lat) * std::sin(lat), p);
    const bool done = std::abs(next - lat) < 1e-15;
    lat = next;
    if (done) break;
  }
  // Height along the normal; well conditioned at the poles and the equator alike.
  const double s = std::sin(lat);
  const double h =
      p * std::cos(lat) + ecef.z() * s - Wgs84::equatorial_radius * std::sqrt(1.0 - e2 * s * s);
  return {lat, std::atan2(ecef.y(), ecef.x()), h};
}

double wrap_angle(double angle) {
  if (angle >= -kPi && angle < kPi) return angle;  // exact when no wrap is needed
  double a = std::fmod(angle + kPi, 2.0 * kPi);
  if (a < 0) a += 2.0 * kPi;
  return a - kPi;
}

}  // namespace mast::dynamics
