// Minimum-time collocation: exact derivatives through the shared model, Drake's classic check,
// and agreement between the two schemes.
#include <gtest/gtest.h>

#include <random>

#include "mast/dynamics/double_integrator.hpp"
#include "mast/problems/time_optimal/double_integrator_collocation.hpp"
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
  for (auto scheme : {CollocationScheme::Trapezoidal, CollocationScheme::HermiteSimpson}) {
    const nlp::Problem p = problems::min_time_problem<dynamics::DoubleIntegrator2D>(spec_2d(scheme));
    Eigen::VectorXd x(p.num_variables());
    for (int i = 0; i < x.size(); ++i) x(i) = u(rng);
    x(p.variable_offset("duration")) = 1.7;
    const auto report = nlp::check_derivatives(p, x);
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
  for (const Case& c : {Case{"ipopt", {101, CollocationScheme::Trapezoidal}},
                        Case{"ipopt", {101, CollocationScheme::HermiteSimpson}},
                        Case{"nlopt-slsqp", {41, CollocationScheme::HermiteSimpson}}}) {
    SCOPED_TRACE(std::string(c.solver) + ", " + std::to_string(c.grid.nodes) + " nodes");
    const auto r = problems::min_time_by_collocation(-1, 0, 0, 0, 1, c.grid, c.solver);
    ASSERT_TRUE(r.result.success()) << nlp::to_string(r.result.status) << " " << r.result.message;
    // Hermite-Simpson is exact for this piecewise-quadratic trajectory up to the solver
    // tolerance; the trapezoidal rule carries an O(h^2) error in T.
    const double tol = c.grid.scheme == CollocationScheme::HermiteSimpson ? 1e-6 : 1e-3;
    EXPECT_NEAR(r.duration, 2.0, 2.0 * tol);
    EXPECT_NEAR(r.switch_time, 1.0, 2.0 * tol);
    EXPECT_EQ(r.u_first, 1);
    EXPECT_LT(r.result.max_violation, 1e-6);
  }
}

TEST(MinTimeCollocation, SlsqpAgreesWithIpopt) {
  const CollocationGrid grid{31, CollocationScheme::HermiteSimpson};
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
  auto s = spec_2d(CollocationScheme::Trapezoidal);
  s.initial_state = Eigen::Vector2d(0, 0);
  try {
    problems::min_time_problem<dynamics::DoubleIntegrator2D>(s);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("initial_state has 2 entries"), std::string::npos);
  }
}
