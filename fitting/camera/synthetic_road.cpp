#include "mast/fitting/camera/synthetic_road.hpp"

#include <Eigen/Geometry>

#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include "mast/common/text.hpp"

namespace mast::fitting {

namespace {

void check_positive(double v, const char* name) {
  if (!std::isfinite(v) || v <= 0)
    throw std::invalid_argument(std::string("synthetic road: ") + name + " = " + common::shortest(v) +
                                " must be finite and > 0");
}

}  // namespace

Eigen::Vector2d RoadCamera::project(double x, double y, double road_width_m) const {
  if (kind == Kind::orthographic)
    return {ortho_u0 + y / ortho_m_per_px, ortho_v0 + (road_width_m - x) / ortho_m_per_px};
  const Eigen::Vector3d forward = (look_at - position).normalized();
  const Eigen::Vector3d right = forward.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d down = forward.cross(right);
  const Eigen::Vector3d d = Eigen::Vector3d(x, y, 0.0) - position;
  const double zc = d.dot(forward);
  if (!(zc > 1e-6))
    throw std::invalid_argument("synthetic road: road point (" + common::shortest(x) + ", " + common::shortest(y) +
                                ") m is behind the camera");
  const double xn = d.dot(right) / zc, yn = d.dot(down) / zc;
  const double r2 = xn * xn + yn * yn;
  const double f = 1 + k1 * r2 + k2 * r2 * r2;
  return {cx + focal_px * xn * f, cy + focal_px * yn * f};
}

Eigen::Vector2d SyntheticRoad::camera_pixel(double x, double y) const {
  return spec.camera.project(x, y, spec.width_m);
}

Eigen::Vector2d SyntheticRoad::local_pixel(double x, double y) const {
  const double s = spec.satellite_m_per_px;
  return {spec.length_m / s - y / s, spec.satellite_margin_px + (spec.width_m - x) / s};
}

SyntheticRoad make_synthetic_road(const SyntheticRoadSpec& spec) {
  check_positive(spec.width_m, "width_m");
  check_positive(spec.length_m, "length_m");
  check_positive(spec.marker_spacing_m, "marker_spacing_m");
  check_positive(spec.satellite_m_per_px, "satellite_m_per_px");
  if (!std::isfinite(spec.marker_noise_px) || spec.marker_noise_px < 0)
    throw std::invalid_argument("synthetic road: marker_noise_px = " + common::shortest(spec.marker_noise_px) +
                                " must be finite and >= 0");
  SyntheticRoad road;
  road.spec = spec;
  std::mt19937_64 rng(spec.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  const int n = static_cast<int>(std::floor(spec.length_m / spec.marker_spacing_m + 1e-9)) + 1;
  for (int i = 0; i < n; ++i) road.marker_y_m.push_back(i * spec.marker_spacing_m);
  const double x_of[2] = {spec.width_m, 0.0};  // D_1 right edge, D_2 left edge
  DividerMarkers* ds[2] = {&road.d1, &road.d2};
  for (int k = 0; k < 2; ++k)
    for (double y : road.marker_y_m) {
      const Eigen::Vector2d c = road.camera_pixel(x_of[k], y);
      ds[k]->u_c.push_back(c[0] + spec.marker_noise_px * normal(rng));
      ds[k]->v_c.push_back(c[1] + spec.marker_noise_px * normal(rng));
      ds[k]->u_l.push_back(road.local_pixel(x_of[k], y)[0]);
    }
  const double s = spec.satellite_m_per_px;
  CalibrationSpec& c = road.calibration;
  c.local.d1_px = spec.satellite_margin_px;
  c.local.d2_px = spec.width_m / s;
  c.metres.width_m = spec.width_m;
  c.metres.width_px = spec.width_m / s;
  c.metres.length_m = spec.length_m;
  c.metres.length_px = spec.length_m / s;
  c.metres.along_origin_px = spec.length_m / s;
  c.metres.along_reversed = true;
  c.metres.left_edge = Divider::d2;
  return road;
}

namespace {

// y on the divider at x_div whose image has abscissa u_c (bisection; u^C monotone along it).
double divider_y_at_u(const SyntheticRoad& road, double x_div, double u_c) {
  const double len = road.spec.length_m;
  double lo = -0.25 * len, hi = 1.25 * len;
  const double flo = road.camera_pixel(x_div, lo)[0] - u_c;
  const double fhi = road.camera_pixel(x_div, hi)[0] - u_c;
  if (flo * fhi > 0)
    throw std::invalid_argument("exact_curve_to_road: u^C = " + common::shortest(u_c) +
                                " is not on the divider at x = " + common::shortest(x_div) + " m");
  const bool rising = fhi > flo;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    const double f = road.camera_pixel(x_div, mid)[0] - u_c;
    if ((f < 0) == rising)
      lo = mid;
    else
      hi = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

Eigen::Vector2d exact_curve_to_road(const SyntheticRoad& road, double u_c, double v_c) {
  const double x_div[2] = {road.spec.width_m, 0.0};
  double q[2], p[2];
  for (int k = 0; k < 2; ++k) {
    const double y = divider_y_at_u(road, x_div[k], u_c);
    q[k] = road.camera_pixel(x_div[k], y)[1];
    p[k] = road.local_pixel(x_div[k], y)[0];
  }
  const double s = q[1] > q[0] ? 1.0 : -1.0;
  const double d1 = s * (v_c - q[0]), d2 = s * (q[1] - v_c);
  const Eigen::Vector2d l = interpolate_local<double>(d1, d2, p[0], p[1], road.calibration.local);
  return local_to_road<double>(l[0], l[1], road.calibration.local, road.calibration.metres);
}

}  // namespace mast::fitting
