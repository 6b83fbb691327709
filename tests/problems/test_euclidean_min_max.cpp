// The planar follower with a Euclidean input bound against a per-axis bounded leader: the
// guaranteed time T_E of z'' = w, w in W = D(beta) - Q, by collocation (Ipopt), checked against
// independent closed forms:
//   * with the box follower set the same construction must give the thesis's per-axis min-max
//     time (max over axes of the 1-D closed form with bound beta - beta_0);
//   * D(beta) lies between the boxes of half-width beta/sqrt(2) and beta, so T_E lies between
//     the per-axis times with those follower bounds;
//   * beta_0 = 0 with a motion along one line is the 1-D transfer with bound beta.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <random>

#include "mast/problems/consensus_tracking/euclidean_min_max.hpp"
#include "mast/solvers/closed_form/time_optimal_transfer.hpp"
#include "mast/solvers/nlp/derivative_check.hpp"
#include "tests/support/property_cases.hpp"
#include "tests/support/error_of.hpp"

using namespace mast;
using problems::FollowerInputSet;

namespace {

const problems::CollocationGrid kGrid{41, problems::CollocationScheme::hermite_simpson};

// The counter-strategy is admissible: w + q in D(beta) for every corner q of Q (hence for all
// of Q, by convexity), at every point; and the ends are met.
void expect_admissible(const problems::EuclideanMinMax& r, const Eigen::Vector2d& z0,
                       const Eigen::Vector2d& zdot0, double beta, double beta0) {
  ASSERT_GT(r.t.size(), 0);
  EXPECT_LT((r.z.row(0).transpose() - z0).norm(), 1e-6);
  EXPECT_LT((r.zdot.row(0).transpose() - zdot0).norm(), 1e-6);
  EXPECT_LT(r.z.row(r.z.rows() - 1).norm(), 1e-6);
  EXPECT_LT(r.zdot.row(r.zdot.rows() - 1).norm(), 1e-6);
  for (Eigen::Index p = 0; p < r.w.rows(); ++p)
    for (const double qx : {-beta0, beta0})
      for (const double qy : {-beta0, beta0})
        EXPECT_LE((r.w.row(p).transpose() + Eigen::Vector2d(qx, qy)).norm(), beta * (1 + 1e-6));
}

int cases_from(const char* variable, int fallback) {
  // The variable, else MAST_COLLOCATION_CASES (10 in the sanitizer leg), else the fallback.
  return mast::testing::property_cases(
      variable, mast::testing::property_cases("MAST_COLLOCATION_CASES", fallback));
}

}  // namespace

TEST(EuclideanMinMax, BoxFollowerReproducesThePerAxisMinMaxTime) {
  const int cases = std::min(10, cases_from("MAST_EUCLIDEAN_CASES", 10));
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> state(-2.0, 2.0), leader(0.0, 0.5), extra(0.1, 2.0);
  double worst = 0;
  for (int c = 0; c < cases; ++c) {
    const Eigen::Vector2d z0(state(rng), state(rng)), zdot0(state(rng), state(rng));
    const double beta0 = leader(rng), beta = beta0 + extra(rng);
    // Independent reference: max over axes of the 1-D closed form with bound beta - beta_0.
    double exact = 0;
    for (int i = 0; i < 2; ++i)
      exact = std::max(
          exact, solvers::time_optimal_transfer(z0[i], zdot0[i], 0, 0, beta - beta0).duration);
    EXPECT_NEAR(problems::per_axis_min_max_time(z0, zdot0, beta, beta0), exact, 1e-12 * exact);
    const auto num =
        problems::euclidean_min_max_time(z0, zdot0, beta, beta0, kGrid, FollowerInputSet::box);
    ASSERT_TRUE(num.result.success()) << solvers::to_string(num.result.status);
    const double rel = std::abs(num.duration - exact) / exact;
    worst = std::max(worst, rel);
    EXPECT_LT(rel, 1e-3) << "case " << c << ": collocation " << num.duration << " s, per-axis "
                         << exact << " s";
  }
  std::cout << "[ info ] box W vs per-axis min-max: " << cases
            << " cases, worst relative difference " << worst << "\n";
}

