#pragma once
// A synthetic "known road" for testing the 8.3 calibration: a straight road of known width and
// length, a camera that maps road metres to pixels through a known smooth non-linear map, lamp
// posts at known spacing on the two dividers, and the orthographic satellite image {L}.
//
// Road frame (mast): x across from the left edge, y along, z up, metres. The left edge x = 0 is
// the bottom divider D_2 (thesis: d_off is the offset of D_2; left-hand traffic puts the outer
// divider on the left of a carriageway), the right edge x = width is the central divider D_1.
//
// Camera {C}: a pinhole at `position` looking at `look_at` (world up +z, no roll), focal length
// `focal_px`, principal point (cx, cy), then radial distortion of the normalised coordinates,
// (xn, yn) * (1 + k1 r^2 + k2 r^4); u^C to the right, v^C down. With the camera on the D_2
// side (x < 0), D_2 is the nearer, lower curve in the image. Or an orthographic top-down camera:
// u^C = u0 + y / m_per_px, v^C = v0 + (width - x) / m_per_px (no perspective, no distortion).
//
// Satellite {L} (linear, 0.2 m/px by default): u^L = l_img - y / m_per_px
// (l_img = length / m_per_px, so y = (l_img - u^L) l_act / l_img as in 8.3.2) and
// v^L = d_1^L + (width - x) / m_per_px, so D_1 is at v^L = d_1^L and D_2 at d_1^L + d_2^L with
// d_2^L = width / m_per_px.
#include <Eigen/Core>

#include <cstdint>
#include <vector>

#include "mast/fitting/camera/camera_calibration.hpp"

namespace mast::fitting {

struct RoadCamera {
  enum class Kind { perspective, orthographic };
  Kind kind = Kind::perspective;
  // perspective
  Eigen::Vector3d position{-200.0, 80.0, 150.0};  // m: 200 m off the left edge, 150 m up
  Eigen::Vector3d look_at{6.0, 115.0, 0.0};       // m
  double focal_px = 1600;  // the road spans u^C ~ 280..1710, v^C ~ 460..640 in 1920 x 1080
  double cx = 960, cy = 540;
  double k1 = -0.04, k2 = 0.0;  // mild barrel distortion
  // orthographic
  double ortho_m_per_px = 0.2;
  double ortho_u0 = 100, ortho_v0 = 100;

  /// Pixel (u^C, v^C) of the road point (x, y, 0). Throws std::invalid_argument if the point is
  /// behind the camera.
  Eigen::Vector2d project(double x, double y, double road_width_m) const;
};

struct SyntheticRoadSpec {
  double width_m = 12;            // thesis 8.2: 12 m wide
  double length_m = 230;          // thesis 8.2: 230 m stretch
  double marker_spacing_m = 10;   // lamp posts on each divider, from y = 0 to y = length
  double satellite_m_per_px = 0.2;  // thesis 8.3.2: 1 px = 0.2 m
  double satellite_margin_px = 40;  // d_1^L
  RoadCamera camera;
  double marker_noise_px = 0;     // Gaussian noise (per axis) on the marker pixels in {C}
  std::uint64_t seed = 1;
};

struct SyntheticRoad {
  SyntheticRoadSpec spec;
  DividerMarkers d1, d2;     // marker pixels in {C} (noisy if asked) and their exact u^L
  std::vector<double> marker_y_m;  // y of the markers (the same on both dividers)
  CalibrationSpec calibration;     // local frame and metre conversion of this road (degree 3)

  Eigen::Vector2d camera_pixel(double x, double y) const;  // exact, no noise
  Eigen::Vector2d local_pixel(double x, double y) const;   // (u^L, v^L)
};

/// Throws std::invalid_argument for non-positive width, length, spacing or scale, or negative
/// noise.
SyntheticRoad make_synthetic_road(const SyntheticRoadSpec& spec);

/// The 8.3.1 map with exact divider curves and exact along-maps (no fitting): the error the
/// thesis's interpolation itself makes on this camera (the floor no polynomial degree removes).
/// Solves for the point of each divider at the vehicle's u^C by bisection along y.
Eigen::Vector2d exact_curve_to_road(const SyntheticRoad& road, double u_c, double v_c);

}  // namespace mast::fitting
