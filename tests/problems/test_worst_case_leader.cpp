// The worst-case leader found by NLP (global DIRECT + BOBYQA polish over piecewise-constant
// leader inputs, the closed-loop law simulated exactly) against the closed-form worst case:
// half of the min-max check (the other half, the follower's open-loop minimum time
// against the worst-case input, is in test_follower_min_time.cpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "mast/problems/consensus_tracking/exact_tree_simulation.hpp"
#include "mast/problems/consensus_tracking/worst_case_leader.hpp"
#include "tests/support/property_cases.hpp"

namespace mp = mast::problems;
namespace ms = mast::solvers;

namespace {

// A link satisfying (5.8) for a random radius r: |z0| < r and zdot0^2 < 2 b (r - |z0|).
struct RandomLink {
  mp::PursuitTree tree;
  std::vector<mp::AxisState> states;
  double r = 0;
};

RandomLink random_link(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u01(0, 1);
  RandomLink out;
  const double beta0 = 0.05 + 0.95 * u01(rng), beta = beta0 + 0.05 + 2 * u01(rng);
  out.r = 0.5 + 4.5 * u01(rng);
  const double z = (2 * u01(rng) - 1) * 0.95 * out.r;
  const double zdot = (2 * u01(rng) - 1) * 0.98 * std::sqrt(2 * (beta - beta0) * (out.r - std::abs(z)));
  out.tree = {0, {-1, 0}, {beta0, beta}};
  out.states = {{0, 2 * u01(rng) - 1}, {z, zdot}};
  out.states[1].velocity += out.states[0].velocity;
  return out;
}

}  // namespace

TEST(WorstCaseLeader, NoLeaderInputDelaysCaptureBeyondTheClosedFormAndTheSearchAttainsIt) {
  std::mt19937_64 rng(21);
  const int cases = mast::testing::property_cases("MAST_WORST_CASE_LINKS", 300);
  double worst_excess = -1, worst_shortfall = 0;
  long evaluations = 0;
  for (int c = 0; c < cases; ++c) {
    const auto link = random_link(rng);
    const auto z = mp::link_difference(link.tree, link.states, 1);
    ASSERT_TRUE(ms::check_pursuit_existence(mp::tree_link(link.tree, 1), z.position, z.velocity, link.r).holds());
    const double closed = ms::worst_case_capture(mp::tree_link(link.tree, 1), z.position, z.velocity).duration;
    mp::WorstCaseLeaderSpec spec;
    spec.target_follower = 1;
    spec.seed = 100 + c;
    const auto found = mp::worst_case_leader(link.tree, link.states, spec);
    evaluations += found.evaluations;
    const double rel = (found.worst_time - closed) / std::max(closed, 1e-9);
    EXPECT_LE(rel, 1e-3) << "case " << c << ": the NLP found a leader input beating the closed form";
    EXPECT_GE(rel, -1e-3) << "case " << c << ": the search fell short of the closed-form worst case "
                          << found.worst_time << " vs " << closed;
    worst_excess = std::max(worst_excess, rel);
    worst_shortfall = std::min(worst_shortfall, rel);
    // Along the worst case found, the link stays within range (communication preserved).
    const auto run = mp::simulate_tree_exact(link.tree, link.states, found.input);
    EXPECT_LT(run.links[0].max_abs_separation, link.r) << "case " << c;
  }
  std::printf("[ worst-case leader ] %d links: (found - closed form) / closed form in [%.2e, %.2e], "
              "%.0f simulations per link\n",
              cases, worst_shortfall, worst_excess, static_cast<double>(evaluations) / cases);
}

