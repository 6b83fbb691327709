#pragma once
// A straight road axis in a plane of metres (map or network coordinates), and the footprint
// extent of points about it: the projection the drone and simulator readers share.
//   along(p)  = (p - centre).axis         (direction of travel)
//   across(p) = (p - centre).normal       (normal = axis turned +90 deg: positive to the left)
// The road frame of the trajectory schema is then y = along(p) - y0, x = left_edge - across(p).
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace mast::fitting {

struct RoadAxis {
  double centre_x = 0, centre_y = 0;  // a point of the axis
  double axis_x = 1, axis_y = 0;      // unit direction of travel
  double normal_x = 0, normal_y = 1;  // unit left normal

  double along(double px, double py) const { return (px - centre_x) * axis_x + (py - centre_y) * axis_y; }
  double across(double px, double py) const { return (px - centre_x) * normal_x + (py - centre_y) * normal_y; }
};

/// The axis through `origin` along `direction` (any length > 0). Throws std::invalid_argument
/// naming `what` for a direction of zero length or a non-finite value.
RoadAxis road_axis_through(double origin_x, double origin_y, double direction_x, double direction_y,
                           const std::string& what);

/// The principal axis of the points (px[i], py[i]): centre their mean, axis the eigenvector of
/// the largest eigenvalue of their 2x2 covariance, oriented so that axis.(motion) >= 0 (callers
/// pass the sum of the vehicles' last-minus-first displacements). Needs at least one point.
RoadAxis principal_road_axis(const std::vector<double>& px, const std::vector<double>& py, double motion_x,
                             double motion_y);

/// The extent of footprints about an axis: the smallest along, the largest across + half width
/// (left) and the smallest across - half width (right).
struct FootprintExtent {
  double along_min = std::numeric_limits<double>::infinity();
  double left = -std::numeric_limits<double>::infinity();
  double right = std::numeric_limits<double>::infinity();

  void add(const RoadAxis& a, double px, double py, double half_width);
};

}  // namespace mast::fitting
