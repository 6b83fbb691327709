// Pursuit trees: validation errors that name the agents, the time bound T_bar = max_i T_i and
// its certificate, the exact event-driven simulation of the law (5.5)-(5.6) against the closed
// form and against a fine fixed-step simulation, and communication preservation (5.8).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "mast/dynamics/double_integrator.hpp"
#include "mast/problems/consensus_tracking/exact_tree_simulation.hpp"
#include "mast/problems/consensus_tracking/pursuit_tree.hpp"
#include "mast/solvers/closed_form/min_max_pursuit.hpp"
#include "tests/support/error_of.hpp"
#include "tests/support/property_cases.hpp"

namespace mp = mast::problems;
namespace ms = mast::solvers;
namespace md = mast::dynamics;
using mast::dynamics::PiecewiseConstantInput;

namespace {

using mast::testing::error_of;

mp::PursuitTree pair_tree(double beta_follower, double beta_leader) {
  return {0, {-1, 0}, {beta_leader, beta_follower}};
}

// A random tree on n agents: parent of i uniform among 0..i-1, bounds growing down the tree,
// each follower within r of its parent with a velocity that satisfies (5.8).
struct RandomTree {
  mp::PursuitTree tree;
  std::vector<mp::AxisState> states;
};

RandomTree random_tree(std::mt19937_64& rng, int n, double r = 3.0) {
  std::uniform_real_distribution<double> u01(0, 1);
  RandomTree out;
  out.tree.leader = 0;
  out.tree.parent.assign(n, -1);
  out.tree.accel_bound.assign(n, 0);
  out.states.assign(n, {});
  out.tree.accel_bound[0] = 0.2 + 0.8 * u01(rng);
  out.states[0] = {0, 2 * u01(rng) - 1};
  for (int i = 1; i < n; ++i) {
    const int p = std::uniform_int_distribution<int>(0, i - 1)(rng);
    out.tree.parent[i] = p;
    out.tree.accel_bound[i] = out.tree.accel_bound[p] + 0.1 + 0.9 * u01(rng);
    const double b = out.tree.accel_bound[i] - out.tree.accel_bound[p];
    const double z = (2 * u01(rng) - 1) * 0.9 * r;
    const double vmax = std::sqrt(2 * b * (r - std::abs(z))) * 0.95;  // (5.8) with margin
    const double zdot = (2 * u01(rng) - 1) * vmax;
    out.states[i] = {out.states[p].position + z, out.states[p].velocity + zdot};
  }
  return out;
}

PiecewiseConstantInput random_bang_bang(std::mt19937_64& rng, double beta0, double horizon) {
  std::uniform_real_distribution<double> u01(0, 1);
  PiecewiseConstantInput in;
  const int switches = std::uniform_int_distribution<int>(0, 6)(rng);
  for (int k = 0; k < switches; ++k) in.switch_times.push_back(horizon * u01(rng));
  std::sort(in.switch_times.begin(), in.switch_times.end());
  in.switch_times.erase(std::unique(in.switch_times.begin(), in.switch_times.end()),
                        in.switch_times.end());
  for (std::size_t k = 0; k <= in.switch_times.size(); ++k)
    in.values.push_back(u01(rng) < 0.5 ? -beta0 : beta0);
  return in;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Bad input names the agents.

TEST(PursuitTreeValidation, NotRootedAtTheLeader) {
  mp::PursuitTree t{0, {1, 0, 0}, {0.2, 0.5, 0.6}};  // the leader has a parent
  EXPECT_NE(error_of([&] { mp::validate_pursuit_tree(t); }).find("not rooted at the leader: leader agent 0 has parent agent 1"),
            std::string::npos);
  mp::PursuitTree cycle{0, {-1, 2, 1, 0}, {0.2, 0.5, 0.6, 0.7}};  // 1 <-> 2 never reach 0
  const std::string m = error_of([&] { mp::validate_pursuit_tree(cycle); });
  EXPECT_NE(m.find("1"), std::string::npos) << m;
  EXPECT_NE(m.find("2"), std::string::npos) << m;
  EXPECT_NE(m, "<no exception>");
}

TEST(PursuitTreeValidation, FollowerBoundNotAboveParent) {
  mp::PursuitTree t{0, {-1, 0, 1}, {0.2, 0.5, 0.5}};
  const std::string m = error_of([&] { mp::validate_pursuit_tree(t); });
  EXPECT_NE(m.find("follower agent 2"), std::string::npos) << m;
  EXPECT_NE(m.find("parent agent 1"), std::string::npos) << m;
  EXPECT_NE(m.find("beta_i > beta_p"), std::string::npos) << m;
}

TEST(PursuitTreeValidation, ParentOutsideRange) {
  mp::PursuitTree t{0, {-1, 0, 1}, {0.2, 0.5, 0.7}};
  std::vector<mp::AxisState> s{{0, 0}, {2, 0}, {7.5, 0}};
  const std::string m = error_of([&] { mp::validate_pursuit_tree(t, s, 5.0); });
  EXPECT_NE(m.find("parent agent 1 of agent 2 is outside communication range"), std::string::npos) << m;
  EXPECT_NE(m.find("5.5"), std::string::npos) << m;
  EXPECT_NO_THROW(mp::validate_pursuit_tree(t, s, 5.5));
}

TEST(PursuitTreeValidation, LeaderInputAboveItsBound) {
  const auto t = pair_tree(1.0, 0.3);
  std::vector<mp::AxisState> s{{0, 0}, {1, 0}};
  const std::string m = error_of([&] { mp::simulate_tree_exact(t, s, PiecewiseConstantInput::constant(0.4)); });
  EXPECT_NE(m.find("leader input of agent 0"), std::string::npos) << m;
  EXPECT_NE(m.find("exceeds the bound"), std::string::npos) << m;
}

// ---------------------------------------------------------------------------------------------
// One link: the exact simulation against the closed form.

TEST(ExactTreeSimulation, StationaryLeaderWithZeroBoundIsTheTimeOptimalTransfer) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-3, 3), a(0.2, 2);
  for (int c = 0; c < mast::testing::property_cases(); ++c) {
    const double beta = a(rng), z = u(rng), zdot = u(rng);
    const auto t = pair_tree(beta, 0.0);
    const auto run = mp::simulate_tree_exact(t, {{0, 0}, {z, zdot}}, PiecewiseConstantInput::constant(0));
    ASSERT_TRUE(run.all_captured);
    const auto p = ms::time_optimal_transfer(z, zdot, 0, 0, beta);
    EXPECT_NEAR(run.consensus_time, p.duration, 1e-9 * std::max(1.0, p.duration)) << z << " " << zdot;
    EXPECT_NEAR(run.links[0].curve_time, p.switch_time, 1e-9 * std::max(1.0, p.duration));
  }
}

