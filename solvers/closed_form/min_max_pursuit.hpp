#pragma once
// Min-max time pursuit of one follower a_i against its parent a_p, per axis: thesis 5.5,
// (5.5)-(5.8), with errata 1, 3 and 11 (docs/errata.md).
//
// State: the difference z = x_i - x_p, zdot = v_i - v_p of one axis, with z'' = u_i - u_p (5.4),
// |u_i| <= beta_i, |u_p| <= beta_p. Both bounds are ACCELERATIONS in m/s^2; they are called
// accel_bound_follower / accel_bound_parent here because beta is also a velocity damping gain
// in chapter 6 (errata 3). Write b = beta_i - beta_p > 0 for the relative bound.
//
// Law (5.5)-(5.6), with errata 1 (zdot*|zdot|, as in (3.19), not zdot*|z|):
//     s_i(z, zdot) = z + zdot |zdot| / (2 b),
//     u_i* = -beta_i sign(s_i) off the curve, +beta_i sign(z) on it (0 at z = zdot = 0).
// The curve is the time-optimal switching curve of the relative double integrator with bound b
// (switching_curve.hpp with target 0), and the same rounding-aware "on the curve" test is used.
//
// Worst-case capture time. The parent's input enters the relative dynamics as a disturbance
// -u_p of magnitude <= beta_p. Whatever it does, the relative acceleration u_i* - u_p has the
// sign of u_i* and magnitude >= beta_i - beta_p = b: the follower's law always keeps at least b
// pushing the way the minimum-time law of bound b would. Hence the minimum time T_b(z, zdot) of
// z'' = w, |w| <= b, decreases at least at unit rate along every closed-loop trajectory (HJB:
// the gradient term is most negative for w = -b sign(dT_b/dzdot), and a larger w of that sign
// only helps; on the curve the parent can at most make the state slide along it, which takes
// exactly the remaining T_b). So capture (z = zdot = 0) happens by T_b(z(0), zdot(0)), and a
// parent that plays u_p = +beta_p sign(u_i*) (moving the same way as the follower, i.e. the
// disturbance -u_p opposes the follower's input) leaves exactly w = b sign(u_i*) and attains it.
// T_b is time_optimal_transfer(z, zdot, 0, 0, b). (A parent with u_p = -beta_p sign(u_i*)
// helps the follower: relative bound beta_i + beta_p; tests/solvers/test_min_max_pursuit.cpp
// checks both.)
//
// Existence (5.8), per link, errata 11: a communication-preserving min-max solution exists iff
//     r - |z(0)| > 0  and  beta_i > beta_p + zdot(0)^2 / (2 (r - |z(0)|)).
// The right-hand side is an infimum: beta_i must be strictly greater than it.
//
// The law and the switching function are noexcept and unchecked (hot path); validate a link once
// with validate_pursuit_link. check_pursuit_existence and worst_case_capture validate.
#include <string>

#include "mast/solvers/closed_form/switching_curve.hpp"
#include "mast/solvers/closed_form/time_optimal_transfer.hpp"

namespace mast::solvers {

/// One link of the pursuit tree: follower a_i pursuing its parent a_p on one axis.
struct PursuitLink {
  int follower_id = -1;              // agent id of a_i, for messages
  int parent_id = -1;                // agent id of a_p = a_{p(i)}
  double accel_bound_follower = 0;   // beta_i, m/s^2
  double accel_bound_parent = 0;     // beta_p, m/s^2

  /// b = beta_i - beta_p, m/s^2 (> 0 for a valid link).
  double relative_accel_bound() const noexcept {
    return accel_bound_follower - accel_bound_parent;
  }
};

/// Throws std::invalid_argument naming follower and parent ids and the values when a bound is
/// not finite or not > 0, or when beta_i <= beta_p.
void validate_pursuit_link(const PursuitLink& link);

/// s_i of (5.5) with errata 1, in metres: z + zdot |zdot| / (2 (beta_i - beta_p)).
inline double pursuit_switching_function(const PursuitLink& link, double z, double zdot) noexcept {
  return switching_function(z, zdot, 0, 0, link.relative_accel_bound());
}

/// Sign of u_i* in (5.6): -sign(s_i) off the curve, +sign(z) on it, 0 at z = zdot = 0.
inline int pursuit_feedback_sign(const PursuitLink& link, double z, double zdot) noexcept {
  const auto s = detail::scaled_switching(z, zdot, 0, 0, link.relative_accel_bound());
  return static_cast<int>(detail::on_curve(s) ? detail::sign(z) : -detail::sign(s.value));
}

/// u_i* of (5.6), m/s^2: beta_i * pursuit_feedback_sign.
inline double pursuit_acceleration(const PursuitLink& link, double z, double zdot) noexcept {
  return link.accel_bound_follower * pursuit_feedback_sign(link, z, zdot);
}

enum class PursuitExistence {
  holds,                // (5.8) holds
  outside_range,        // |z(0)| >= r: r - |z(0)| > 0 fails (errata 11); no beta_i helps
  bound_too_small,      // beta_i <= beta_p + zdot(0)^2 / (2 (r - |z(0)|))
};

const char* to_string(PursuitExistence status);

/// Result of (5.8) for one link and one axis.
struct PursuitExistenceCheck {
  int follower_id = -1, parent_id = -1;
  PursuitExistence status = PursuitExistence::holds;
  double range_margin = 0;  // r - |z(0)|, m; must be > 0
  // Infimum of the admissible beta_i, m/s^2: beta_p + zdot(0)^2 / (2 (r - |z(0)|)). The bound
  // is strict: beta_i must EXCEED it. +infinity when |z(0)| >= r.
  double min_accel_bound_follower = 0;
  std::string message;  // why it fails (names the link, values and the bound), or "holds"

  bool holds() const noexcept { return status == PursuitExistence::holds; }
};

/// (5.8) for one link and axis, with communication radius r (m). Throws std::invalid_argument
/// (naming the agents) for an invalid link, r not finite or <= 0, or non-finite z0, zdot0.
PursuitExistenceCheck check_pursuit_existence(const PursuitLink& link, double z0, double zdot0,
                                              double r);

/// Worst-case capture time of the link over all parent inputs |u_p| <= beta_p, from (z, zdot):
/// the minimum-time transfer of the relative double integrator with bound beta_i - beta_p to
/// the origin (see the header comment). .duration is the time in s; the arcs are those of the
/// relative acceleration under the adversarial parent. Validates like check_pursuit_existence.
TransferProfile worst_case_capture(const PursuitLink& link, double z, double zdot);

}  // namespace mast::solvers
