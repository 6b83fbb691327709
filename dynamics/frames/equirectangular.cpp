#include "mast/dynamics/frames/equirectangular.hpp"

#include <cmath>
#include <iomanip>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include "mast/common/text.hpp"

namespace mast::dynamics {
namespace {

}  // namespace

EquirectangularProjection::EquirectangularProjection(const Geodetic& reference)
    : reference_(reference) {
  check_geodetic(reference, "reference");
  // cos(lat*) -> 0 makes (4.2) singular; 1e-9 rad is 6 mm from the pole.
  if (std::abs(reference.latitude) > std::numbers::pi / 2 - 1e-9) {
    throw std::invalid_argument("reference latitude = " + common::shortest(reference.latitude) +
                                " rad is at a pole: the projection needs |lat*| < pi/2 - 1e-9 rad");
  }
  r_m_ = dynamics::meridian_radius(reference.latitude);
  r_east_ = prime_vertical_radius(reference.latitude) * std::cos(reference.latitude);
}

EquirectangularProjection EquirectangularProjection::from_deg(double latitude_deg,
                                                              double longitude_deg, double height) {
  return EquirectangularProjection(
      Geodetic{deg_to_rad(latitude_deg), deg_to_rad(longitude_deg), height});
}

Eigen::Vector3d EquirectangularProjection::to_local(const Geodetic& p) const {
  check_geodetic(p);
  return {r_m_ * (p.latitude - reference_.latitude),
          r_east_ * wrap_angle(p.longitude - reference_.longitude), p.height - reference_.height};
}

Geodetic EquirectangularProjection::to_geodetic(const Eigen::Vector3d& local) const {
  if (!local.allFinite()) {
    throw std::invalid_argument("local-level point (north " + common::shortest(local.x()) + ", east " +
                                common::shortest(local.y()) + ", up " + common::shortest(local.z()) + ") m is not finite");
  }
  const double lat = reference_.latitude + local.x() / r_m_;
  if (std::abs(lat) > std::numbers::pi / 2) {
    throw std::invalid_argument("north offset x = " + common::shortest(local.x()) + " m gives latitude " +
                                common::shortest(rad_to_deg(lat)) + " deg, outside [-90, 90] deg");
  }
  const double dlon = local.y() / r_east_;  // errata 4 (docs/errata.md): plus, the inverse of (4.2)
  if (std::abs(dlon) > std::numbers::pi) {
    throw std::invalid_argument("east offset y = " + common::shortest(local.y()) +
                                " m exceeds half the parallel circle, " +
                                common::shortest(std::numbers::pi * r_east_) + " m");
  }
  return {lat, wrap_angle(reference_.longitude + dlon), reference_.height + local.z()};
}

Geodetic EquirectangularProjection::to_geodetic(const Eigen::Vector2d& north_east) const {
  return to_geodetic(Eigen::Vector3d(north_east.x(), north_east.y(), 0.0));
}

std::vector<Eigen::Vector2d> team_in_arena_frame(
    const EquirectangularProjection& arena, const std::vector<Geodetic>& physical_fixes,
    const std::vector<Eigen::Vector2d>& virtual_units) {
  std::vector<Eigen::Vector2d> out;
  out.reserve(physical_fixes.size() + virtual_units.size());
  for (std::size_t i = 0; i < physical_fixes.size(); ++i) {
    try {
      out.push_back(arena.to_local(physical_fixes[i]).head<2>());
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("physical unit " + std::to_string(i) + ": " + e.what());
    }
  }
  for (std::size_t i = 0; i < virtual_units.size(); ++i) {
    if (!virtual_units[i].allFinite()) {
      throw std::invalid_argument("virtual unit " + std::to_string(i) + ": position (" +
                                  common::shortest(virtual_units[i].x()) + ", " + common::shortest(virtual_units[i].y()) +
                                  ") m is not finite");
    }
    out.push_back(virtual_units[i]);
  }
  return out;
}

}  // namespace mast::dynamics
