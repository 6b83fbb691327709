#pragma once
// Camera-to-road calibration of the lane-less traffic experiment (thesis 8.3.1-8.3.2).
// Vehicles tracked in the camera image {C} are mapped to the orthographic
// ("satellite") image {L} with polynomials fitted to static markers (lamp posts) on the two
// road dividers D_1 and D_2, then to metres in mast's road frame (x across the road from its
// left edge, y along it). See docs/camera_calibration.md.
//
// Frames and letters (the thesis's 8.3.2 swaps u and v relative to 8.3.1; mast follows 8.3.1):
//   {C}: camera pixels (u^C, v^C); the road runs roughly along u^C, each divider is a curve
//        v^C = q_k(u^C) in the image.
//   {L}: satellite pixels (u^L, v^L); u^L along the dividers, v^L across them. D_1 lies on
//        v^L = d_1^L, D_2 on v^L = d_1^L + d_2^L (d_2^L: width of the road in {L}).
//   x-y: metres; y from the along coordinate u^L, x from the across coordinate v^L.
//
// Distances d_1^C, d_2^C of a vehicle from D_1, D_2 are measured along v^C at the vehicle's
// u^C (vertical image distance to the fitted divider curves), signed so that both are >= 0
// between the dividers:  d_1^C = s (v^C - q_1(u^C)),  d_2^C = s (q_2(u^C) - v^C), where
// s = +1 if v^C grows from D_1 to D_2 in the image and -1 otherwise (found from the markers).
// Then, exactly as 8.3.1 defines them,
//   u^L = (d_2^C p_1(u^C) + d_1^C p_2(u^C)) / (d_1^C + d_2^C),
//   v^L = d_1^L + d_1^C / (d_1^C + d_2^C) d_2^L,
// and (8.3.2 with the letters fixed)
//   x = (v^L - d_off) w_act / w_img   (left edge D_1: d_off = d_1^L)
//   x = (d_off - v^L) w_act / w_img   (left edge D_2: d_off = d_1^L + d_2^L; the default)
//   y = (u^L - o) l_act / l_img       or, reversed (thesis form, the default), (o - u^L) ...
// with o the u^L of y = 0 (the thesis's l_img).
#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

namespace mast::fitting {

/// A polynomial in t = (u - centre) / scale, coefficients in ascending powers of t.
class Polynomial {
 public:
  Polynomial() = default;
  Polynomial(double centre, double scale, Eigen::VectorXd coefficients);

  int degree() const { return static_cast<int>(coefficients_.size()) - 1; }
  double centre() const { return centre_; }
  double scale() const { return scale_; }
  const Eigen::VectorXd& coefficients() const { return coefficients_; }
  /// Coefficients in ascending powers of u itself (may be badly scaled for large u).
  Eigen::VectorXd power_coefficients() const;

  /// Horner evaluation; T is double or an Eigen::AutoDiffScalar.
  template <class T>
  T operator()(const T& u) const {
    const T t = (u - centre_) / scale_;
    const int n = degree();
    if (n <= 0) return t * 0.0 + (n == 0 ? coefficients_[0] : 0.0);
    T acc = t * coefficients_[n] + coefficients_[n - 1];
    for (int k = n - 2; k >= 0; --k) acc = acc * t + coefficients_[k];
    return acc;
  }
  /// d/du at u.
  double derivative(double u) const;