TEST(ExactTreeSimulation, ForcingInputAttainsTheWorstCaseAndRandomInputsNeverExceedIt) {
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u(-3, 3), u01(0, 1);
  for (int c = 0; c < mast::testing::property_cases(); ++c) {
    const double beta0 = 0.1 + u01(rng), beta = beta0 + 0.05 + 1.5 * u01(rng);
    const auto t = pair_tree(beta, beta0);
    const std::vector<mp::AxisState> s{{u(rng), u(rng)}, {u(rng), u(rng)}};
    const auto bound = mp::tree_time_bound(t, s);
    ASSERT_TRUE(bound.exact());  // a child of the leader is always certified
    const auto forced = mp::simulate_tree_exact(t, s, mp::forcing_leader_input(t, bound, 1));
    ASSERT_TRUE(forced.all_captured);
    EXPECT_NEAR(forced.consensus_time, bound.upper_bound, 1e-9 * std::max(1.0, bound.upper_bound));
    for (int k = 0; k < 5; ++k) {
      const auto run = mp::simulate_tree_exact(t, s, random_bang_bang(rng, beta0, 2 * bound.upper_bound));
      ASSERT_TRUE(run.all_captured);
      EXPECT_LE(run.consensus_time, bound.upper_bound * (1 + 1e-12) + 1e-12);
    }
  }
}

