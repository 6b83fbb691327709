// k_theta identification: exact Jacobians, exact recovery without noise, the
// coverage of the reported 2-sigma interval over seeded motion-capture logs of the
// identification model and of the FULL quadrotor simulator flying the identification manoeuvre,
// honest (wider) intervals from GPS-grade logs, and the model error of large-angle logs, pinned.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "mast/fitting/k_theta/fit_k_theta.hpp"
#include "mast/fitting/k_theta/simulated_flight_log.hpp"
#include "mast/solvers/least_squares/jacobian_check.hpp"
#include "tests/support/property_cases.hpp"

namespace mf = mast::fitting;
namespace mp = mast::problems;

TEST(KThetaFit, JacobianIsExact) {
  mf::SimulatedLogSpec spec;
  spec.source = mf::LogSource::lagged_double_integrator;
  spec.duration_s = 5;
  const auto log = mf::simulate_flight_log(spec);
  const auto kp = mp::k_theta_problem(log.x);
  const auto report = mast::solvers::check_jacobians(kp.problem, kp.problem.initial_point());
  EXPECT_TRUE(report.ok()) << report.to_string();
  EXPECT_EQ(report.entries_checked, 4 * kp.problem.num_residuals());
}

TEST(KThetaFit, RecoversTheModelExactlyWithoutNoise) {
  mf::SimulatedLogSpec spec;
  spec.source = mf::LogSource::lagged_double_integrator;
  spec.true_k_theta = 7.3;
  spec.true_lag_s = 0.04;
  spec.duration_s = 20;
  const auto log = mf::simulate_flight_log(spec);
  // Remove the noise: replace each position by the model's own prediction at the truth
  // (position + residual), so the log is exactly the model's output.
  mp::KThetaAxisData clean = log.x;
  Eigen::VectorXd truth(mp::kKThetaParameters);
  truth << 7.3, 0.04, 0, 0;
  const Eigen::VectorXd r = mp::k_theta_residuals<double>(clean, truth);
  for (std::size_t i = 0; i < clean.position.size(); ++i) clean.position[i] += r(static_cast<Eigen::Index>(i));
  const auto e = mf::fit_k_theta(clean);
  ASSERT_TRUE(e.success()) << e.solve.message;
  EXPECT_NEAR(e.k_theta, 7.3, 1e-6);
  EXPECT_NEAR(e.lag, 0.04, 1e-6);
  EXPECT_LT(e.rmse, 1e-8);
}

// Ceres (the default) and Ipopt (Gauss-Newton through the NLP interface) reach the same optimum
// on the logs the shipped configs fit (the identification manoeuvre, motion capture and GPS),
// both axes, with the same standard errors. From motion capture nothing is flagged; from GPS
// fixes (5 Hz, metre noise) the 20 ms attitude lag cannot be seen, and it ends on its 1 ms
// lower bound, flagged.
TEST(KThetaFit, CeresAndIpoptAgreeOnTheShippedLogs) {
  for (const mf::Sensing sensing : {mf::Sensing::motion_capture, mf::Sensing::gps}) {
    const auto log = mf::simulate_flight_log(mf::identification_manoeuvre(sensing));
    for (const mp::KThetaAxisData* axis : {&log.x, &log.y}) {
      const auto ceres = mf::fit_k_theta(*axis, "ceres"), ipopt = mf::fit_k_theta(*axis, "ipopt");
      ASSERT_EQ(ceres.solve.status, mast::solvers::Status::solved) << ceres.solve.solver_message;
      ASSERT_TRUE(ipopt.success()) << ipopt.solve.solver_message;
      EXPECT_NEAR(ceres.k_theta, ipopt.k_theta, 1e-7 * ceres.k_theta);
      EXPECT_NEAR(ceres.lag, ipopt.lag, 1e-7);  // s
      EXPECT_NEAR(ceres.k_theta_stderr, ipopt.k_theta_stderr, 1e-4 * ceres.k_theta_stderr);
      const bool gps = sensing == mf::Sensing::gps;
      EXPECT_EQ(ceres.uncertainty.flags[mp::lag],
                gps ? mast::solvers::ParameterFlag::at_bound : mast::solvers::ParameterFlag::none);
      EXPECT_EQ(ipopt.uncertainty.flags[mp::lag], ceres.uncertainty.flags[mp::lag]);
      EXPECT_EQ(ceres.uncertainty.flags[mp::k_theta], mast::solvers::ParameterFlag::none);
    }
  }
}

