#include "mast/dynamics/quadrotor/quadrotor_parameters.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace mast::dynamics {
namespace {

constexpr double kRpmToRadPerS = 2 * M_PI / 60;

void require_positive(const QuadrotorParameters& p, const char* field, double value) {
  if (!std::isfinite(value) || value <= 0) {
    std::ostringstream m;
    m << "quadrotor parameters '" << p.name << "': " << field << " = " << value
      << " must be finite and > 0";
    throw std::invalid_argument(m.str());
  }
}

}  // namespace

double QuadrotorParameters::hover_rotor_speed() const {
  return std::sqrt(mass * gravity / (4 * lift_constant));
}

double QuadrotorParameters::thrust_to_weight() const {
  return 4 * lift_constant * rotor_speed_max * rotor_speed_max / (mass * gravity);
}

void validate(const QuadrotorParameters& p) {
  require_positive(p, "mass (kg)", p.mass);
  require_positive(p, "inertia_xx (kg m^2)", p.inertia_xx);
  require_positive(p, "inertia_yy (kg m^2)", p.inertia_yy);
  require_positive(p, "inertia_zz (kg m^2)", p.inertia_zz);
  require_positive(p, "arm_length (m)", p.arm_length);
  require_positive(p, "lift_constant (N s^2)", p.lift_constant);
  require_positive(p, "drag_constant (N m s^2)", p.drag_constant);
  require_positive(p, "rotor_speed_max (rad/s)", p.rotor_speed_max);
  require_positive(p, "gravity (m/s^2)", p.gravity);
  if (!std::isfinite(p.rotor_speed_min) || p.rotor_speed_min < 0)
    throw std::invalid_argument("quadrotor parameters '" + p.name +
                                "': rotor_speed_min must be finite and >= 0");
  const double hover = p.hover_rotor_speed();
  if (!(p.rotor_speed_min < hover && hover < p.rotor_speed_max)) {
    std::ostringstream m;
    m << "quadrotor parameters '" << p.name << "': the hover rotor speed " << hover
      << " rad/s must lie strictly between rotor_speed_min = " << p.rotor_speed_min
      << " and rotor_speed_max = " << p.rotor_speed_max << " rad/s";
    throw std::invalid_argument(m.str());
  }
}

QuadrotorParameters crazyflie_2_0() {
  QuadrotorParameters p;
  p.name = "crazyflie_2_0";
  p.mass = 0.027;
  p.inertia_xx = 1.395e-5;
  p.inertia_yy = 1.436e-5;
  p.inertia_zz = 2.173e-5;
  p.arm_length = 0.046;
  p.layout = RotorLayout::cross;
  // Coefficients per rpm^2 converted to per (rad/s)^2.
  p.lift_constant = 3.1582e-10 / (kRpmToRadPerS * kRpmToRadPerS);
  p.drag_constant = 7.9379e-12 / (kRpmToRadPerS * kRpmToRadPerS);
  p.rotor_speed_min = 0;
  p.rotor_speed_max = (0.2685 * 65535 + 4070.3) * kRpmToRadPerS;
  return p;
}

QuadrotorParameters outdoor_quadrotor() {
  QuadrotorParameters p;
  p.name = "outdoor_quadrotor";
  p.mass = 1.477;
  p.inertia_xx = 0.01152;
  p.inertia_yy = 0.01152;
  p.inertia_zz = 0.0218;
  p.arm_length = 0.225;
  p.layout = RotorLayout::plus;
  p.rotor_speed_min = 0;
  p.rotor_speed_max = 1000;
  const double hover = 0.6 * p.rotor_speed_max;
  p.lift_constant = p.mass * p.gravity / (4 * hover * hover);
  p.drag_constant = 0.016 * p.lift_constant;
  return p;
}

std::vector<std::string> quadrotor_names() { return {"crazyflie_2_0", "outdoor_quadrotor"}; }

QuadrotorParameters quadrotor_by_name(const std::string& name) {
  if (name == "crazyflie_2_0") return crazyflie_2_0();
  if (name == "outdoor_quadrotor") return outdoor_quadrotor();
  throw std::invalid_argument("unknown quadrotor '" + name +
                              "': use crazyflie_2_0 or outdoor_quadrotor");
}

}  // namespace mast::dynamics