// The sliding-mode (equivalent input) treatment, checked against a fixed-step simulation of the
// discontinuous law itself (10 us step, every agent sampling every step): positions agree to
// O(step) at 0.1 s samples. One hand-made chain and random small trees with random leaders.
namespace {

double fixed_step_difference(const mp::PursuitTree& t, const std::vector<mp::AxisState>& s,
                             const PiecewiseConstantInput& leader, double duration) {
  mp::ExactTreeOptions opt;
  for (int k = 0; k <= static_cast<int>(duration * 10); ++k) opt.sample_times.push_back(0.1 * k);
  const auto exact = mp::simulate_tree_exact(t, s, leader, opt);
  EXPECT_EQ(exact.samples.size(), opt.sample_times.size());
  const double h = 1e-5;
  const long steps_per_sample = 10000;
  std::vector<mp::AxisState> x = s;
  std::vector<double> u(t.size());
  double worst = 0;
  for (std::size_t k = 0; k < exact.samples.size(); ++k) {
    for (int i = 0; i < t.size(); ++i)
      worst = std::max(worst, std::abs(x[i].position - exact.samples[k].states[i].position));
    for (long step = 0; step < steps_per_sample; ++step) {
      const double time = (static_cast<long>(k) * steps_per_sample + step) * h;
      for (int i = 0; i < t.size(); ++i) {
        if (i == t.leader) {
          u[i] = leader.at(time);
          continue;
        }
        const auto d = mp::link_difference(t, x, i);
        u[i] = ms::pursuit_acceleration(mp::tree_link(t, i), d.position, d.velocity);
      }
      for (int i = 0; i < t.size(); ++i) {
        const auto m = md::exact_step(x[i].position, x[i].velocity, u[i], h);
        x[i].position = m.position;
        x[i].velocity = m.velocity;
      }
    }
  }
  return worst;
}

}  // namespace

TEST(ExactTreeSimulation, AgreesWithAFineFixedStepSimulationOfTheChatteringLaw) {
  const auto t = mp::PursuitTree{0, {-1, 0, 1}, {0.4, 1.0, 1.5}};
  const std::vector<mp::AxisState> s{{0, 0.3}, {2.0, -0.5}, {0.5, 1.0}};
  EXPECT_LT(fixed_step_difference(t, s, {{1.0, 2.5}, {0.4, -0.4, 0.1}}, 8.0), 1e-3);
  std::mt19937_64 rng(15);
  double worst = 0;
  for (int c = 0; c < 8; ++c) {
    const auto rt = random_tree(rng, std::uniform_int_distribution<int>(2, 5)(rng));
    const auto bound = mp::tree_time_bound(rt.tree, rt.states);
    const auto leader = random_bang_bang(rng, rt.tree.accel_bound[0], bound.upper_bound);
    const double d = fixed_step_difference(rt.tree, rt.states, leader, std::ceil(bound.upper_bound) + 1);
    EXPECT_LT(d, 1e-3) << "case " << c;
    worst = std::max(worst, d);
  }
  std::printf("[ fixed step ] worst position difference %.2e m\n", worst);
}

// ---------------------------------------------------------------------------------------------
// Communication preservation (5.8): with the worst-case leader the largest separation of a
// link moving away from its parent is |z0| + zdot0^2 / (2 b), which stays below r exactly when
// (5.8) holds; when it fails the same input breaks the link.

