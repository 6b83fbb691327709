#pragma once
// Switching function and time-optimal feedback law of the double integrator x'' = u, |u| <= a,
// towards a target state (xf, vf). Thesis (3.19)-(3.20), generalised to the target and with the
// two meanings of u kept apart (errata 2, docs/errata.md): everything here is an ACCELERATION
// in m/s^2 and `a` is the acceleration bound (k_theta * beta in the thesis). A pitch command
// would be u / k_theta; that conversion belongs to the quadrotor code, not here.
//
// s(x, v) = (x - xf) + sign(v - vf) (v^2 - vf^2) / (2a) is zero exactly on the states that reach
// the target on one arc of constant u = -a sign(v - vf); for the origin it is (3.19),
// s = x + v|v| / (2a). Written as |v - vf| (v + vf) it needs no branch and loses no digits to
// the difference of squares.
#include <cmath>

namespace mast::solvers {

namespace detail {

/// 2a * s and the magnitude of the terms that formed it, for a rounding-aware zero test.
struct ScaledSwitching {
  double value;  // 2a * s(x, v), m^2/s^2
  double scale;  // size of the terms summed into value
};

inline ScaledSwitching scaled_switching(double x, double v, double xf, double vf,
                                        double a) noexcept {
  const double two_a = 2 * a;
  return {two_a * (x - xf) + std::abs(v - vf) * (v + vf),
          two_a * (std::abs(x) + std::abs(xf)) + v * v + vf * vf};
}

/// States within 1e-12 (relative to the terms of s) of the curve count as on it. States computed
/// along a final arc by forward integration scatter up to ~3e-13 off it (measured over 1e6 random
/// transfers); on the side beyond a vf != 0 branch the exact answer would be a long reversing
/// transfer, while the single arc lands within rounding of the target, which is what was meant.
inline constexpr double kCurveRelativeTolerance = 1e-12;

inline bool on_curve(const ScaledSwitching& s) noexcept {
  return std::abs(s.value) <= kCurveRelativeTolerance * s.scale;
}

inline double sign(double x) noexcept { return static_cast<double>((x > 0) - (x < 0)); }

}  // namespace detail

/// s(x, v) in metres; > 0 above the curve (decelerate first), < 0 below (accelerate first).
inline double switching_function(double x, double v, double xf, double vf, double a) noexcept {
  return detail::scaled_switching(x, v, xf, vf, a).value / (2 * a);
}

/// True when (x, v) lies on the switching curve of target (xf, vf), up to rounding.
inline bool on_switching_curve(double x, double v, double xf, double vf, double a) noexcept {
  return detail::on_curve(detail::scaled_switching(x, v, xf, vf, a));
}

/// Sign of the time-optimal input (3.20): -sign(s) off the curve, -sign(v - vf) on it, 0 at
/// the target.
inline int feedback_sign(double x, double v, double xf, double vf, double a) noexcept {
  const auto s = detail::scaled_switching(x, v, xf, vf, a);
  const double off = -detail::sign(s.value), on = -detail::sign(v - vf);
  return static_cast<int>(detail::on_curve(s) ? on : off);
}

/// u*(x) of (3.20) as an acceleration: a * feedback_sign(...), m/s^2.
inline double feedback_acceleration(double x, double v, double xf, double vf, double a) noexcept {
  return a * feedback_sign(x, v, xf, vf, a);
}

}  // namespace mast::solvers
