#pragma once
// Equirectangular projection between GPS coordinates and the local-level frame {L} about a
// reference point of the arena (thesis 4.2.4, equations (4.1)-(4.4) with errata 4 of
// docs/errata.md).
//
// {L}: origin at the reference (lat*, lon*, h*), X north, Y east, Z up (thesis 3.1), metres.
// The simulator's frame {S} of 4.2.4 has the same origin and axes, so physical units (GPS) and
// virtual units (simulated, already in {S}) meet in {L} = {S}. The thesis writes (x^L, y^L) for
// the GPS latitude and longitude in degrees; here those are Geodetic in radians.
//
//   (4.1)  x = R_M (lat - lat*)                  (4.3)  lat = lat* + x / R_M
//   (4.2)  y = R_PV cos(lat*) (lon - lon*)       (4.4)  lon = lon* + y / (R_PV cos(lat*))
//          z = h - h*                                    h   = h* + z
//
// with R_M, R_PV evaluated once at lat*. The thesis prints (4.4) with a minus sign (errata 4);
// that would send a unit moving east to a smaller longitude and break the round trip.
// The map is linear in (lat, lon - lon*), so it is exact in both directions up to rounding; its
// error as a map of the Earth grows as about |x| y^2 tan(lat*) / (2 R d) on a baseline of
// length d, a few centimetres per kilometre at mid latitudes.
#include <Eigen/Core>
#include <vector>

#include "mast/dynamics/frames/geodetic.hpp"

namespace mast::dynamics {

class EquirectangularProjection {
 public:
  /// Throws std::invalid_argument (see check_geodetic) for an invalid reference, and for a
  /// reference latitude within 1e-9 rad of +-pi/2, where cos(lat*) -> 0 makes (4.2) singular.
  explicit EquirectangularProjection(const Geodetic& reference);
  static EquirectangularProjection from_deg(double latitude_deg, double longitude_deg,
                                            double height = 0.0);

  const Geodetic& reference() const { return reference_; }
  double meridian_radius() const { return r_m_; }  ///< R_M at lat* (m)
  double east_radius() const { return r_east_; }   ///< R_PV cos(lat*) (m)

  /// (4.1), (4.2): {L} position (north, east, up) of a GPS point, m. The longitude difference
  /// is wrapped to [-pi, pi) so an arena may straddle the antimeridian.
  /// Throws std::invalid_argument for an invalid point (see check_geodetic).
  Eigen::Vector3d to_local(const Geodetic& p) const;

  /// (4.3), (4.4) with errata 4; longitude wrapped to [-pi, pi). Throws std::invalid_argument
  /// naming the offset if a component is not finite, the latitude would leave [-pi/2, pi/2],
  /// or the east offset exceeds half a parallel circle (pi R_PV cos(lat*)).
  Geodetic to_geodetic(const Eigen::Vector3d& local) const;
  /// Same for a point in the {L} = {S} plane at the reference height.
  Geodetic to_geodetic(const Eigen::Vector2d& north_east) const;

 private:
  Geodetic reference_;
  double r_m_ = 0.0;
  double r_east_ = 0.0;
};

/// Thesis 4.2.4: every agent of a mixed team in the arena frame {S} = {L} (north, east; m),
/// physical units first (projected from their GPS fixes by (4.1)-(4.2)), then the virtual units
/// in their given order (already in {S}). Throws std::invalid_argument naming the agent index
/// for an invalid fix or a non-finite virtual position.
std::vector<Eigen::Vector2d> team_in_arena_frame(const EquirectangularProjection& arena,
                                                 const std::vector<Geodetic>& physical_fixes,
                                                 const std::vector<Eigen::Vector2d>& virtual_units);

}  // namespace mast::dynamics
