#pragma once
// Geodetic coordinates on the WGS84 ellipsoid and the Earth-centred Earth-fixed frame {E}
// (thesis 3.1 and 4.2.4, constants from [Cly02] as the thesis lists them).
//
// Angles are radians everywhere; only functions whose names end in _deg take or give degrees.
#include <Eigen/Core>
#include <numbers>

namespace mast::dynamics {

/// WGS84 as thesis 4.2.4 gives it. The thesis rounds the flattening to 1/298.26; here f and e^2
/// are derived from the two radii it lists (1/f = 298.25716...), so that f = (R_eq - R_p)/R_eq
/// and e^2 = 1 - R_p^2/R_eq^2 = 2f - f^2 hold exactly as the thesis defines them.
struct Wgs84 {
  static constexpr double equatorial_radius = 6378137.00;  ///< R_eq (m)
  static constexpr double polar_radius = 6356752.31;       ///< R_p (m)
  static constexpr double flattening = (equatorial_radius - polar_radius) / equatorial_radius;
  static constexpr double eccentricity_squared =
      1.0 - (polar_radius * polar_radius) / (equatorial_radius * equatorial_radius);
};

constexpr double deg_to_rad(double deg) { return deg * (std::numbers::pi / 180.0); }
constexpr double rad_to_deg(double rad) { return rad * (180.0 / std::numbers::pi); }

/// A point on or above the ellipsoid: latitude and longitude (rad), height above it (m).
struct Geodetic {
  double latitude = 0.0;
  double longitude = 0.0;
  double height = 0.0;
};

/// Geodetic point from degrees (what a GPS receiver reports); validated like check_geodetic.
Geodetic geodetic_from_deg(double latitude_deg, double longitude_deg, double height = 0.0);

/// Throws std::invalid_argument naming the quantity, its value and the limit when latitude is
/// outside [-pi/2, pi/2], longitude outside [-pi, pi] (a wider value is usually degrees passed
/// as radians), or any component is not finite. `what` prefixes the message ("reference", ...).
void check_geodetic(const Geodetic& p, const char* what = "point");

/// Radius of curvature in the prime vertical, R_PV = R_N = R_eq / sqrt(1 - e^2 sin^2(lat)) (m).
double prime_vertical_radius(double latitude);
/// Radius of curvature in the meridian, R_M = R_PV (1 - e^2) / (1 - e^2 sin^2(lat)) (m).
double meridian_radius(double latitude);

/// {E}: origin at the Earth's centre, Z through the north pole, X through (0, 0), Y completing
/// a right-handed frame (thesis 3.1). Standard closed form; metres.
Eigen::Vector3d geodetic_to_ecef(const Geodetic& p);
/// Inverse of geodetic_to_ecef by fixed-point iteration on the latitude (converges by a factor
/// of about e^2 per step for heights well above -R_eq/2). Throws std::invalid_argument if a
/// coordinate is not finite or the point is within 1 km of the Earth's centre.
Geodetic ecef_to_geodetic(const Eigen::Vector3d& ecef);

/// Wraps an angle to [-pi, pi).
double wrap_angle(double angle);

}  // namespace mast::dynamics
