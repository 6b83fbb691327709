// Minimum-time collocation: exact derivatives through the shared model, Drake's classic check,
// and agreement between the two schemes.
#include <gtest/gtest.h>

#include <random>

#include "mast/dynamics/double_integrator.hpp"
#include "mast/problems/time_optimal/collocation_layout.hpp"
#include "mast/problems/time_optimal/double_integrator_collocation.hpp"
#include "mast/problems/time_optimal/min_time_problem.hpp"
#include "mast/solvers/nlp/derivative_check.hpp"

using namespace mast;
using problems::CollocationGrid;
using problems::CollocationScheme;

namespace {

problems::MinTimeSpec spec_2d(CollocationScheme scheme) {
  problems::MinTimeSpec s;
  s.initial_state = Eigen::Vector4d(1.0, -0.5, 0.2, 0.3);
  s.final_state = Eigen::Vector4d(0.0, 0.0, 0.0, 0.0);
  s.input_lower = Eigen::Vector2d(-1.0, -0.5);
  s.input_upper = Eigen::Vector2d(1.0, 0.5);
  s.duration_guess = 2.0;
  s.grid = {7, scheme};
  return s;
}

}  // namespace

TEST(MinTimeCollocation, DerivativesMatchFiniteDifferencesAtRandomPoints) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (auto scheme : {CollocationScheme::trapezoidal, CollocationScheme::hermite_simpson}) {
    const solvers::Problem p = problems::min_time_problem<dynamics::DoubleIntegrator2D>(spec_2d(scheme));
    Eigen::VectorXd x(p.num_variables());
    for (int i = 0; i < x.size(); ++i) x(i) = u(rng);
    x(p.variable_offset("duration")) = 1.7;
    const auto report = solvers::check_derivatives(p, x);
    EXPECT_TRUE(report.ok()) << report.to_string();
    EXPECT_GT(report.entries_checked, 0);
  }
}

TEST(MinTimeCollocation, DrakeDoubleIntegratorTakesTwoSecondsWithOneSwitch) {
  // Every back-end that takes equality constraints with gradients; SLSQP is dense, so it gets a
  // coarser grid.
  struct Case {
    const char* solver;
    CollocationGrid grid;
  };
  for (const Case& c : {Case{"ipopt", {101, CollocationScheme::trapezoidal}},
                        Case{"ipopt", {101, CollocationScheme::hermite_simpson}},
                        Case{"nlopt-slsqp", {41, CollocationScheme::hermite_simpson}}}) {
    SCOPED_TRACE(std::string(c.solver) + ", " + std::to_string(c.grid.nodes) + " nodes");
    const auto r = problems::min_time_by_collocation(-1, 0, 0, 0, 1, c.grid, c.solver);
    ASSERT_TRUE(r.result.success()) << solvers::to_string(r.result.status) << " " << r.result.message;
    // Hermite-Simpson is exact for this piecewise-quadratic trajectory up to the solver
    // tolerance; the trapezoidal rule carries an O(h^2) error in T.
    const double tol = c.grid.scheme == CollocationScheme::hermite_simpson ? 1e-6 : 1e-3;
    EXPECT_NEAR(r.duration, 2.0, 2.0 * tol);
    EXPECT_NEAR(r.switch_time, 1.0, 2.0 * tol);
    EXPECT_EQ(r.u_first, 1);
    EXPECT_LT(r.result.max_violation, 1e-6);
  }
}

TEST(MinTimeCollocation, SlsqpAgreesWithIpopt) {
  const CollocationGrid grid{31, CollocationScheme::hermite_simpson};
  const auto a = problems::min_time_by_collocation(0.3, 1.2, -0.5, 0.4, 0.7, grid, "ipopt");
  const auto b = problems::min_time_by_collocation(0.3, 1.2, -0.5, 0.4, 0.7, grid, "nlopt-slsqp");
  ASSERT_TRUE(a.result.success()) << a.result.message;
  ASSERT_TRUE(b.result.success()) << b.result.message;
  EXPECT_NEAR(a.duration, b.duration, 1e-6 * a.duration);
  EXPECT_EQ(a.u_first, -1);
}

