// k_theta identification (issue 3, 4b): exact derivatives, exact recovery without noise, the
// coverage of the reported 2-sigma interval over seeded motion-capture logs, honest (wider)
// intervals from GPS-grade logs, and the estimate from logs of the full quadrotor model.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "fitting/k_theta/fit_k_theta.hpp"
#include "fitting/k_theta/simulated_flight_log.hpp"
#include "solvers/nlp/derivative_check.hpp"
#include "tests/support/property_cases.hpp"

namespace mf = mast::fitting;
namespace mp = mast::problems;

TEST(KThetaFit, GradientIsExact) {
  mf::SimulatedLogSpec spec;
  spec.source = mf::LogSource::lagged_double_integrator;
  spec.duration_s = 5;
  const auto log = mf::simulate_flight_log(spec);
  const auto kp = mp::k_theta_problem(log.x);
  const auto report = mast::nlp::check_derivatives(kp.problem, kp.problem.initial_point());
  EXPECT_TRUE(report.ok()) << report.to_string();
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
  Eigen::VectorXd truth(5);
  truth << 7.3, 0.04, 0, 0, 0;
  const Eigen::VectorXd r = mp::k_theta_residuals<double>(clean, truth);
  for (std::size_t i = 0; i < clean.position.size(); ++i) clean.position[i] += r(static_cast<Eigen::Index>(i));
  const auto e = mf::fit_k_theta(clean);
  ASSERT_TRUE(e.success()) << e.solve.message;
  EXPECT_NEAR(e.k_theta, 7.3, 1e-6);
  EXPECT_NEAR(e.lag, 0.04, 1e-6);
  EXPECT_LT(e.rmse, 1e-8);
}

// 50 seeded motion-capture logs of the identification model with a known gain: the estimate is
// within 2 % and its 2-sigma interval covers the truth in at least 90 % of the runs.
TEST(KThetaFit, MotionCaptureIntervalsCoverTheTruth) {
  // 50 by default (the acceptance count); the sanitizer leg sets fewer.
  const int runs = mast::testing::property_cases("MAST_K_THETA_SEEDS", 50);
  int covered = 0;
  double worst_rel = 0, mean_stderr = 0;
  for (int seed = 1; seed <= runs; ++seed) {
    mf::SimulatedLogSpec spec;
    spec.source = mf::LogSource::lagged_double_integrator;
    spec.true_k_theta = 7.88;  // the thesis's 0.1375 m/s^2 per degree
    spec.seed = static_cast<std::uint64_t>(seed);
    const auto log = mf::simulate_flight_log(spec);
    const auto e = mf::fit_k_theta(log.x);
    ASSERT_TRUE(e.success()) << "seed " << seed << ": " << mast::nlp::to_string(e.solve.status) << " " << e.solve.message;
    const double rel = std::abs(e.k_theta / spec.true_k_theta - 1);
    worst_rel = std::max(worst_rel, rel);
    mean_stderr += e.k_theta_stderr / runs;
    EXPECT_LT(rel, 0.02) << "seed " << seed;
    covered += std::abs(e.k_theta - spec.true_k_theta) <= 2 * e.k_theta_stderr ? 1 : 0;
  }
  std::printf("[ k_theta, motion capture ] %d/%d intervals cover; worst relative error %.2e; "
              "mean stderr %.2e m/s^2/rad\n", covered, runs, worst_rel, mean_stderr);
  EXPECT_GE(covered, (9 * runs) / 10);
}

// Logs of the full quadrotor model: the lagged double integrator is not the truth (thrust and
// tilt couple through the altitude loop, the attitude response is second order and torque
// limited), so the estimate is near g but the residuals are well above the 1 mm sensor noise and
// the Gauss-Newton interval, which assumes a true model, is too narrow. Measured and pinned here
// rather than hidden (docs/k_theta_identification.md).
TEST(KThetaFit, QuadrotorLogsGiveGainsNearGWithVisibleModelError) {
  // Full quadrotor flights per vehicle: 3 by default, fewer in the sanitizer leg.
  const int flights = mast::testing::property_cases("MAST_K_THETA_FLIGHTS", 3);
  for (const char* vehicle : {"crazyflie_2_0", "outdoor_quadrotor"}) {
    for (std::uint64_t seed = 1; seed <= static_cast<std::uint64_t>(flights); ++seed) {
      mf::SimulatedLogSpec spec;
      spec.vehicle = vehicle;
      spec.seed = seed;
      const auto log = mf::simulate_flight_log(spec);
      for (const auto* axis : {&log.x, &log.y}) {
        const auto e = mf::fit_k_theta(*axis);
        ASSERT_TRUE(e.success()) << vehicle << " seed " << seed << ": " << e.solve.message;
        EXPECT_NEAR(e.k_theta / log.true_k_theta, 1.0, 0.05) << vehicle << " seed " << seed;
        EXPECT_GT(e.rmse, 3 * log.noise_sigma_m) << vehicle << " seed " << seed;
      }
    }
  }
}

// GPS-grade logs (5 Hz fixes, 2.5 m CEP) of the outdoor vehicle over 30 m waypoints: the interval
// is an order of magnitude wider than from motion capture, the residuals are the GPS noise, and
// the estimate stays within 2 % of g. The model error (about 1 % on the roll axis) is still
// larger than 3 sigma in some fits: printed, not hidden.
TEST(KThetaFit, GpsLogsReportWiderIntervals) {
  int consistent = 0, fits = 0;
  const int flights = std::min(2, mast::testing::property_cases("MAST_K_THETA_FLIGHTS", 3));
  for (std::uint64_t seed = 1; seed <= static_cast<std::uint64_t>(flights); ++seed) {
    mf::SimulatedLogSpec gps;
    gps.vehicle = "outdoor_quadrotor";
    gps.sensing = mf::Sensing::gps;
    gps.duration_s = 120;
    gps.waypoint_range_m = 30;
    gps.waypoint_dwell_s = 10;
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
      std::printf("[ k_theta, GPS ] seed %d axis %d: %.4f +- %.4f (motion capture +- %.4f) m/s^2/rad\n",
                  static_cast<int>(seed), axis, eg.k_theta, eg.k_theta_stderr, em.k_theta_stderr);
      consistent += std::abs(eg.k_theta - lg.true_k_theta) <= 3 * eg.k_theta_stderr ? 1 : 0;
      ++fits;
    }
  }
  std::printf("[ k_theta, GPS ] %d of %d estimates within 3 sigma of g\n", consistent, fits);
}
