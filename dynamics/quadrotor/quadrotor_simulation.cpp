#include "mast/dynamics/quadrotor/quadrotor_simulation.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "mast/dynamics/integrators/rk4.hpp"

namespace mast::dynamics {

QuadrotorState hover_state(double x, double y, double altitude, double yaw) {
  QuadrotorState s = QuadrotorState::Zero();
  s(0) = x;
  s(1) = y;
  s(2) = altitude;
  s(8) = yaw;
  return s;
}

QuadrotorRun simulate_quadrotor(const QuadrotorModel& model, const InnerLoopGains& gains,
                                const QuadrotorState& initial, const OuterLoop& outer,
                                double duration, const QuadrotorLoopRates& rates) {
  validate(gains);
  if (!(rates.outer_hz > 0) || !(rates.inner_hz > 0) || rates.plant_substeps < 1)
    throw std::invalid_argument("quadrotor loop rates: outer_hz and inner_hz must be > 0 and "
                                "plant_substeps >= 1");
  const double ratio = rates.inner_hz / rates.outer_hz;
  const long inner_per_outer = std::lround(ratio);
  if (inner_per_outer < 1 || std::abs(ratio - inner_per_outer) > 1e-9)
    throw std::invalid_argument("quadrotor loop rates: inner_hz = " + std::to_string(rates.inner_hz) +
                                " must be a whole multiple of outer_hz = " +
                                std::to_string(rates.outer_hz));
  if (!initial.allFinite()) throw std::invalid_argument("quadrotor: the initial state is not finite");
  if (!(duration >= 0)) throw std::invalid_argument("quadrotor: duration must be >= 0");

  const Mixer mixer(model.parameters);
  const double h_outer = 1 / rates.outer_hz, h_inner = h_outer / inner_per_outer;
  const double h_plant = h_inner / rates.plant_substeps;
  const long outer_steps = static_cast<long>(std::floor(duration / h_outer + 1e-9));
  QuadrotorRun run;
  run.t.reserve(outer_steps + 1);
  QuadrotorState x = initial;
  Eigen::Vector4d rotors = Eigen::Vector4d::Constant(model.parameters.hover_rotor_speed());
  for (long k = 0; k <= outer_steps; ++k) {
    const double t = k * h_outer;
    const AttitudeCommand command = outer(t, x);
    run.t.push_back(t);
    run.x.push_back(x);
    run.command.push_back(command);
    if (k == outer_steps) {
      run.rotor_speed.push_back(rotors);
      break;
    }
    for (long i = 0; i < inner_per_outer; ++i) {
      rotors = inner_loop(model, mixer, gains, x, command);
      const auto f = [&](double time, const QuadrotorState& s) {
        return model.derivative<double>(time, s, rotors);
      };
      const double t_inner = t + i * h_inner;
      for (int j = 0; j < rates.plant_substeps; ++j) x = rk4_step(f, t_inner + j * h_plant, x, h_plant);
    }
    run.rotor_speed.push_back(rotors);
  }
  return run;
}

}  // namespace mast::dynamics