// Trees: the search over leader inputs for the consensus time never beats T_bar; where the
// critical link is certified it reaches T_bar, elsewhere it brackets T* between the certified
// lower bound and T_bar, and the gap is reported.
TEST(WorstCaseLeader, TreeSearchStaysWithinTheBracket) {
  std::mt19937_64 rng(22);
  std::uniform_real_distribution<double> u01(0, 1);
  const int cases = mast::testing::property_cases("MAST_WORST_CASE_TREES", 20);
  int exact = 0;
  double largest_gap = 0;
  for (int c = 0; c < cases; ++c) {
    const int n = std::uniform_int_distribution<int>(2, 50)(rng);
    mp::PursuitTree tree{0, std::vector<int>(n, -1), std::vector<double>(n, 0)};
    std::vector<mp::AxisState> states(n);
    tree.accel_bound[0] = 0.2 + 0.8 * u01(rng);
    for (int i = 1; i < n; ++i) {
      const int p = std::uniform_int_distribution<int>(0, i - 1)(rng);
      tree.parent[i] = p;
      tree.accel_bound[i] = tree.accel_bound[p] + 0.1 + 0.9 * u01(rng);
      const double b = tree.accel_bound[i] - tree.accel_bound[p], r = 3;
      const double z = (2 * u01(rng) - 1) * 0.9 * r;
      const double zdot = (2 * u01(rng) - 1) * 0.95 * std::sqrt(2 * b * (r - std::abs(z)));
      states[i] = {states[p].position + z, states[p].velocity + zdot};
    }
    const auto bound = mp::tree_time_bound(tree, states);
    mp::WorstCaseLeaderSpec spec;
    spec.seed = 200 + c;
    spec.global_evaluations = 1500;
    spec.local_evaluations = 800;
    spec.random_starts = 2;
    const auto found = mp::worst_case_leader(tree, states, spec);
    EXPECT_LE(found.worst_time, bound.upper_bound * (1 + 1e-9) + 1e-12) << "case " << c;
    if (bound.exact()) {
      ++exact;
      EXPECT_GE(found.worst_time, bound.upper_bound * (1 - 1e-3)) << "case " << c;
    } else {
      EXPECT_GE(found.worst_time, bound.certified_lower_bound * (1 - 1e-3)) << "case " << c;
      largest_gap = std::max(largest_gap, 1 - found.worst_time / bound.upper_bound);
    }
  }
  std::printf("[ worst-case leader, trees ] %d trees, %d with certified critical link; largest "
              "relative gap T_bar - found elsewhere: %.3f\n", cases, exact, largest_gap);
}

// docs/min_max_consensus_tracking.md, "T_bar is not always attained": a chain 0 -> 1 -> 2 at
// rest where agent 1 first moves the other way from agent 2. While agent 1 is on its bang arc
// it plays -beta_1, which helps agent 2 (relative acceleration beta_2 + beta_1 instead of
// beta_2 - beta_1), so no leader input can give link 2 its worst case T_2 = T_bar. The search
// stays clearly below T_bar and above the certified lower bound T_1.
TEST(WorstCaseLeader, DeepLinkWhoseParentStartsTheOtherWayIsNotForcedToTheBound) {
  const mp::PursuitTree tree{0, {-1, 0, 1}, {0.5, 1.0, 2.0}};
  const std::vector<mp::AxisState> states{{0, 0}, {1, 0}, {-2, 0}};  // z_1 = +1 m, z_2 = -3 m
  const auto bound = mp::tree_time_bound(tree, states);
  ASSERT_EQ(bound.critical_follower, 2);
  EXPECT_NEAR(bound.upper_bound, 2 * std::sqrt(3.0), 1e-12);       // link 2, b = 1
  EXPECT_NEAR(bound.certified_lower_bound, 2 * std::sqrt(2.0), 1e-12);  // link 1, b = 0.5
  EXPECT_FALSE(bound.exact());
  mp::WorstCaseLeaderSpec spec;
  spec.global_evaluations = 4000;
  spec.local_evaluations = 2000;
  spec.random_starts = 6;
  const auto found = mp::worst_case_leader(tree, states, spec);
  std::printf("[ chain example ] T_bar = %.4f s, certified lower bound = %.4f s, worst found = %.4f s\n",
              bound.upper_bound, bound.certified_lower_bound, found.worst_time);
  EXPECT_LT(found.worst_time, bound.upper_bound * 0.99);
  EXPECT_GE(found.worst_time, bound.certified_lower_bound * (1 - 1e-9));
}