 private:
  double centre_ = 0, scale_ = 1;
  Eigen::VectorXd coefficients_;
};

/// Least-squares fit of degree `degree` to (x_i, y_i): Householder QR (column pivoting) of the
/// Vandermonde matrix in t = (x - centre) / scale, centre the midpoint of the x range and scale
/// its half width. `what` names the data in messages (e.g. "divider D_1, p_1: u^C -> u^L").
/// Throws std::invalid_argument naming `what`, the number of points and the degree when: the
/// degree is negative, x and y differ in size, a value is not finite, there are fewer points (or
/// distinct x values) than coefficients.
Polynomial fit_polynomial(const std::vector<double>& x, const std::vector<double>& y, int degree,
                          const std::string& what);

/// Root-mean-square of y_i - p(x_i).
double polynomial_rms(const Polynomial& p, const std::vector<double>& x,
                      const std::vector<double>& y);

enum class Divider { d1, d2 };
const char* divider_name(Divider d);  // "D_1", "D_2"

/// Static markers on one divider: camera pixels and the along-divider satellite coordinate u^L
/// (their v^L is the divider's constant d_1^L or d_1^L + d_2^L).
struct DividerMarkers {
  std::vector<double> u_c, v_c;  // px in {C}
  std::vector<double> u_l;       // px in {L}
};

/// Geometry of the satellite image {L} (pixels).
struct LocalLevelFrame {
  double d1_px = 40;  // d_1^L: v^L of D_1 (distance of D_1 from the u-axis)
  double d2_px = 60;  // d_2^L: width of the road in {L}, > 0
};

/// 8.3.2, pixels of {L} to metres (letters fixed: along -> y, across -> x).
struct MetreConversion {
  double width_m = 12;     // w_act
  double width_px = 60;    // w_img (normally d_2^L)
  double length_m = 230;   // l_act
  double length_px = 1150; // l_img
  double along_origin_px = 1150;  // u^L at y = 0 (the thesis uses l_img)
  bool along_reversed = true;     // y grows as u^L decreases (thesis: y = (l_img - .) l_act/l_img)
  Divider left_edge = Divider::d2;  // x = 0 on this divider (thesis: d_off is the offset of D_2)
};

struct CalibrationSpec {
  int degree = 3;          // of p_1, p_2 : u^C -> u^L
  int divider_degree = 3;  // of q_1, q_2 : u^C -> v^C (divider curves in {C})
  LocalLevelFrame local;
  MetreConversion metres;
  double outside_tolerance_px = 1.0;  // a vehicle may lie this far (in v^C) beyond a divider
  double extrapolation_fraction = 0.15;  // allowed u^C beyond a divider's markers, x span
};

/// (u^L, v^L) from the distances and the two along-maps at the vehicle's u^C (8.3.1).
template <class T>
Eigen::Matrix<T, 2, 1> interpolate_local(const T& d1_c, const T& d2_c, const T& p1, const T& p2,
                                         const LocalLevelFrame& f) {
  const T sum = d1_c + d2_c;
  Eigen::Matrix<T, 2, 1> out;
  out[0] = (d2_c * p1 + d1_c * p2) / sum;
  out[1] = d1_c / sum * f.d2_px + f.d1_px;
  return out;
}

/// (x, y) metres from (u^L, v^L) (8.3.2, letters fixed).
template <class T>
Eigen::Matrix<T, 2, 1> local_to_road(const T& u_l, const T& v_l, const LocalLevelFrame& f,
                                     const MetreConversion& m) {
  Eigen::Matrix<T, 2, 1> out;
  const double sx = m.width_m / m.width_px, sy = m.length_m / m.length_px;
  if (m.left_edge == Divider::d1)
    out[0] = (v_l - f.d1_px) * sx;
  else
    out[0] = (v_l - (f.d1_px + f.d2_px)) * (-sx);
  if (m.along_reversed)
    out[1] = (u_l - m.along_origin_px) * (-sy);
  else
    out[1] = (u_l - m.along_origin_px) * sy;
  return out;
}

struct LocalCoordinates {
  double u_l = 0, v_l = 0;    // px in {L}
  double d1_c = 0, d2_c = 0;  // px in {C}, along v^C
};

struct CalibrationResult {
  Polynomial p1, p2;  // u^C -> u^L on D_1, D_2
  Polynomial q1, q2;  // u^C -> v^C: the divider curves in {C}
  double rms_p1_px = 0, rms_p2_px = 0;  // residual RMS of p_k at its markers, px in {L}
  double rms_q1_px = 0, rms_q2_px = 0;  // residual RMS of q_k at its markers, px in {C}
  double orientation = 1;  // s: +1 if v^C grows from D_1 to D_2
  double u_min[2] = {0, 0}, u_max[2] = {0, 0};  // u^C range of the markers of D_1, D_2
  CalibrationSpec spec;

  /// The 8.3.1 map with its checks. Throws std::invalid_argument for non-finite pixels, a u^C
  /// too far outside a divider's markers, a vehicle more than outside_tolerance_px beyond a
  /// divider (naming it and d_k^C), or d_1^C + d_2^C <= 0 (the divider curves meet or cross).
  LocalCoordinates to_local(double u_c, double v_c) const;
  /// (x, y) metres, with the checks of to_local.
  Eigen::Vector2d to_road(double u_c, double v_c) const;

  /// The same map without checks (signed distances extrapolate smoothly); T may be AutoDiff.
  template <class T>
  Eigen::Matrix<T, 2, 1> to_road_unchecked(const T& u_c, const T& v_c) const {
    const T d1 = (v_c - q1(u_c)) * orientation;
    const T d2 = (q2(u_c) - v_c) * orientation;
    const Eigen::Matrix<T, 2, 1> l = interpolate_local<T>(d1, d2, p1(u_c), p2(u_c), spec.local);
    return local_to_road<T>(l[0], l[1], spec.local, spec.metres);
  }
};

/// Fits q_k and p_k to the markers of each divider. Throws std::invalid_argument naming the
/// divider for: size mismatches, non-finite values, too few markers for the degrees, a bad
/// frame (d_2^L, w_img, l_img, w_act, l_act not positive and finite), dividers that coincide.
CalibrationResult calibrate_camera(const DividerMarkers& d1, const DividerMarkers& d2,
                                   const CalibrationSpec& spec);

/// Camera shake: independent Gaussian pixel errors of the vehicle in {C}.
struct ShakeSpec {
  double sigma_u_px = 10;  // thesis 8.3.1: 10 px along u
  double sigma_v_px = 12;  // thesis 8.3.1: 12 px along v
  int samples = 20000;     // Monte Carlo draws
  std::uint64_t seed = 1;
};

struct ShakeSpread {
  Eigen::Matrix2d jacobian;             // d(x, y) / d(u^C, v^C), m/px (AutoDiff)
  Eigen::Matrix2d covariance_linear;    // J diag(su^2, sv^2) J^T, m^2
  Eigen::Matrix2d covariance_mc;        // sample covariance, m^2
  Eigen::Vector2d mean_shift_mc;        // mean of the draws minus the unperturbed point, m
  double sigma_x_linear = 0, sigma_y_linear = 0;  // m
  double sigma_x_mc = 0, sigma_y_mc = 0;          // m
};

/// Propagates shake at the vehicle pixel (u_c, v_c) through to_road_unchecked, by
/// linearisation and by Monte Carlo (std::mt19937_64 seeded with spec.seed). Throws
/// std::invalid_argument for negative/non-finite sigmas, samples < 2, or a pixel to_road rejects.
ShakeSpread propagate_shake(const CalibrationResult& cal, double u_c, double v_c,
                            const ShakeSpec& spec = {});

}  // namespace mast::fitting
