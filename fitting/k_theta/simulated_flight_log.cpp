#include "mast/fitting/k_theta/simulated_flight_log.hpp"

#include <cmath>
#include <random>
#include <stdexcept>

#include "mast/dynamics/quadrotor/quadrotor_simulation.hpp"

namespace mast::fitting {
namespace {

struct Rates {
  double log_hz, sigma;
};

Rates sensing_rates(Sensing s) {
  if (s == Sensing::motion_capture) return {200.0, 0.001};
  return {5.0, 2.5 / std::sqrt(2 * std::log(2.0))};
}

}  // namespace

SimulatedLogSpec identification_manoeuvre(Sensing sensing, const std::string& vehicle) {
  SimulatedLogSpec spec;
  spec.vehicle = vehicle;
  spec.sensing = sensing;
  spec.angle_limit_rad = M_PI / 180;  // 1 degree
  if (sensing == Sensing::motion_capture) {
    spec.duration_s = 30;
    spec.waypoint_range_m = 0.1;
    spec.waypoint_dwell_s = 2;
  } else {
    spec.duration_s = 120;
    spec.waypoint_range_m = 30;
    spec.waypoint_dwell_s = 10;
  }
  return spec;
}

SimulatedLog simulate_flight_log(const SimulatedLogSpec& spec) {
  if (!(spec.duration_s > 0) || !(spec.waypoint_dwell_s > 0) || !(spec.waypoint_range_m >= 0) ||
      !(spec.angle_limit_rad > 0))
    throw std::invalid_argument("simulated flight log: duration, dwell and angle limit must be > 0");
  const Rates rates = sensing_rates(spec.sensing);
  std::mt19937_64 rng(spec.seed);
  std::uniform_real_distribution<double> waypoint(-spec.waypoint_range_m, spec.waypoint_range_m);
  std::normal_distribution<double> noise(0.0, rates.sigma);
  const int waypoints = static_cast<int>(std::ceil(spec.duration_s / spec.waypoint_dwell_s)) + 1;
  std::vector<std::array<double, 2>> targets(waypoints);
  for (auto& w : targets) w = {waypoint(rng), waypoint(rng)};
  const auto target_at = [&](double t) {
    return targets[std::min<std::size_t>(static_cast<std::size_t>(t / spec.waypoint_dwell_s), waypoints - 1)];
  };
  dynamics::PositionPdGains pd;
  pd.angle_limit = spec.angle_limit_rad;

  SimulatedLog log;
  log.noise_sigma_m = rates.sigma;
  // Truth sampled at the outer rate; the log takes every row at the sensing rate.
  std::vector<double> t, px, py, cx, cy;
  if (spec.source == LogSource::quadrotor) {
    const auto params = dynamics::quadrotor_by_name(spec.vehicle);
    const dynamics::QuadrotorModel model(params);
    log.true_k_theta = params.gravity;
    dynamics::QuadrotorLoopRates loop_rates;
    // Log rows fall between outer samples at 200 Hz: run the outer loop at 200 Hz holding each
    // command for two samples, so rows and commands line up.
    loop_rates.outer_hz = 200;
    loop_rates.inner_hz = 1000;
    std::array<double, 2> held{0, 0};
    long calls = 0;
    const auto run = dynamics::simulate_quadrotor(
        model, spec.inner_loops, dynamics::hover_state(0, 0, 1),
        [&](double time, const dynamics::QuadrotorState& x) {
          if (calls++ % 2 == 0) {  // a 100 Hz outer loop
            const auto w = target_at(time);
            const auto c = dynamics::position_pd(pd, x, w[0], w[1], 1, params.gravity);
            held = {c.pitch, c.roll};
          }
          dynamics::AttitudeCommand c;
          c.pitch = held[0];
          c.roll = held[1];
          c.altitude = 1;
          return c;
        },
        spec.duration_s, loop_rates);
    for (std::size_t k = 0; k < run.t.size(); ++k) {
      t.push_back(run.t[k]);
      px.push_back(run.x[k](0));
      py.push_back(run.x[k](1));
      cx.push_back(run.command[k].pitch);
      cy.push_back(run.command[k].roll);
    }
  } else {
    // The identification model itself, integrated exactly at 200 Hz with 100 Hz commands.
    log.true_k_theta = spec.true_k_theta;
    const double h = 1.0 / 200;
    double x[2] = {0, 0}, v[2] = {0, 0}, th[2] = {0, 0}, cmd[2] = {0, 0};
    const long steps = static_cast<long>(std::floor(spec.duration_s / h + 1e-9));
    for (long k = 0; k <= steps; ++k) {
      const double time = k * h;
      if (k % 2 == 0) {
        const auto w = target_at(time);
        for (int a = 0; a < 2; ++a) {
          const double acc = pd.k_f * (pd.k_p * (w[a] - x[a]) - v[a]);
          cmd[a] = std::clamp(acc / spec.true_k_theta, -pd.angle_limit, pd.angle_limit);
          if (k == 0) th[a] = cmd[a];  // the attitude starts at the first command, as the model
        }
      }
      t.push_back(time);
      px.push_back(x[0]);
      py.push_back(x[1]);
      cx.push_back(cmd[0]);
      cy.push_back(cmd[1]);
      for (int a = 0; a < 2; ++a) {  // the same exact interval formulas as the model
        const double e = std::exp(-h / spec.true_lag_s), gap = th[a] - cmd[a];
        x[a] += v[a] * h + spec.true_k_theta * (cmd[a] * h * h / 2 + gap * spec.true_lag_s * (h - spec.true_lag_s * (1 - e)));
        v[a] += spec.true_k_theta * (cmd[a] * h + gap * spec.true_lag_s * (1 - e));
        th[a] = cmd[a] + gap * e;
      }
    }
  }
  // Sensing: every 200 Hz row keeps its command (the flight controller logs them); positions
  // are kept at the sensing rate, the other rows carry NaN (no fix).
  const long stride = std::max<long>(1, std::lround(200.0 / rates.log_hz));
  for (std::size_t k = 0; k < t.size(); ++k) {
    const bool fix = static_cast<long>(k) % stride == 0;
    log.x.t.push_back(t[k]);
    log.y.t.push_back(t[k]);
    log.x.position.push_back(fix ? px[k] + noise(rng) : std::nan(""));
    log.y.position.push_back(fix ? py[k] + noise(rng) : std::nan(""));
    log.x.command.push_back(cx[k]);
    log.y.command.push_back(cy[k]);
  }
  return log;
}

}  // namespace mast::fitting
