#include "mast/fitting/camera/camera_calibration.hpp"

// Eigen/Core must precede the unsupported module, which does not include it itself.
#include <Eigen/Core>
#include <Eigen/QR>
#include <unsupported/Eigen/AutoDiff>

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>
#include <utility>
#include "mast/common/text.hpp"

namespace mast::fitting {

namespace {

[[noreturn]] void fail(const std::string& message) { throw std::invalid_argument(message); }

}  // namespace

Polynomial::Polynomial(double centre, double scale, Eigen::VectorXd coefficients)
    : centre_(centre), scale_(scale), coefficients_(std::move(coefficients)) {
  if (!std::isfinite(centre) || !std::isfinite(scale) || scale <= 0)
    fail("Polynomial: centre " + common::shortest(centre) + " and scale " + common::shortest(scale) +
         " must be finite, scale > 0");
}

Eigen::VectorXd Polynomial::power_coefficients() const {
  // p(u) = sum_k c_k ((u - m) / s)^k = sum_k c_k s^-k sum_j C(k, j) u^j (-m)^(k-j).
  const int n = degree();
  Eigen::VectorXd out = Eigen::VectorXd::Zero(std::max(n + 1, 0));
  for (int k = 0; k <= n; ++k) {
    const double ck = coefficients_[k] / std::pow(scale_, k);
    double binom = 1;  // C(k, j)
    for (int j = 0; j <= k; ++j) {
      out[j] += ck * binom * std::pow(-centre_, k - j);
      binom = binom * (k - j) / (j + 1);
    }
  }
  return out;
}

double Polynomial::derivative(double u) const {
  const int n = degree();
  if (n <= 0) return 0;
  const double t = (u - centre_) / scale_;
  double acc = n * coefficients_[n];
  for (int k = n - 1; k >= 1; --k) acc = acc * t + k * coefficients_[k];
  return acc / scale_;
}

Polynomial fit_polynomial(const std::vector<double>& x, const std::vector<double>& y, int degree,
                          const std::string& what) {
  const std::size_t m = x.size();
  const std::string head = what + ": ";
  const std::string tail = " (" + std::to_string(m) + " markers, degree " +
                           std::to_string(degree) + ")";
  if (degree < 0) fail(head + "polynomial degree " + std::to_string(degree) + " < 0" + tail);
  if (y.size() != m)
    fail(head + std::to_string(m) + " abscissae but " + std::to_string(y.size()) + " values");
  for (std::size_t i = 0; i < m; ++i) {
    if (!std::isfinite(x[i]))
      fail(head + "marker " + std::to_string(i) + " has a non-finite abscissa " + common::shortest(x[i]) + tail);
    if (!std::isfinite(y[i]))
      fail(head + "marker " + std::to_string(i) + " has a non-finite value " + common::shortest(y[i]) + tail);
  }
  const std::size_t n = static_cast<std::size_t>(degree) + 1;
  if (m < n)
    fail(head + std::to_string(m) + " markers are too few for a degree-" + std::to_string(degree) +
         " polynomial, which needs at least " + std::to_string(n));
  std::vector<double> sorted = x;
  std::sort(sorted.begin(), sorted.end());
  const std::size_t distinct =
      static_cast<std::size_t>(std::unique(sorted.begin(), sorted.end()) - sorted.begin());
  if (distinct < n)
    fail(head + "only " + std::to_string(distinct) + " distinct abscissae; a degree-" +
         std::to_string(degree) + " polynomial needs " + std::to_string(n) + tail);

  const double lo = sorted.front(), hi = sorted[distinct - 1];
  const double centre = 0.5 * (lo + hi);
  const double scale = hi > lo ? 0.5 * (hi - lo) : 1.0;
  Eigen::MatrixXd a(static_cast<Eigen::Index>(m), static_cast<Eigen::Index>(n));
  Eigen::VectorXd b(static_cast<Eigen::Index>(m));
  for (std::size_t i = 0; i < m; ++i) {
    const double t = (x[i] - centre) / scale;
    double tk = 1;
    for (std::size_t k = 0; k < n; ++k) {
      a(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) = tk;
      tk *= t;
    }
    b[static_cast<Eigen::Index>(i)] = y[i];
  }
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(a);
  if (qr.rank() < static_cast<Eigen::Index>(n))
    fail(head + "the Vandermonde matrix has rank " + std::to_string(qr.rank()) + " < " +
         std::to_string(n) + tail);
  return Polynomial(centre, scale, qr.solve(b));
}

double polynomial_rms(const Polynomial& p, const std::vector<double>& x,
                      const std::vector<double>& y) {
  if (x.empty()) return 0;
  double s = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double r = y[i] - p(x[i]);
    s += r * r;
  }
  return std::sqrt(s / static_cast<double>(x.size()));
}

const char* divider_name(Divider d) { return d == Divider::d1 ? "D_1" : "D_2"; }