TEST(MinTimeCollocation, RejectsBadSpecsByName) {
  EXPECT_THROW(problems::min_time_by_collocation(0, 0, 1, 0, 0.0, CollocationGrid{}),
               std::invalid_argument);
  EXPECT_THROW(problems::min_time_by_collocation(0, 0, 1, 0, 1.0, CollocationGrid{2}),
               std::invalid_argument);
  auto s = spec_2d(CollocationScheme::trapezoidal);
  s.initial_state = Eigen::Vector2d(0, 0);
  try {
    problems::min_time_problem<dynamics::DoubleIntegrator2D>(s);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("initial_state has 2 entries"), std::string::npos);
  }
}

// The typed layout: the cubic meets both end states, its velocity and acceleration are its
// derivatives (central differences), and a trajectory written as the guess reads back.
TEST(CollocationLayout, CubicMeetsEndStatesAndIsDifferentiatedRight) {
  const Eigen::VectorXd p0 = Eigen::Vector2d(1.0, -2.0), v0 = Eigen::Vector2d(0.5, 0.25);
  const Eigen::VectorXd pf = Eigen::Vector2d(-0.5, 3.0), vf = Eigen::Vector2d(0.0, -1.0);
  const double T = 2.5;
  const auto a = problems::cubic_between(p0, v0, pf, vf, T, 0.0), b = problems::cubic_between(p0, v0, pf, vf, T, 1.0);
  EXPECT_LT((a.position - p0).norm(), 1e-15);
  EXPECT_LT((a.velocity - v0).norm(), 1e-15);
  EXPECT_LT((b.position - pf).norm(), 1e-14);
  EXPECT_LT((b.velocity - vf).norm(), 1e-14);
  const double s = 0.37, ds = 1e-6;
  const auto lo = problems::cubic_between(p0, v0, pf, vf, T, s - ds), hi = problems::cubic_between(p0, v0, pf, vf, T, s + ds);
  const auto mid = problems::cubic_between(p0, v0, pf, vf, T, s);
  EXPECT_LT(((hi.position - lo.position) / (2 * ds * T) - mid.velocity).norm(), 1e-8);
  EXPECT_LT(((hi.velocity - lo.velocity) / (2 * ds * T) - mid.acceleration).norm(), 1e-7);
}

TEST(CollocationLayout, GuessWrittenIsTheTrajectoryRead) {
  problems::MinTimeSpec spec;
  spec.initial_state = Eigen::Vector4d(1, -1, 0, 0);
  spec.final_state = Eigen::Vector4d::Zero();
  spec.input_lower = Eigen::Vector2d::Constant(-1);
  spec.input_upper = Eigen::Vector2d::Constant(1);
  spec.grid.nodes = 11;
  solvers::Problem problem = problems::min_time_problem<dynamics::DoubleIntegrator2D>(spec);
  const problems::CollocationTrajectory guess =
      problems::cubic_guess(spec.grid, 3.0, Eigen::Vector2d(1, -1), Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(),
                            Eigen::Vector2d::Zero());
  ASSERT_EQ(guess.states.rows(), spec.grid.points());
  ASSERT_EQ(guess.states.cols(), 4);
  problems::set_initial_trajectory(problem, guess);
  const auto back = problems::read_trajectory(problem, problem.initial_point(), {}, 4, 2);
  EXPECT_EQ(back.duration, 3.0);
  EXPECT_EQ(back.states, guess.states);
  EXPECT_EQ(back.inputs, guess.inputs);
  // Point p's state sits at entries 4p..4p+3 of the "states" block.
  EXPECT_EQ(problem.block_value("states", problem.initial_point())(4 * 3 + 2), guess.states(3, 2));
  EXPECT_THROW(problems::read_trajectory(problem, problem.initial_point(), {}, 3, 2), std::invalid_argument);
}