namespace {

struct Coverage {
  int covered[2] = {0, 0}, runs = 0;
  double worst_rel = 0, mean_stderr = 0, mean_rel = 0, mean_z = 0;
};

// Fits both axes of `runs` seeded logs; every fit must solve and be within 2 %.
template <class MakeSpec>
Coverage coverage_over_seeds(int runs, MakeSpec make_spec) {
  Coverage c;
  c.runs = runs;
  for (int seed = 1; seed <= runs; ++seed) {
    mf::SimulatedLogSpec spec = make_spec();
    spec.seed = static_cast<std::uint64_t>(seed);
    const auto log = mf::simulate_flight_log(spec);
    for (int axis = 0; axis < 2; ++axis) {
      const auto e = mf::fit_k_theta(axis == 0 ? log.x : log.y);
      EXPECT_TRUE(e.success()) << "seed " << seed << " axis " << axis << ": "
                               << mast::solvers::to_string(e.solve.status) << " " << e.solve.message;
      if (!e.success()) continue;
      const double rel = e.k_theta / log.true_k_theta - 1;
      EXPECT_LT(std::abs(rel), 0.02) << "seed " << seed << " axis " << axis;
      c.worst_rel = std::max(c.worst_rel, std::abs(rel));
      c.mean_stderr += e.k_theta_stderr / (2 * runs);
      c.mean_rel += rel / (2 * runs);
      c.mean_z += (e.k_theta - log.true_k_theta) / e.k_theta_stderr / (2 * runs);
      c.covered[axis] += std::abs(e.k_theta - log.true_k_theta) <= 2 * e.k_theta_stderr ? 1 : 0;
    }
  }
  return c;
}

}  // namespace

// 50 seeded motion-capture logs of the identification model with a known gain: the estimate is
// within 2 % and its 2-sigma interval covers the truth in at least 90 % of the runs, per axis.
TEST(KThetaFit, MotionCaptureIntervalsCoverTheTruth) {
  // 50 by default (the acceptance count); the sanitizer leg sets fewer.
  const int runs = mast::testing::property_cases("MAST_K_THETA_SEEDS", 50);
  const auto c = coverage_over_seeds(runs, [] {
    mf::SimulatedLogSpec spec;
    spec.source = mf::LogSource::lagged_double_integrator;
    spec.true_k_theta = 7.88;  // the thesis's 0.1375 m/s^2 per degree
    return spec;
  });
  std::printf("[ k_theta, model logs, motion capture ] %d/%d (x) and %d/%d (y) intervals cover; "
              "worst relative error %.2e; mean stderr %.2e m/s^2/rad\n",
              c.covered[0], runs, c.covered[1], runs, c.worst_rel, c.mean_stderr);
  EXPECT_GE(c.covered[0], (9 * runs) / 10);
  EXPECT_GE(c.covered[1], (9 * runs) / 10);
}