namespace {

void check_positive(double v, const std::string& name) {
  if (!std::isfinite(v) || v <= 0)
    fail("camera calibration: " + name + " = " + common::shortest(v) + " must be finite and > 0");
}

void check_markers(const DividerMarkers& d, Divider which, const CalibrationSpec& spec) {
  const std::string name = std::string("divider ") + divider_name(which);
  if (d.v_c.size() != d.u_c.size() || d.u_l.size() != d.u_c.size())
    fail(name + ": marker arrays differ in size (u^C " + std::to_string(d.u_c.size()) + ", v^C " +
         std::to_string(d.v_c.size()) + ", u^L " + std::to_string(d.u_l.size()) + ")");
  for (std::size_t i = 0; i < d.u_c.size(); ++i)
    if (!std::isfinite(d.u_c[i]) || !std::isfinite(d.v_c[i]) || !std::isfinite(d.u_l[i]))
      fail(name + ": marker " + std::to_string(i) + " of " + std::to_string(d.u_c.size()) +
           " is not finite (u^C " + common::shortest(d.u_c[i]) + ", v^C " + common::shortest(d.v_c[i]) + ", u^L " +
           common::shortest(d.u_l[i]) + "; " + std::to_string(d.u_c.size()) + " markers, degree " +
           std::to_string(spec.degree) + ", divider_degree " + std::to_string(spec.divider_degree) +
           ")");
}

}  // namespace

CalibrationResult calibrate_camera(const DividerMarkers& d1, const DividerMarkers& d2,
                                   const CalibrationSpec& spec) {
  if (!std::isfinite(spec.local.d1_px))
    fail("camera calibration: d_1^L = " + common::shortest(spec.local.d1_px) + " must be finite");
  check_positive(spec.local.d2_px, "d_2^L (road width in {L}, px)");
  check_positive(spec.metres.width_m, "w_act (m)");
  check_positive(spec.metres.width_px, "w_img (px)");
  check_positive(spec.metres.length_m, "l_act (m)");
  check_positive(spec.metres.length_px, "l_img (px)");
  if (!std::isfinite(spec.metres.along_origin_px))
    fail("camera calibration: along_origin_px = " + common::shortest(spec.metres.along_origin_px) +
         " must be finite");
  if (!(spec.outside_tolerance_px >= 0) || !std::isfinite(spec.outside_tolerance_px))
    fail("camera calibration: outside_tolerance_px = " + common::shortest(spec.outside_tolerance_px) +
         " must be finite and >= 0");
  if (!(spec.extrapolation_fraction >= 0))
    fail("camera calibration: extrapolation_fraction = " + common::shortest(spec.extrapolation_fraction) +
         " must be >= 0");
  check_markers(d1, Divider::d1, spec);
  check_markers(d2, Divider::d2, spec);

  CalibrationResult r;
  r.spec = spec;
  r.q1 = fit_polynomial(d1.u_c, d1.v_c, spec.divider_degree, "divider D_1, q_1: u^C -> v^C");
  r.q2 = fit_polynomial(d2.u_c, d2.v_c, spec.divider_degree, "divider D_2, q_2: u^C -> v^C");
  r.p1 = fit_polynomial(d1.u_c, d1.u_l, spec.degree, "divider D_1, p_1: u^C -> u^L");
  r.p2 = fit_polynomial(d2.u_c, d2.u_l, spec.degree, "divider D_2, p_2: u^C -> u^L");
  r.rms_q1_px = polynomial_rms(r.q1, d1.u_c, d1.v_c);
  r.rms_q2_px = polynomial_rms(r.q2, d2.u_c, d2.v_c);
  r.rms_p1_px = polynomial_rms(r.p1, d1.u_c, d1.u_l);
  r.rms_p2_px = polynomial_rms(r.p2, d2.u_c, d2.u_l);
  const DividerMarkers* ds[2] = {&d1, &d2};
  for (int k = 0; k < 2; ++k) {
    const auto [lo, hi] = std::minmax_element(ds[k]->u_c.begin(), ds[k]->u_c.end());
    r.u_min[k] = *lo;
    r.u_max[k] = *hi;
  }
  // Orientation: the mean gap q_2 - q_1 over the markers of both dividers.
  double gap = 0;
  int count = 0;
  for (const auto* d : ds)
    for (double u : d->u_c) {
      gap += r.q2(u) - r.q1(u);
      ++count;
    }
  gap /= count;
  if (!(std::abs(gap) > 1e-9))
    fail("camera calibration: the divider curves D_1 and D_2 coincide in {C} (mean gap " +
         common::shortest(gap) + " px), so d_1^C + d_2^C = 0");
  r.orientation = gap > 0 ? 1.0 : -1.0;
  return r;
}

