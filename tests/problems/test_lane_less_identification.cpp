// The identification simulator against the lane-less simulation, its exact derivatives against
// finite differences, and parameter recovery from noise-free data.
#include <gtest/gtest.h>

#include <cmath>
#include <utility>

#include "mast/dynamics/traffic/lane_less_simulation.hpp"
#include "mast/dynamics/traffic/random_traffic.hpp"
#include "mast/fitting/traffic/fit_lane_less.hpp"
#include "mast/fitting/traffic/synthetic_traffic.hpp"
#include "mast/problems/traffic/lane_less_identification.hpp"
#include "mast/solvers/least_squares/jacobian_check.hpp"
#include "tests/support/s3_scene.hpp"

namespace {

namespace tr = mast::dynamics::traffic;
using mast::problems::TrafficParameter;

using mast::testing::s3_options;
using mast::testing::s3_scene;

TEST(LaneLessIdentification, ReproducesTheSimulationWithItsGraphs) {
  mast::fitting::SyntheticOptions no_noise;
  no_noise.noise_x = no_noise.noise_y = 0;
  const auto syn = mast::fitting::synthetic_case(s3_scene(), {}, s3_options(), no_noise, "s3");
  ASSERT_EQ(syn.c.steps(), 150);
  const auto& g = s3_options().gains;
  const auto sim = mast::problems::simulate_identification_case<double>(
      syn.c, g, 1.0, mast::problems::observed_initial_state(syn.c));
  EXPECT_LT((sim.x - syn.true_x).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((sim.y - syn.true_y).cwiseAbs().maxCoeff(), 1e-9);
  // The graphs switch in this window (the overtaking of case S3).
  int changes = 0;
  for (int k = 1; k < syn.c.steps(); ++k)
    for (int id : syn.c.modelled)
      changes += syn.c.graphs[static_cast<std::size_t>(k)].same_neighbours(syn.c.graphs[static_cast<std::size_t>(k - 1)], id) ? 0 : 1;
  EXPECT_GT(changes, 0);
  // A different exponent changes the trajectory (the weights depend on it).
  const auto other = mast::problems::simulate_identification_case<double>(
      syn.c, g, 2.0, mast::problems::observed_initial_state(syn.c));
  EXPECT_GT((other.x - syn.true_x).cwiseAbs().maxCoeff(), 1e-3);
}

mast::problems::IdentificationSetup all_parameters(bool initial_state) {
  mast::problems::IdentificationSetup s;
  s.free = {TrafficParameter::k_x, TrafficParameter::b_x, TrafficParameter::k_y, TrafficParameter::b_y,
            TrafficParameter::g_y, TrafficParameter::k_tilde, TrafficParameter::m,
            TrafficParameter::weight_exponent};
  s.fixed.gains = s3_options().gains;
  s.fit_initial_state = initial_state;
  return s;
}

TEST(LaneLessIdentification, ExactGradientMatchesFiniteDifferences) {
  mast::fitting::SyntheticOptions noise;
  // Lateral speeds away from 0, where the |v_x| of the coupled model (7.5) has its kink.
  tr::TrafficScene scene = s3_scene();
  for (std::size_t i = 0; i < scene.vehicles.size(); ++i) scene.vehicles[i].vx = 0.05 * (static_cast<double>(i) + 1);
  const auto syn = mast::fitting::synthetic_case(scene, {}, s3_options(), noise, "s3");
  for (bool initial_state : {false, true}) {
    auto setup = all_parameters(initial_state);
    setup.fixed.gains.k_y = 0.7, setup.fixed.gains.b_x = 0.9, setup.fixed.weight_exponent = 1.4;
    const auto p = mast::problems::lane_less_identification_problem({syn.c}, setup);
    mast::solvers::DerivativeCheckOptions o;
    o.relative_tolerance = 1e-5;
    o.absolute_tolerance = 1e-6;
    const auto report = mast::solvers::check_jacobians(p.problem, p.problem.initial_point(), o);
    EXPECT_TRUE(report.ok()) << report.to_string();
    EXPECT_GT(report.entries_checked, 7);
  }
}

// Three windows with fitted initial states: 8 + 3 x 20 = 68 unknowns, beyond the stack-sized
// derivative vectors (heap AutoDiff path); and 9 (one window, all parameters but one, no
// states) beyond the small ones.
TEST(LaneLessIdentification, GradientMatchesFiniteDifferencesOnEveryDerivativePath) {
  mast::fitting::SyntheticOptions noise;
  tr::TrafficScene scene = s3_scene();
  for (std::size_t i = 0; i < scene.vehicles.size(); ++i) scene.vehicles[i].vx = 0.05 * (static_cast<double>(i) + 1);
  auto options = s3_options();
  options.duration = 3;
  std::vector<mast::problems::IdentificationCase> cases;
  for (int k = 0; k < 3; ++k) {
    noise.seed = static_cast<std::uint64_t>(k + 1);
    cases.push_back(mast::fitting::synthetic_case(scene, {}, options, noise, "s3").c);
  }
  for (const auto& [n_cases, states] : {std::pair{3, true}, std::pair{1, false}}) {
    auto setup = all_parameters(states);
    setup.free.push_back(TrafficParameter::v_y0);
    const std::vector<mast::problems::IdentificationCase> used(cases.begin(), cases.begin() + n_cases);
    const auto p = mast::problems::lane_less_identification_problem(used, setup);
    EXPECT_EQ(p.problem.num_parameters(), states ? 9 + 3 * 20 : 9);
    mast::solvers::DerivativeCheckOptions o;
    o.absolute_tolerance = 1e-6;
    const auto report = mast::solvers::check_jacobians(p.problem, p.problem.initial_point(), o);
    EXPECT_TRUE(report.ok()) << report.to_string();
  }
}

TEST(LaneLessIdentification, RecoversTheParametersFromNoiseFreeData) {
  mast::fitting::SyntheticOptions no_noise;
  no_noise.noise_x = no_noise.noise_y = 0;
  const auto syn = mast::fitting::synthetic_case(s3_scene(), {}, s3_options(), no_noise, "s3");
  auto setup = all_parameters(false);
  setup.fixed.gains.k_y = 0.8, setup.fixed.gains.b_y = 0.6, setup.fixed.gains.g_y = 8;
  setup.fixed.gains.k_x = 0.3, setup.fixed.gains.b_x = 2.0, setup.fixed.gains.k_tilde = 0.1;
  setup.fixed.gains.m = 0.5, setup.fixed.weight_exponent = 1.5;
  mast::fitting::LaneLessFitOptions fo;
  fo.solver_options.function_tolerance = 1e-14;
  fo.solver_options.parameter_tolerance = 1e-14;
  const auto e = mast::fitting::fit_lane_less({syn.c}, setup, fo);
  ASSERT_TRUE(e.success()) << e.solve.message << " " << e.solve.solver_message;
  const auto truth = s3_options().gains;
  EXPECT_NEAR(e.values.gains.k_y, truth.k_y, 1e-4);
  EXPECT_NEAR(e.values.gains.b_y, truth.b_y, 1e-4);
  EXPECT_NEAR(e.values.gains.g_y, truth.g_y, 1e-3);
  EXPECT_NEAR(e.values.gains.k_tilde, truth.k_tilde, 1e-4);
  EXPECT_NEAR(e.values.gains.k_x, truth.k_x, 1e-4);
  EXPECT_NEAR(e.values.gains.b_x, truth.b_x, 1e-4);
  EXPECT_NEAR(e.values.gains.m, truth.m, 1e-4);
  EXPECT_NEAR(e.values.weight_exponent, 1.0, 1e-4);
}

}  // namespace