TEST(EuclideanMinMax, GuaranteedTimeLiesBetweenTheInnerAndOuterBoxTimes) {
  const int cases = cases_from("MAST_EUCLIDEAN_CASES", 50);
  std::mt19937_64 rng(20261215);
  std::uniform_real_distribution<double> state(-2.0, 2.0), leader(0.0, 0.5), unit(0.0, 1.0);
  double low_ratio_min = 1e9, low_ratio_max = 0, high_ratio_min = 1e9, high_ratio_max = 0;
  double worst_violation = -1e9;
  const auto start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  std::printf("[ info ] %4s %8s %8s %7s %7s %12s %8s %14s\n", "case", "beta_0", "beta", "|z0|",
              "|zdot0|", "T_box(beta)", "T_E", "T_box(beta/r2)");
  for (int c = 0; c < cases; ++c) {
    const Eigen::Vector2d z0(state(rng), state(rng)), zdot0(state(rng), state(rng));
    const double beta0 = leader(rng);
    const double lo = std::sqrt(2.0) * beta0 + 0.1;
    const double beta = lo + (2.5 - lo) * unit(rng);
    const double outer = problems::per_axis_min_max_time(z0, zdot0, beta, beta0);
    const double inner = problems::per_axis_min_max_time(z0, zdot0, beta / std::sqrt(2.0), beta0);
    const auto num = problems::euclidean_min_max_time(z0, zdot0, beta, beta0, kGrid);
    SCOPED_TRACE("case " + std::to_string(c));
    ASSERT_TRUE(num.result.success()) << solvers::to_string(num.result.status);
    const double te = num.duration;
    std::printf("[ info ] %4d %8.4f %8.4f %7.3f %7.3f %12.5f %8.5f %14.5f\n", c, beta0, beta,
                z0.norm(), zdot0.norm(), outer, te, inner);
    EXPECT_GE(te, outer * (1 - 1e-3)) << "T_E beats the box that contains the disc";
    EXPECT_LE(te, inner * (1 + 1e-3)) << "T_E is slower than the box inside the disc";
    worst_violation = std::max({worst_violation, (outer - te) / outer, (te - inner) / inner});
    low_ratio_min = std::min(low_ratio_min, te / outer);
    low_ratio_max = std::max(low_ratio_max, te / outer);
    high_ratio_min = std::min(high_ratio_min, te / inner);
    high_ratio_max = std::max(high_ratio_max, te / inner);
    expect_admissible(num, z0, zdot0, beta, beta0);
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double cpu = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  std::cout << "[ info ] " << cases << " cases: T_E / T_box(beta) in [" << low_ratio_min << ", "
            << low_ratio_max << "], T_E / T_box(beta/sqrt2) in [" << high_ratio_min << ", "
            << high_ratio_max << "], largest relative bracket violation " << worst_violation
            << " (negative: strictly inside); " << seconds / cases << " s wall, " << cpu / cases
            << " s CPU per case\n";
}

TEST(EuclideanMinMax, RestingLeaderAndMotionAlongALineIsTheOneAxisTransfer) {
  // With beta_0 = 0, W = D(beta); along a line the optimum stays on it with |w| = beta. The
  // disc is round, so the line may point anywhere.
  double worst = 0;
  for (const double angle : {0.0, 2.5}) {
    for (const auto& [x, v] : {std::pair{1.5, 0.3}, std::pair{-0.8, 1.2}, std::pair{0.4, -1.7}}) {
      const Eigen::Vector2d e(std::cos(angle), std::sin(angle));
      const double beta = 1.3;
      const double exact = solvers::time_optimal_transfer(x, v, 0, 0, beta).duration;
      const auto num = problems::euclidean_min_max_time(x * e, v * e, beta, 0.0, kGrid);
      ASSERT_TRUE(num.result.success()) << solvers::to_string(num.result.status);
      worst = std::max(worst, std::abs(num.duration - exact) / exact);
      EXPECT_NEAR(num.duration, exact, 1e-3 * exact)
          << "angle " << angle << ", x " << x << ", v " << v;
    }
  }
  std::cout << "[ info ] beta_0 = 0 along a line: worst relative difference " << worst << "\n";
}

TEST(EuclideanMinMax, ExactJacobianOfTheResidualConstraint) {
  const problems::CollocationGrid grid{6, problems::CollocationScheme::hermite_simpson};
  const solvers::Problem problem = problems::euclidean_min_max_problem(
      {1.0, -0.5}, {0.2, 0.7}, 1.2, 0.3, FollowerInputSet::disc, grid, 2.0);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3);
  Eigen::VectorXd x = problem.initial_point();
  for (Eigen::Index i = 0; i < x.size(); ++i) x(i) += jitter(rng);
  const auto report = solvers::check_derivatives(problem, x);
  EXPECT_TRUE(report.ok()) << report.to_string();
  EXPECT_GT(report.entries_checked, 0);
}

TEST(EuclideanMinMax, BadInputsNameTheQuantityAndTheLimit) {
  const auto expect_error = [](auto&& call, const std::string& needle) {
    const std::string m = mast::testing::error_of(call);
    EXPECT_NE(m.find(needle), std::string::npos) << "expected an error mentioning '" << needle << "': " << m;
  };
  const Eigen::Vector2d z(1, 0), v(0, 0);
  using problems::euclidean_min_max_time;
  // sqrt(2) * 0.5 = 0.707...: a disc of radius 0.7 cannot cancel every corner of Q.
  expect_error([&] { euclidean_min_max_time(z, v, 0.7, 0.5, kGrid); }, "sqrt(2) beta_0 = 0.707");
  // The box [-0.7, 0.7]^2 can: its difference with Q is the box of half-width 0.2.
  EXPECT_NO_THROW(
      problems::validate_euclidean_min_max(z, v, 0.7, 0.5, FollowerInputSet::box, kGrid));
  expect_error([&] { euclidean_min_max_time(z, v, 1.0, -0.1, kGrid); }, "beta_0 = -0.1");
  expect_error([&] { euclidean_min_max_time({NAN, 0}, v, 1.0, 0.1, kGrid); }, "z0 = (nan, 0)");
  expect_error([&] { euclidean_min_max_time(z, v, 1.0, 0.1, {2}); }, "nodes = 2");
  expect_error([&] { problems::per_axis_min_max_time(z, v, 0.5, 0.5); }, "> beta_0 = 0.5");
}