LocalCoordinates CalibrationResult::to_local(double u_c, double v_c) const {
  const std::string where = "vehicle at (u^C, v^C) = (" + common::shortest(u_c) + ", " + common::shortest(v_c) + ")";
  if (!std::isfinite(u_c) || !std::isfinite(v_c)) fail(where + ": pixel is not finite");
  for (int k = 0; k < 2; ++k) {
    const double span = u_max[k] - u_min[k];
    const double margin = spec.extrapolation_fraction * span;
    if (u_c < u_min[k] - margin || u_c > u_max[k] + margin)
      fail(where + ": u^C is outside the markers of divider " +
           divider_name(k == 0 ? Divider::d1 : Divider::d2) + " [" + common::shortest(u_min[k]) + ", " +
           common::shortest(u_max[k]) + "] by more than " + common::shortest(margin) + " px (extrapolation_fraction " +
           common::shortest(spec.extrapolation_fraction) + ")");
  }
  LocalCoordinates out;
  const double q1u = q1(u_c), q2u = q2(u_c);
  out.d1_c = (v_c - q1u) * orientation;
  out.d2_c = (q2u - v_c) * orientation;
  const double sum = out.d1_c + out.d2_c;
  // Zero up to rounding counts as zero: the interpolation would divide by noise.
  if (!(sum > 1e-9 * (1 + std::abs(q1u) + std::abs(q2u))))
    fail(where + ": d_1^C + d_2^C = " + common::shortest(sum) +
         " px <= 0, the divider curves D_1 and D_2 meet or cross at this u^C");
  if (out.d1_c < -spec.outside_tolerance_px)
    fail(where + ": lies beyond divider D_1 (d_1^C = " + common::shortest(out.d1_c) + " px, tolerance " +
         common::shortest(spec.outside_tolerance_px) + " px)");
  if (out.d2_c < -spec.outside_tolerance_px)
    fail(where + ": lies beyond divider D_2 (d_2^C = " + common::shortest(out.d2_c) + " px, tolerance " +
         common::shortest(spec.outside_tolerance_px) + " px)");
  const Eigen::Vector2d l =
      interpolate_local<double>(out.d1_c, out.d2_c, p1(u_c), p2(u_c), spec.local);
  out.u_l = l[0];
  out.v_l = l[1];
  return out;
}

Eigen::Vector2d CalibrationResult::to_road(double u_c, double v_c) const {
  const LocalCoordinates l = to_local(u_c, v_c);
  return local_to_road<double>(l.u_l, l.v_l, spec.local, spec.metres);
}

ShakeSpread propagate_shake(const CalibrationResult& cal, double u_c, double v_c,
                            const ShakeSpec& spec) {
  if (!std::isfinite(spec.sigma_u_px) || spec.sigma_u_px < 0)
    fail("camera shake: sigma_u_px = " + common::shortest(spec.sigma_u_px) + " must be finite and >= 0");
  if (!std::isfinite(spec.sigma_v_px) || spec.sigma_v_px < 0)
    fail("camera shake: sigma_v_px = " + common::shortest(spec.sigma_v_px) + " must be finite and >= 0");
  if (spec.samples < 2)
    fail("camera shake: samples = " + std::to_string(spec.samples) + " must be >= 2");
  const Eigen::Vector2d centre = cal.to_road(u_c, v_c);  // checks the pixel

  using AD = Eigen::AutoDiffScalar<Eigen::Vector2d>;
  const AD u(u_c, 2, 0), v(v_c, 2, 1);
  const Eigen::Matrix<AD, 2, 1> xy = cal.to_road_unchecked<AD>(u, v);
  ShakeSpread out;
  out.jacobian.row(0) = xy[0].derivatives().transpose();
  out.jacobian.row(1) = xy[1].derivatives().transpose();
  const Eigen::Vector2d var(spec.sigma_u_px * spec.sigma_u_px, spec.sigma_v_px * spec.sigma_v_px);
  out.covariance_linear = out.jacobian * var.asDiagonal() * out.jacobian.transpose();
  out.sigma_x_linear = std::sqrt(out.covariance_linear(0, 0));
  out.sigma_y_linear = std::sqrt(out.covariance_linear(1, 1));

  std::mt19937_64 rng(spec.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  Eigen::Matrix2d m2 = Eigen::Matrix2d::Zero();
  for (int i = 0; i < spec.samples; ++i) {  // Welford
    const double du = spec.sigma_u_px * normal(rng);
    const double dv = spec.sigma_v_px * normal(rng);
    const Eigen::Vector2d p = cal.to_road_unchecked<double>(u_c + du, v_c + dv);
    const Eigen::Vector2d delta = p - mean;
    mean += delta / static_cast<double>(i + 1);
    m2 += delta * (p - mean).transpose();
  }
  out.covariance_mc = m2 / static_cast<double>(spec.samples - 1);
  out.covariance_mc = 0.5 * (out.covariance_mc + out.covariance_mc.transpose()).eval();
  out.mean_shift_mc = mean - centre;
  out.sigma_x_mc = std::sqrt(out.covariance_mc(0, 0));
  out.sigma_y_mc = std::sqrt(out.covariance_mc(1, 1));
  return out;
}

}  // namespace mast::fitting
