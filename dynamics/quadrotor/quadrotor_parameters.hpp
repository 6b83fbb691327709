#pragma once
// Physical parameters of a quadrotor (thesis 3.2): mass, inertia, rotor geometry, the lift
// constant b of (3.2) (F_i = b w_i^2), the drag constant k of (3.5) (reaction torque k w_i^2),
// and the rotor-speed limits. SI units: kg, kg m^2, m, N s^2/rad^2, N m s^2/rad^2, rad/s.
#include <string>
#include <vector>

namespace mast::dynamics {

enum class RotorLayout {
  plus,   // thesis (3.5): rotors on the body axes at distance d (front, left, back, right)
  cross,  // rotors at 45 degrees between the axes (the Crazyflie's "X"), also at distance d
};

struct QuadrotorParameters {
  std::string name;
  double mass = 0;                 // kg
  double inertia_xx = 0, inertia_yy = 0, inertia_zz = 0;  // kg m^2, principal, body axes
  double arm_length = 0;           // d: rotor axis to centre of mass, m
  RotorLayout layout = RotorLayout::plus;
  double lift_constant = 0;        // b, N / (rad/s)^2
  double drag_constant = 0;        // k, N m / (rad/s)^2
  double rotor_speed_min = 0;      // rad/s
  double rotor_speed_max = 0;      // rad/s
  double gravity = 9.81;           // m/s^2

  /// Rotor speed at which the four rotors together carry the weight, rad/s.
  double hover_rotor_speed() const;
  /// Largest total thrust over weight (> 1 for a vehicle that can climb).
  double thrust_to_weight() const;
};

/// Throws std::invalid_argument naming the parameter set, the field, its value and the limit:
/// every quantity finite and > 0 (rotor_speed_min >= 0), min < hover < max rotor speed.
void validate(const QuadrotorParameters& p);

/// Crazyflie 2.0 (27 g, 92 mm motor to motor, thesis 4.1.1). Inertia, thrust and torque
/// coefficients from the system identification of J. Foerster, "System identification of the
/// Crazyflie 2.0 nano quadrocopter", BSc thesis, ETH Zurich, 2015, as tabulated by C. Luis and
/// J. Le Ny, "Design of a trajectory tracking controller for a nanoquadcopter", Polytechnique
/// Montreal, 2016 (arXiv:1608.05786): I = diag(1.395, 1.436, 2.173) 1e-5 kg m^2,
/// C_T = 3.1582e-10 N/rpm^2, C_D = 7.9379e-12 N m/rpm^2, arm 0.046 m, rotor speeds up to
/// 0.2685 * 65535 + 4070.3 = 21,666 rpm (Foerster's PWM-to-rpm fit at full PWM).
QuadrotorParameters crazyflie_2_0();

/// An outdoor quadrotor of the thesis's class (4.2: a ~1.5 kg, 450-size frame; its virtual units
/// ran the hector_quadrotor model [MSK+12]). Mass and inertia of hector_quadrotor_description
/// (1.477 kg, diag(0.01152, 0.01152, 0.0218) kg m^2); arm 0.225 m; the rotor constants are NOT
/// identified values: b and k are set so that hover needs 60 % of the 1,000 rad/s maximum (thrust
/// to weight 2.8) with k / b = 0.016 m, typical of 10-inch propellers.
QuadrotorParameters outdoor_quadrotor();

/// The parameter sets by name: "crazyflie_2_0", "outdoor_quadrotor".
std::vector<std::string> quadrotor_names();
/// Throws std::invalid_argument listing the names when `name` is not one of them.
QuadrotorParameters quadrotor_by_name(const std::string& name);

}  // namespace mast::dynamics
