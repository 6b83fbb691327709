#pragma once
// Minimum-time transfer of the double integrator x'' = u, |u| <= a (a: acceleration bound,
// m/s^2) from (x0, v0) to (xf, vf), in closed form.
//
// Derivation. By Pontryagin the optimal u is bang-bang with at most one switch, so only two
// profiles are candidates: sigma = +1 (u = +a, then -a) and sigma = -1 (u = -a, then +a). With
// d = xf - x0 and vp the velocity at the switch, each arc covers (vp^2 - v^2) / (2 sigma a), so
//     vp^2 = sigma a d + (v0^2 + vf^2) / 2,   vp = sigma sqrt(.),
//     t1 = (sqrt(.) - sigma v0) / a,  t2 = (sqrt(.) - sigma vf) / a,  T = t1 + t2.
// The optimal profile is the one whose first input is the feedback law's: sigma = -sign(s(x0,
// v0)) (see switching_curve.hpp). For s < 0 one shows sqrt(.) > max(v0, vf), so t1, t2 > 0;
// the other candidates are infeasible or slower (the tests check both); s > 0 is the mirror
// image. On the curve (s = 0) one arc suffices: u = -a sign(v0 - vf) for |v0 - vf| / a,
// and the switch time equals the duration. At the target everything is zero.
// For vf != 0 the minimum time is discontinuous across one branch of the curve (just beyond
// it the transfer must reverse); states within rounding of the curve get the single arc.
//
// Cost: one sqrt, one division, a few multiply-adds and selects; no allocation, no exceptions
// (7-11 ns a call on the 2-core development machine, 2-3x a bare sqrt + division; see
// tests/benchmarks/bench_time_optimal.cpp).
// Inputs are not checked here (that would cost a branch per call): validate them once with
// validate_transfer_inputs, which throws with the quantity, its value and its limit.
#include <algorithm>
#include <cmath>

#include "mast/solvers/closed_form/switching_curve.hpp"

namespace mast::solvers {

struct TransferProfile {
  double duration = 0;       // T, s
  double switch_time = 0;    // s after the start; = duration for a single arc, 0 at the target
  int first_sign = 0;        // sign of the first input: +1, -1, or 0 when already at the target
  double first_arc = 0;      // s, duration of u = first_sign * a (= switch_time)
  double second_arc = 0;     // s, duration of u = -first_sign * a
  double peak_velocity = 0;  // m/s, velocity at the switch (the extreme velocity of the transfer)

  double first_input(double a) const { return first_sign * a; }  // m/s^2
};

[[nodiscard]] inline TransferProfile time_optimal_transfer(double x0, double v0, double xf,
                                                           double vf, double a) noexcept {
  const auto s = detail::scaled_switching(x0, v0, xf, vf, a);
  // The selects below compile to a few branches that random inputs almost never take (on the
  // curve, zero discriminant, rounding clamps), so they predict perfectly; arithmetic selects
  // measured slower.
  const bool single_arc = detail::on_curve(s);
  const double sigma = single_arc ? -detail::sign(v0 - vf) : -detail::sign(s.value);
  const double d = xf - x0;
  // Clamp: rounding can push a zero discriminant (rest-to-rest at d = 0) slightly negative.
  const double root = std::sqrt(std::max(0.0, sigma * a * d + 0.5 * (v0 * v0 + vf * vf)));
  // On the curve the discriminant is vf^2 and the right root is the one with vp = vf.
  const double r = single_arc ? sigma * vf : root;
  const double inv_a = 1.0 / a;
  const double t1 = std::max(0.0, (r - sigma * v0) * inv_a);
  const double t2 = std::max(0.0, (r - sigma * vf) * inv_a);
  TransferProfile p;
  p.duration = t1 + t2;
  p.switch_time = t1;
  p.first_sign = static_cast<int>(sigma);
  p.first_arc = t1;
  p.second_arc = t2;
  p.peak_velocity = single_arc ? vf : sigma * r;
  return p;
}

/// Throws std::invalid_argument naming the first bad input, its value and the limit:
/// a must be finite and > 0, the states finite.
void validate_transfer_inputs(double x0, double v0, double xf, double vf, double a);

}  // namespace mast::solvers
