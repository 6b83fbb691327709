#pragma once
// The time-optimal outer loop of thesis 3.3.3 on the quadrotor: per axis of the vehicle frame,
// (3.19)-(3.20) with errata 2 (docs/errata.md) kept apart: the switching curve uses the law's
// ACCELERATION bound k_theta_law * beta (m/s^2), the command is the ATTITUDE +-beta (rad). A wrong
// k_theta_law is exactly the tuning problem of Fig. 3.4.
//
// Near the target the bang-bang law chatters; like the thesis's code (errata 12: a latched PID
// hand-off within 0.1 m) each axis hands over, latched, to the PD position loop (3.15)-(3.16)
// once its error is inside handoff_radius with speed below handoff_speed. Per axis, because the
// law is per axis: an axis already at its target would otherwise bang at full tilt on rounding.
#include <algorithm>
#include <array>

#include "mast/dynamics/quadrotor/quadrotor_simulation.hpp"

namespace mast::problems {

struct TimeOptimalOuterLoopSettings {
  double angle_limit = 7 * M_PI / 180;        // beta, rad (thesis code: 7 degrees)
  std::array<double, 2> k_theta_law = {9.81, 9.81};  // m/s^2 per rad, x and y (the law's estimate)
  double target_x = 0, target_y = 0, altitude = 1;   // m
  double handoff_radius = 0.1;                // m
  double handoff_speed = 0.2;                 // m/s
  dynamics::PositionPdGains handoff_gains{};  // the PD after the hand-off (angle limit applies)
};

/// Throws std::invalid_argument naming the setting when beta is not in (0, pi/4], a gain is not
/// finite and > 0, or a radius/speed is negative.
void validate(const TimeOptimalOuterLoopSettings& s);

/// Stateful outer loop (the hand-off latches): call once per outer sample.
class TimeOptimalOuterLoop {
 public:
  explicit TimeOptimalOuterLoop(TimeOptimalOuterLoopSettings settings);
  dynamics::AttitudeCommand operator()(double t, const dynamics::QuadrotorState& x);

  bool handed_off() const { return handed_off_[0] && handed_off_[1]; }
  /// s, when the later axis handed off; -1 before both did.
  double handoff_time() const { return handed_off() ? std::max(handoff_time_[0], handoff_time_[1]) : -1; }
  double axis_handoff_time(int axis) const { return handoff_time_.at(axis); }
  /// Sign changes of the bang-bang command per axis before the hand-off (the tuning criterion).
  std::array<int, 2> switches() const { return switches_; }

 private:
  TimeOptimalOuterLoopSettings s_;
  std::array<bool, 2> handed_off_{false, false};
  std::array<double, 2> handoff_time_{-1, -1};
  std::array<int, 2> switches_{0, 0};
  std::array<int, 2> last_sign_{0, 0};
};

}  // namespace mast::problems
