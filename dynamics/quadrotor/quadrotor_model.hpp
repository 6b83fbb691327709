#pragma once
// The quadrotor rigid body of thesis 3.2, written once and templated on the scalar so that
// simulation, NLPs and tests share it.
//
// Frames and angles (the thesis mixes conventions; these are the ones used throughout mast):
//   world W: right-handed, x and y horizontal, z up;
//   body B: x forward, y left, z up along the thrust (FLU); the rotors push along +z_B;
//   attitude: ZYX Euler angles, R_WB = Rz(yaw) Ry(pitch) Rx(roll_flu).
// With yaw = 0 and small angles the horizontal accelerations are x'' = (F/m) cos(roll) sin(pitch)
// and y'' = -(F/m) sin(roll): a positive pitch drives +x as in (3.11). The thesis's roll theta_r
// drives +y (3.12), so theta_r = -roll_flu; the controllers take the thesis's theta_r.
//
// State (12): position p (m), velocity v (m/s), Euler angles (roll_flu, pitch, yaw) (rad), body
// rates omega (rad/s). Input (4): rotor speeds w_i (rad/s). Dynamics:
//   m v' = -m g e_z + R_WB [0, 0, F]^T,  F = b sum w_i^2             (3.2), (3.3)
//   J omega' = -omega x J omega + Gamma                               (3.4)
//   [roll', pitch', yaw']^T = E(roll, pitch) omega                    (ZYX kinematics)
//   [F; Gamma] = Q [w_1^2 .. w_4^2]^T                                  (3.5), see mixer_matrix
// The Euler kinematics are singular at pitch = +-90 degrees; the controllers keep angles small.
#include <Eigen/Core>
#include <Eigen/LU>
#include <cmath>
#include <utility>

#include "mast/dynamics/quadrotor/quadrotor_parameters.hpp"

namespace mast::dynamics {

/// Q of (3.5) for the layout: rows F, tau_x, tau_y, tau_z; columns rotors 1..4.
/// plus: rotor 1 front (+x), 2 left (+y), 3 back, 4 right; cross: rotors at 45, 135, 225 and 315
/// degrees. Rotors 1 and 3 turn clockwise seen from above (reaction torque +k w^2 about z),
/// 2 and 4 anticlockwise, as the last row of (3.5).
inline Eigen::Matrix4d mixer_matrix(const QuadrotorParameters& p) {
  Eigen::Matrix4d q;
  const double b = p.lift_constant, k = p.drag_constant, d = p.arm_length;
  for (int i = 0; i < 4; ++i) {
    const double angle = (p.layout == RotorLayout::plus ? 0.0 : M_PI / 4) + i * M_PI / 2;
    const double rx = d * std::cos(angle), ry = d * std::sin(angle);
    q(0, i) = b;
    q(1, i) = ry * b;   // (r x F e_z)_x = r_y F
    q(2, i) = -rx * b;  // (r x F e_z)_y = -r_x F
    q(3, i) = (i % 2 == 0 ? k : -k);
  }
  return q;
}

/// Q and its inverse (3.6) for one parameter set.
struct Mixer {
  Eigen::Matrix4d forward;  // [F; Gamma] = forward * w^2
  Eigen::Matrix4d inverse;
  double squared_min = 0, squared_max = 0;  // (rad/s)^2

  explicit Mixer(const QuadrotorParameters& p)
      : forward(mixer_matrix(p)),
        inverse(forward.inverse()),
        squared_min(p.rotor_speed_min * p.rotor_speed_min),
        squared_max(p.rotor_speed_max * p.rotor_speed_max) {}

  /// (3.6): rotor speeds (rad/s) for a wanted thrust (N) and torques (N m), each w_i^2 clamped
  /// to the rotor-speed limits (a saturated rotor does not deliver the wanted wrench).
  Eigen::Vector4d rotor_speeds(double thrust, const Eigen::Vector3d& torque) const {
    Eigen::Vector4d wrench;
    wrench << thrust, torque;
    return (inverse * wrench).cwiseMax(squared_min).cwiseMin(squared_max).cwiseSqrt();
  }
};

struct QuadrotorModel {
  static constexpr int state_size = 12;
  static constexpr int input_size = 4;
  // Offsets into the state.
  static constexpr int position = 0, velocity = 3, attitude = 6, body_rate = 9;

  QuadrotorParameters parameters;
  Eigen::Matrix4d mixer;  // Q of (3.5)

  explicit QuadrotorModel(QuadrotorParameters p)
      : parameters(std::move(p)), mixer(mixer_matrix(parameters)) {
    validate(parameters);
  }

  template <class T>
  Eigen::Matrix<T, 12, 1> derivative(double /*t*/, const Eigen::Matrix<T, 12, 1>& x,
                                     const Eigen::Matrix<T, 4, 1>& rotor_speed) const {
    using std::cos;
    using std::sin;
    using std::tan;
    const auto& p = parameters;
    const Eigen::Matrix4d& q = mixer;
    Eigen::Matrix<T, 4, 1> squared = rotor_speed.cwiseProduct(rotor_speed);
    Eigen::Matrix<T, 4, 1> wrench;
    for (int r = 0; r < 4; ++r) {
      wrench(r) = T(0);
      for (int c = 0; c < 4; ++c) wrench(r) += q(r, c) * squared(c);
    }
    const T& roll = x(6);
    const T& pitch = x(7);
    const T& yaw = x(8);
    const T cr = cos(roll), sr = sin(roll), cp = cos(pitch), sp = sin(pitch), cy = cos(yaw),
            sy = sin(yaw);
    // Third column of R_WB = Rz(yaw) Ry(pitch) Rx(roll): the thrust direction in W.
    const T zx = cr * sp * cy + sr * sy, zy = cr * sp * sy - sr * cy, zz = cr * cp;
    const T f_over_m = wrench(0) / p.mass;
    Eigen::Matrix<T, 12, 1> dx;
    dx.template segment<3>(0) = x.template segment<3>(3);
    dx(3) = f_over_m * zx;
    dx(4) = f_over_m * zy;
    dx(5) = f_over_m * zz - p.gravity;
    const T& wx = x(9);
    const T& wy = x(10);
    const T& wz = x(11);
    const T tp = tan(pitch);
    dx(6) = wx + (sr * wy + cr * wz) * tp;
    dx(7) = cr * wy - sr * wz;
    dx(8) = (sr * wy + cr * wz) / cp;
    // Euler's equation with a diagonal J: J omega' = -omega x J omega + Gamma.
    const double jx = p.inertia_xx, jy = p.inertia_yy, jz = p.inertia_zz;
    dx(9) = (wrench(1) - (jz - jy) * wy * wz) / jx;
    dx(10) = (wrench(2) - (jx - jz) * wz * wx) / jy;
    dx(11) = (wrench(3) - (jy - jx) * wx * wy) / jz;
    return dx;
  }
};

}  // namespace mast::dynamics
