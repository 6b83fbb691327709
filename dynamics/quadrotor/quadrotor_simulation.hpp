#pragma once
// Multi-rate closed-loop simulation of the quadrotor (Fig. 3.3): an outer loop (position or
// time-optimal, any callback) at outer_hz produces attitude and altitude commands that are held
// between its samples; the inner loops run at inner_hz and hold rotor speeds between their
// samples; the rigid body is integrated with RK4, plant_substeps steps per inner period.
// Outer and inner rates must divide evenly (inner_hz / outer_hz an integer).
#include <Eigen/Core>
#include <functional>
#include <vector>

#include "mast/dynamics/quadrotor/quadrotor_controllers.hpp"

namespace mast::dynamics {

using QuadrotorState = Eigen::Matrix<double, 12, 1>;

struct QuadrotorLoopRates {
  double outer_hz = 100;   // the thesis's code ran its outer loop at 100 Hz (errata 12, docs/errata.md)
  double inner_hz = 500;   // attitude/altitude loops (the Crazyflie's run at 500 Hz)
  int plant_substeps = 4;  // RK4 steps per inner period
};

/// The outer loop: called at every outer sample with the time (s) and the true state.
using OuterLoop = std::function<AttitudeCommand(double t, const QuadrotorState& x)>;

struct QuadrotorRun {
  std::vector<double> t;                  // s, every outer sample (and the final time)
  std::vector<QuadrotorState> x;          // state at those times
  std::vector<AttitudeCommand> command;   // command issued at that sample (last one repeated)
  std::vector<Eigen::Vector4d> rotor_speed;  // rad/s, the last inner-loop output
};

/// Hover state at position (x, y, h) with yaw (rad): zero velocity, level, no rotation.
QuadrotorState hover_state(double x, double y, double altitude, double yaw = 0);

/// Runs for `duration` s (rounded down to whole outer periods). Throws std::invalid_argument
/// for non-positive rates, a non-integer rate ratio, substeps < 1 or a non-finite state.
QuadrotorRun simulate_quadrotor(const QuadrotorModel& model, const InnerLoopGains& gains,
                                const QuadrotorState& initial, const OuterLoop& outer,
                                double duration, const QuadrotorLoopRates& rates = {});

}  // namespace mast::dynamics
