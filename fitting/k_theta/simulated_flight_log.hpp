#pragma once
// Flight logs for k_theta identification from the simulator, with realistic sensing:
//   motion capture: 200 Hz, independent Gaussian errors of 1 mm per axis (thesis 4.1.2:
//     "millimeter-level precision at up to 200 Hz");
//   GPS: 5 Hz, circular error probable 2.5 m, i.e. sigma = 2.5 / sqrt(2 ln 2) = 2.12 m per axis
//     (independent per fix; real GPS errors are correlated in time, which this does not model).
// The vehicle flies the PD position loop (3.15)-(3.16) between seeded random waypoints, with
// commands saturated at +-beta; the log records the commands in force at each row.
// Sources: the full quadrotor model (true gain: g per radian to first order, g tan(theta)/theta
// exactly at steady tilt), or the identification model itself (a lagged double integrator with a
// known k_theta and tau; the statistical check of the estimator).
#include <cstdint>
#include <string>

#include "mast/dynamics/quadrotor/quadrotor_controllers.hpp"
#include "mast/problems/quadrotor/k_theta_identification.hpp"

namespace mast::fitting {

enum class Sensing { motion_capture, gps };
enum class LogSource { quadrotor, lagged_double_integrator };

struct SimulatedLogSpec {
  LogSource source = LogSource::quadrotor;
  std::string vehicle = "crazyflie_2_0";
  Sensing sensing = Sensing::motion_capture;
  double duration_s = 30;
  double waypoint_range_m = 1.5;   // waypoints uniform in [-range, range]^2
  double waypoint_dwell_s = 2.0;
  double angle_limit_rad = 7 * M_PI / 180;
  // lagged_double_integrator only:
  double true_k_theta = 9.81;  // m/s^2 per rad
  double true_lag_s = 0.03;
  std::uint64_t seed = 1;
  dynamics::InnerLoopGains inner_loops{};  // quadrotor source: the onboard loops
};

struct SimulatedLog {
  problems::KThetaAxisData x, y;  // pitch drives x, roll drives y
  double true_k_theta = 0;        // m/s^2 per rad: the source's gain (g for the quadrotor)
  double noise_sigma_m = 0;       // per axis
};

SimulatedLog simulate_flight_log(const SimulatedLogSpec& spec);

/// The identification manoeuvre (docs/quadrotor.md, "k_theta identification (NLP)"): the PD
/// loop between seeded set points with the attitude kept small, where the quadrotor is the
/// linear, unsaturated system whose gain is k_theta = g. Motion capture: set points uniform in
/// +-0.1 m every 2 s for 30 s (commands mostly below 1 degree, saturated at 1 degree; no rotor
/// saturates); GPS: set points uniform in +-30 m every 10 s for 120 s, commands saturated at
/// +-1 degree (the long constant-tilt legs give GPS its signal). Large-angle logs (the 7 degree
/// defaults above) bias k_theta by 0.1-1.5 %: the identification model omits tan(theta) and the
/// thrust-tilt coupling through the altitude loop.
SimulatedLogSpec identification_manoeuvre(Sensing sensing,
                                          const std::string& vehicle = "crazyflie_2_0");

}  // namespace mast::fitting