TEST(CommunicationPreservation, WorstCaseSeparationMatchesTheExistenceCondition) {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u01(0, 1);
  int broken = 0, kept = 0;
  for (int c = 0; c < mast::testing::property_cases(); ++c) {
    const double r = 1 + 4 * u01(rng), beta0 = 0.1 + 0.5 * u01(rng);
    const double z0 = r * 0.8 * u01(rng), zdot0 = 0.2 + 2 * u01(rng);  // moving away
    const double beta = beta0 + 0.05 + 1.5 * u01(rng);
    const auto t = pair_tree(beta, beta0);
    const std::vector<mp::AxisState> s{{0, 0}, {z0, zdot0}};
    const auto check = ms::check_pursuit_existence(mp::tree_link(t, 1), z0, zdot0, r);
    const auto bound = mp::tree_time_bound(t, s);
    const auto run = mp::simulate_tree_exact(t, s, mp::forcing_leader_input(t, bound, 1));
    const double predicted = z0 + zdot0 * zdot0 / (2 * (beta - beta0));
    EXPECT_NEAR(run.links[0].max_abs_separation, predicted, 1e-9 * predicted);
    if (check.holds()) {
      EXPECT_LT(run.links[0].max_abs_separation, r);
      ++kept;
    } else {
      EXPECT_GT(run.links[0].max_abs_separation, r) << "the worst case must break the link";
      EXPECT_GT(check.min_accel_bound_follower, beta);
      // The smallest admissible bound (just above the infimum) keeps the link.
      const double fixed = check.min_accel_bound_follower * (1 + 1e-6);
      const auto t2 = pair_tree(fixed, beta0);
      const auto run2 = mp::simulate_tree_exact(t2, s, mp::forcing_leader_input(t2, mp::tree_time_bound(t2, s), 1));
      EXPECT_LE(run2.links[0].max_abs_separation, r);
      EXPECT_NE(check.message.find("follower 1"), std::string::npos) << check.message;
      ++broken;
    }
  }
  EXPECT_GT(broken, 0);
  EXPECT_GT(kept, 0);
}

// ---------------------------------------------------------------------------------------------
// Trees: T_bar is never exceeded; certified links are forced exactly.

TEST(TreeTimeBound, NeverExceededAndCertifiedLinksAreForcedExactly) {
  std::mt19937_64 rng(14);
  int exact_trees = 0, trees = mast::testing::property_cases(200);
  for (int c = 0; c < trees; ++c) {
    const int n = std::uniform_int_distribution<int>(2, 50)(rng);
    const auto rt = random_tree(rng, n);
    const auto bound = mp::tree_time_bound(rt.tree, rt.states);
    ASSERT_EQ(static_cast<int>(bound.links.size()), n - 1);
    const double beta0 = rt.tree.accel_bound[0];
    for (int k = 0; k < 3; ++k) {
      const auto run = mp::simulate_tree_exact(rt.tree, rt.states,
                                               random_bang_bang(rng, beta0, 2 * bound.upper_bound));
      ASSERT_TRUE(run.all_captured) << run.message;
      EXPECT_LE(run.consensus_time, bound.upper_bound * (1 + 1e-12) + 1e-12);
    }
    for (const auto& link : bound.links) {
      if (!link.certified) continue;
      const auto run = mp::simulate_tree_exact(rt.tree, rt.states,
                                               mp::forcing_leader_input(rt.tree, bound, link.follower));
      ASSERT_TRUE(run.all_captured);
      EXPECT_LE(run.consensus_time, bound.upper_bound * (1 + 1e-12) + 1e-12);
      for (const auto& out : run.links) {
        if (out.follower != link.follower) continue;
        EXPECT_NEAR(out.capture_time, link.worst_case_time, 1e-9 * std::max(1.0, link.worst_case_time))
            << "tree case " << c << " follower " << link.follower;
      }
    }
    if (bound.exact()) {
      ++exact_trees;
      const auto run = mp::simulate_tree_exact(
          rt.tree, rt.states, mp::forcing_leader_input(rt.tree, bound, bound.critical_follower));
      EXPECT_NEAR(run.consensus_time, bound.upper_bound, 1e-3 * bound.upper_bound);
    }
  }
  EXPECT_GT(exact_trees, 0);
  std::printf("[ trees ] %d of %d random trees have a certified critical link (T* = T_bar)\n",
              exact_trees, trees);
}
