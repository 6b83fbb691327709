#include "mast/dynamics/quadrotor/quadrotor_controllers.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace mast::dynamics {
namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("inner-loop gains: " + what);
}

double wrap_angle(double a) { return std::remainder(a, 2 * M_PI); }

}  // namespace

void validate(const InnerLoopGains& g) {
  const auto finite_nonneg = [](double v) { return std::isfinite(v) && v >= 0; };
  require(finite_nonneg(g.attitude_kp) && finite_nonneg(g.attitude_kd),
          "attitude_kp and attitude_kd must be finite and >= 0");
  require(finite_nonneg(g.heading_kp) && finite_nonneg(g.heading_kd),
          "heading_kp and heading_kd must be finite and >= 0");
  require(!g.altitude_bands.empty(), "altitude_bands must not be empty");
  for (std::size_t k = 0; k < g.altitude_bands.size(); ++k) {
    const auto& b = g.altitude_bands[k];
    require(finite_nonneg(b.kp) && finite_nonneg(b.kd),
            "altitude band " + std::to_string(k) + ": kp and kd must be finite and >= 0");
    require(b.error_below > 0 && (k == 0 || b.error_below > g.altitude_bands[k - 1].error_below),
            "altitude band " + std::to_string(k) + ": error_below must be > 0 and ascending");
  }
  require(std::isinf(g.altitude_bands.back().error_below),
          "the last altitude band must cover every error (error_below = infinity)");
}

Eigen::Vector4d inner_loop(const QuadrotorModel& model, const Mixer& mixer,
                           const InnerLoopGains& g, const Eigen::Matrix<double, 12, 1>& x,
                           const AttitudeCommand& c) {
  const auto& p = model.parameters;
  const double roll = x(6), pitch = x(7), yaw = x(8);
  // The thesis's theta_r is the negative of the model's roll about +x (FLU body frame).
  const double roll_wanted = -c.roll;
  Eigen::Vector3d torque;
  torque(0) = p.inertia_xx * (g.attitude_kp * (roll_wanted - roll) - g.attitude_kd * x(9));
  torque(1) = p.inertia_yy * (g.attitude_kp * (c.pitch - pitch) - g.attitude_kd * x(10));
  torque(2) = p.inertia_zz * (g.heading_kp * wrap_angle(c.yaw - yaw) - g.heading_kd * x(11));
  const double e = c.altitude - x(2), e_dot = -x(5);
  const AltitudeBand* band = &g.altitude_bands.back();
  for (const auto& b : g.altitude_bands)
    if (std::abs(e) < b.error_below) {
      band = &b;
      break;
    }
  double thrust = p.mass * (p.gravity + band->kp * e + band->kd * e_dot);
  if (g.tilt_compensation) thrust /= std::max(0.5, std::cos(roll) * std::cos(pitch));
  thrust = std::max(0.0, thrust);
  return mixer.rotor_speeds(thrust, torque);
}

AttitudeCommand position_pd(const PositionPdGains& g, const Eigen::Matrix<double, 12, 1>& x,
                            double target_x, double target_y, double altitude, double gravity) {
  const double ax = g.k_f * (g.k_p * (target_x - x(0)) - x(3));
  const double ay = g.k_f * (g.k_p * (target_y - x(1)) - x(4));
  // Into the vehicle frame {V} (yaw only), then angles with F ~ m g.
  const double cy = std::cos(x(8)), sy = std::sin(x(8));
  const double av_x = cy * ax + sy * ay, av_y = -sy * ax + cy * ay;
  AttitudeCommand c;
  c.pitch = std::clamp(av_x / gravity, -g.angle_limit, g.angle_limit);
  c.roll = std::clamp(av_y / gravity, -g.angle_limit, g.angle_limit);
  c.yaw = 0;
  c.altitude = altitude;
  return c;
}

}  // namespace mast::dynamics