// k_theta identified on the FULL simulator (rigid body, mixer, rotor limits,
// attitude PD at 1 kHz, altitude hold, heading hold; dynamics/quadrotor/) flying the
// identification manoeuvre, seen by motion capture (200 Hz, 1 mm): per axis, the estimate is
// within 2 % of the simulator's true effective gain g (the linearisation about hover,
// docs/quadrotor.md) and its 2-sigma interval covers g in at least 90 % of 50 seeded runs.
TEST(KThetaFit, FullSimulatorMotionCaptureIntervalsCoverG) {
  const int runs = mast::testing::property_cases("MAST_K_THETA_SEEDS", 50);
  const auto start = std::chrono::steady_clock::now();
  const auto c = coverage_over_seeds(
      runs, [] { return mf::identification_manoeuvre(mf::Sensing::motion_capture); });
  std::printf("[ k_theta, Crazyflie simulator, motion capture ] %d/%d (x) and %d/%d (y) intervals "
              "cover g; worst relative error %.2e; mean relative error %.2e (mean z %.2f); mean "
              "stderr %.2e m/s^2/rad; %.1f s\n",
              c.covered[0], runs, c.covered[1], runs, c.worst_rel, c.mean_rel, c.mean_z,
              c.mean_stderr,
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  EXPECT_GE(c.covered[0], (9 * runs) / 10);
  EXPECT_GE(c.covered[1], (9 * runs) / 10);
  EXPECT_LT(c.worst_rel, 0.02);
}

// GPS-grade logs (5 Hz fixes, 2.5 m CEP) of the outdoor vehicle flying the GPS identification
// manoeuvre (+-30 m set points, commands saturated at 1 degree): the interval is more than five
// times wider than from motion capture of the same flight, the residuals are the GPS noise, and
// the interval is honest: it covers g (checked at 3 sigma per fit; the 2-sigma count is printed).
TEST(KThetaFit, GpsLogsReportWiderHonestIntervals) {
  int covered2 = 0, fits = 0;
  const int flights = std::min(3, mast::testing::property_cases("MAST_K_THETA_FLIGHTS", 3));
  for (std::uint64_t seed = 1; seed <= static_cast<std::uint64_t>(flights); ++seed) {
    mf::SimulatedLogSpec gps = mf::identification_manoeuvre(mf::Sensing::gps, "outdoor_quadrotor");
    gps.seed = seed;
    mf::SimulatedLogSpec mocap = gps;
    mocap.sensing = mf::Sensing::motion_capture;
    const auto lg = mf::simulate_flight_log(gps), lm = mf::simulate_flight_log(mocap);
    for (int axis = 0; axis < 2; ++axis) {
      const auto eg = mf::fit_k_theta(axis == 0 ? lg.x : lg.y);
      const auto em = mf::fit_k_theta(axis == 0 ? lm.x : lm.y);
      ASSERT_TRUE(eg.success() && em.success());
      EXPECT_GT(eg.k_theta_stderr, 5 * em.k_theta_stderr) << "seed " << seed;
      EXPECT_NEAR(eg.rmse, lg.noise_sigma_m, 0.2 * lg.noise_sigma_m);
      EXPECT_NEAR(eg.k_theta / lg.true_k_theta, 1.0, 0.02) << "seed " << seed;
      EXPECT_LE(std::abs(eg.k_theta - lg.true_k_theta), 3 * eg.k_theta_stderr) << "seed " << seed;
      std::printf("[ k_theta, GPS ] seed %d axis %d: %.4f +- %.4f (motion capture of the same "
                  "flight +- %.5f) m/s^2/rad\n",
                  static_cast<int>(seed), axis, eg.k_theta, eg.k_theta_stderr, em.k_theta_stderr);
      covered2 += std::abs(eg.k_theta - lg.true_k_theta) <= 2 * eg.k_theta_stderr ? 1 : 0;
      ++fits;
    }
  }
  std::printf("[ k_theta, GPS ] %d of %d 2-sigma intervals cover g\n", covered2, fits);
}

// The model error, pinned: large-angle logs (the PD loop between +-1.5 m waypoints, commands
// saturated at 7 degrees, torque-limited attitude reversals) are not the identification model.
// The estimate stays within 3 % of g, but the residuals are well above the 1 mm noise and the
// Gauss-Newton interval, which assumes a true model, misses g. Measured, not hidden
// (docs/quadrotor.md); this is why the identification manoeuvre keeps the attitude small.
TEST(KThetaFit, LargeAngleLogsShowTheModelError) {
  const int flights = mast::testing::property_cases("MAST_K_THETA_FLIGHTS", 3);
  int missed = 0, fits = 0;
  for (std::uint64_t seed = 1; seed <= static_cast<std::uint64_t>(flights); ++seed) {
    mf::SimulatedLogSpec spec;  // 7 degrees, +-1.5 m, 30 s
    spec.seed = seed;
    const auto log = mf::simulate_flight_log(spec);
    for (const auto* axis : {&log.x, &log.y}) {
      const auto e = mf::fit_k_theta(*axis);
      ASSERT_TRUE(e.success()) << "seed " << seed << ": " << e.solve.message;
      EXPECT_NEAR(e.k_theta / log.true_k_theta, 1.0, 0.03) << "seed " << seed;
      EXPECT_GT(e.rmse, 2 * log.noise_sigma_m) << "seed " << seed;
      missed += std::abs(e.k_theta - log.true_k_theta) > 2 * e.k_theta_stderr ? 1 : 0;
      ++fits;
    }
  }
  std::printf("[ k_theta, 7 degree logs ] %d of %d 2-sigma intervals miss g\n", missed, fits);
  EXPECT_GT(missed, fits / 2);
}
