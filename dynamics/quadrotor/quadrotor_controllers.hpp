#pragma once
// The nested loops of thesis 3.3 (Fig. 3.3). Angles in the commands are the THESIS's: pitch
// theta_p drives +x (3.11), roll theta_r drives +y (3.12), yaw theta_y (see quadrotor_model.hpp
// for how they map onto the model's Euler angles). Attitude commands are angles (rad), never
// accelerations (errata 2, docs/errata.md); acceleration bounds are k_theta * beta elsewhere.
//
// Inner loops (run at the inner rate, onboard):
//   attitude PD (3.7):  tau = J (kp (Theta* - Theta) - kd Theta'), with Theta' ~ body rates
//   heading hold (3.8): tau_z = J_zz (kp e_H - kd yaw'), e_H wrapped to (-pi, pi]
//   altitude hold (3.9) with gain scheduling: error bands B_k on |h* - h|, each with its own
//     (kp, kd); thrust F = m (g + kp e_A + kd e_A'), optionally divided by cos(roll) cos(pitch)
//     (the thesis does not: Remark 2 lets the loop absorb the cosine loss).
// Gains are per unit of inertia or mass (1/s^2, 1/s) so the same numbers suit both vehicles.
// Outer loop here: PD position (3.15)-(3.16) with commanded angles saturated at +-beta; the
// time-optimal outer loop (3.19)-(3.20) is in problems/quadrotor/ (it uses the closed form).
#include <Eigen/Core>
#include <limits>
#include <vector>

#include "mast/dynamics/quadrotor/quadrotor_model.hpp"

namespace mast::dynamics {

struct AttitudeCommand {
  double pitch = 0;     // theta_p*, rad: + accelerates +x
  double roll = 0;      // theta_r*, rad: + accelerates +y
  double yaw = 0;       // theta_y*, rad
  double altitude = 0;  // h*, m
};

struct AltitudeBand {
  double error_below = std::numeric_limits<double>::infinity();  // m: used while |e_A| < this
  double kp = 0;  // 1/s^2
  double kd = 0;  // 1/s
};

struct InnerLoopGains {
  // Attitude: natural frequency 90 rad/s, damping 0.9 -> settles in about 50 ms, as 3.3.2 says
  // the testbeds did.
  double attitude_kp = 8100, attitude_kd = 162;
  // Heading: 10 rad/s, damping 0.9 -> about 0.5 s, as Remark 1.
  double heading_kp = 100, heading_kd = 18;
  // Altitude: stiffer near the set point, softer far from it (3.9).
  std::vector<AltitudeBand> altitude_bands = {{0.3, 25, 10}, {std::numeric_limits<double>::infinity(), 9, 6}};
  bool tilt_compensation = false;
};

/// Throws std::invalid_argument naming the gain when one is not finite or negative, or when the
/// bands are empty, not ascending, or the last does not cover every error (+infinity).
void validate(const InnerLoopGains& gains);

/// One inner-loop evaluation: rotor speeds (rad/s) from the measured state and the command.
Eigen::Vector4d inner_loop(const QuadrotorModel& model, const Mixer& mixer,
                           const InnerLoopGains& gains, const Eigen::Matrix<double, 12, 1>& x,
                           const AttitudeCommand& command);

struct PositionPdGains {
  double k_p = 1.0;   // K_p of (3.15), 1/s: wanted velocity per metre of error
  double k_f = 2.0;   // K_f of (3.15), 1/s: acceleration per m/s of velocity error
  double angle_limit = 0.35;  // beta, rad: |theta_p*|, |theta_r*| <= beta
};

/// (3.15)-(3.16): f = m K_f [K_p (p* - p) - v] in the horizontal plane, rotated into the vehicle
/// frame {V} by the yaw and turned into angles with F ~ m g (theta* = a / g), saturated at beta.
AttitudeCommand position_pd(const PositionPdGains& gains, const Eigen::Matrix<double, 12, 1>& x,
                            double target_x, double target_y, double altitude, double gravity);

}  // namespace mast::dynamics
