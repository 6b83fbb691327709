#include "mast/fitting/traffic_data/road_axis.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "mast/common/text.hpp"

namespace mast::fitting {

RoadAxis road_axis_through(double origin_x, double origin_y, double direction_x, double direction_y,
                           const std::string& what) {
  const double n = std::hypot(direction_x, direction_y);
  if (!std::isfinite(origin_x) || !std::isfinite(origin_y) || !std::isfinite(n) || !(n > 0)) {
    throw std::invalid_argument(what + ": road axis through (" + common::shortest(origin_x) + ", " +
                                common::shortest(origin_y) + ") along (" + common::shortest(direction_x) +
                                ", " + common::shortest(direction_y) +
                                ") needs finite values and a direction of non-zero length");
  }
  RoadAxis a;
  a.centre_x = origin_x, a.centre_y = origin_y;
  a.axis_x = direction_x / n, a.axis_y = direction_y / n;
  a.normal_x = -a.axis_y, a.normal_y = a.axis_x;
  return a;
}

RoadAxis principal_road_axis(const std::vector<double>& px, const std::vector<double>& py, double motion_x,
                             double motion_y) {
  if (px.empty() || px.size() != py.size()) {
    throw std::invalid_argument("principal_road_axis: needs as many x as y and at least one point");
  }
  double cx = 0, cy = 0;
  for (std::size_t i = 0; i < px.size(); ++i) cx += px[i], cy += py[i];
  cx /= static_cast<double>(px.size());
  cy /= static_cast<double>(px.size());
  double sxx = 0, sxy = 0, syy = 0;
  for (std::size_t i = 0; i < px.size(); ++i) {
    const double dx = px[i] - cx, dy = py[i] - cy;
    sxx += dx * dx, sxy += dx * dy, syy += dy * dy;
  }
  const double angle = 0.5 * std::atan2(2 * sxy, sxx - syy);
  double ex = std::cos(angle), ey = std::sin(angle);
  if (ex * motion_x + ey * motion_y < 0) ex = -ex, ey = -ey;
  RoadAxis a;
  a.centre_x = cx, a.centre_y = cy;
  a.axis_x = ex, a.axis_y = ey;
  a.normal_x = -ey, a.normal_y = ex;  // left of the direction of travel
  return a;
}

void FootprintExtent::add(const RoadAxis& a, double px, double py, double half_width) {
  const double along = a.along(px, py), across = a.across(px, py);
  along_min = std::min(along_min, along);
  left = std::max(left, across + half_width);
  right = std::min(right, across - half_width);
}

}  // namespace mast::fitting
