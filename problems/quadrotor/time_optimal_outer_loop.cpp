#include "mast/problems/quadrotor/time_optimal_outer_loop.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "mast/solvers/closed_form/switching_curve.hpp"

namespace mast::problems {

void validate(const TimeOptimalOuterLoopSettings& s) {
  const auto fail = [](const std::string& m) { throw std::invalid_argument("time-optimal outer loop: " + m); };
  if (!(s.angle_limit > 0 && s.angle_limit <= M_PI / 4))
    fail("angle_limit = " + std::to_string(s.angle_limit) + " rad must be in (0, pi/4]");
  for (int a = 0; a < 2; ++a)
    if (!(std::isfinite(s.k_theta_law[a]) && s.k_theta_law[a] > 0))
      fail(std::string("k_theta_law.") + (a == 0 ? "x" : "y") + " = " +
           std::to_string(s.k_theta_law[a]) + " m/s^2 per rad must be finite and > 0");
  if (!(s.handoff_radius >= 0) || !(s.handoff_speed >= 0))
    fail("handoff_radius and handoff_speed must be >= 0");
  if (!std::isfinite(s.target_x) || !std::isfinite(s.target_y) || !std::isfinite(s.altitude))
    fail("the target must be finite");
}

TimeOptimalOuterLoop::TimeOptimalOuterLoop(TimeOptimalOuterLoopSettings settings)
    : s_(std::move(settings)) {
  validate(s_);
  s_.handoff_gains.angle_limit = std::min(s_.handoff_gains.angle_limit, s_.angle_limit);
}

dynamics::AttitudeCommand TimeOptimalOuterLoop::operator()(double t, const dynamics::QuadrotorState& x) {
  const double e[2] = {x(0) - s_.target_x, x(1) - s_.target_y}, v[2] = {x(3), x(4)};
  const dynamics::AttitudeCommand pd =
      dynamics::position_pd(s_.handoff_gains, x, s_.target_x, s_.target_y, s_.altitude, 9.81);
  // Heading is held at 0, so the vehicle axes are the world axes (Remark 1).
  dynamics::AttitudeCommand c;
  c.altitude = s_.altitude;
  double* out[2] = {&c.pitch, &c.roll};
  const double pd_out[2] = {pd.pitch, pd.roll};
  for (int a = 0; a < 2; ++a) {
    if (!handed_off_[a] && std::abs(e[a]) <= s_.handoff_radius && std::abs(v[a]) <= s_.handoff_speed) {
      handed_off_[a] = true;
      handoff_time_[a] = t;
    }
    if (handed_off_[a]) {
      *out[a] = pd_out[a];
      continue;
    }
    const int sign = solvers::feedback_sign(e[a], v[a], 0, 0, s_.k_theta_law[a] * s_.angle_limit);
    if (sign != 0 && last_sign_[a] != 0 && sign != last_sign_[a]) ++switches_[a];
    if (sign != 0) last_sign_[a] = sign;
    *out[a] = sign * s_.angle_limit;
  }
  return c;
}

}  // namespace mast::problems
