// Sampled min-max consensus tracking with the PID hand-off
// (problems/consensus_tracking/sampled_tree_simulation.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "mast/problems/consensus_tracking/sampled_tree_simulation.hpp"
#include "mast/solvers/closed_form/min_max_pursuit.hpp"
#include "mast/solvers/closed_form/time_optimal_transfer.hpp"

namespace mp = mast::problems;
namespace ms = mast::solvers;
using mast::dynamics::PiecewiseConstantInput;

namespace {

constexpr double kFollowerBound = 0.9625;  // 7 degrees at 0.1375 m/s^2 per degree (errata 12, docs/errata.md)

mp::SampledTreeSetup pair(double beta0, double z0, double zdot0, PiecewiseConstantInput u0) {
  mp::SampledTreeSetup s;
  s.tree = {0, {-1, 0}, {beta0, kFollowerBound}};
  s.initial = {{0, 0}, {z0, zdot0}};
  s.offset = {0, 0};
  s.leader_input = std::move(u0);
  return s;
}

// Capture = first sample inside a box of 10 T_s (m and m/s) around e = 0: the box shrinks with
// T_s, so the capture time must approach the exact time T at which the closed loop reaches 0.
std::vector<double> capture_errors(const mp::SampledTreeSetup& setup, double exact) {
  std::vector<double> errors;
  for (double ts : {0.01, 0.004, 0.002, 0.001, 0.0004, 0.0002, 0.0001}) {
    mp::SampledTreeOptions o;
    o.sample_period = ts;
    o.duration = exact + 2;
    o.handoff = false;
    o.record_every = 0;
    o.consensus_position_tolerance = 10 * ts;
    o.consensus_velocity_tolerance = 10 * ts;
    const auto r = mp::simulate_sampled_tree(setup, o);
    EXPECT_TRUE(r.agents[1].captured()) << "T_s = " << ts;
    const double err = std::abs(r.agents[1].capture_time - exact);
    EXPECT_LE(err, 15 * ts) << "T_s = " << ts;
    errors.push_back(err);
  }
  return errors;
}

void expect_shrinking(const std::vector<double>& errors) {
  for (std::size_t k = 1; k < errors.size(); ++k)
    EXPECT_LT(errors[k], errors[k - 1]) << "step " << k;
  EXPECT_LT(errors.back(), 0.02 * errors.front());
}

}  // namespace

TEST(SampledTree, StationaryLeaderCaptureApproachesTimeOptimalTransfer) {
  // beta_0 = 0: the law (5.5)-(5.6) is the time-optimal law of bound beta_i.
  const double z0 = 2.3, zdot0 = 0.3;
  const double exact = ms::time_optimal_transfer(z0, zdot0, 0, 0, kFollowerBound).duration;
  const auto errors = capture_errors(pair(0.0, z0, zdot0, PiecewiseConstantInput::constant(0)), exact);
  expect_shrinking(errors);
}

TEST(SampledTree, WorstCaseLeaderCaptureApproachesWorstCaseCapture) {
  const double beta0 = 0.1375, z0 = 2.3, zdot0 = 0.3;
  const ms::PursuitLink link{1, 0, kFollowerBound, beta0};
  const auto worst = ms::worst_case_capture(link, z0, zdot0);
  ASSERT_GT(worst.first_arc, 0);
  // The adversary moves the same way as the follower's input: sigma beta_0 on the first arc,
  // -sigma beta_0 on the second, then it stops.
  const double sigma = worst.first_sign;
  const PiecewiseConstantInput u0{{worst.first_arc, worst.duration},
                                  {sigma * beta0, -sigma * beta0, 0.0}};
  const auto errors = capture_errors(pair(beta0, z0, zdot0, u0), worst.duration);
  expect_shrinking(errors);
  // A leader that does nothing is captured sooner (relative bound beta_i, not beta_i - beta_0).
  mp::SampledTreeOptions o;
  o.sample_period = 0.001;
  o.duration = worst.duration + 2;
  o.handoff = false;
  o.consensus_position_tolerance = o.consensus_velocity_tolerance = 0.01;
  const auto idle = mp::simulate_sampled_tree(pair(beta0, z0, zdot0, PiecewiseConstantInput::constant(0)), o);
  EXPECT_LT(idle.agents[1].capture_time, worst.duration);
}

TEST(SampledTree, NeverLeavesRangeWhenExistenceHoldsWithMargin) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(0, 1);
  const double r = 3.0;
  int runs = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 2 + trial % 7;
    mp::SampledTreeSetup s;
    s.tree.leader = 0;
    s.tree.parent.assign(n, -1);
    s.tree.accel_bound.assign(n, 0);
    s.initial.assign(n, {});
    s.offset.assign(n, 0);
    s.tree.accel_bound[0] = 0.05 + 0.2 * unit(rng);
    s.initial[0] = {0, 0.5 * (unit(rng) - 0.5)};
    for (int i = 1; i < n; ++i) {
      const int p = static_cast<int>(unit(rng) * i);
      s.tree.parent[i] = p;
      const double z = (2 * unit(rng) - 1) * 0.8 * r, zdot = 2 * (unit(rng) - 0.5);
      s.initial[i] = {s.initial[p].position + z, s.initial[p].velocity + zdot};
      // (5.8) with a margin of 0.2 m/s^2 over its infimum.
      s.tree.accel_bound[i] = s.tree.accel_bound[p] + zdot * zdot / (2 * (r - std::abs(z))) + 0.2;
      const auto check = ms::check_pursuit_existence(mp::tree_link(s.tree, i), z, zdot, r);
      ASSERT_TRUE(check.holds()) << check.message;
    }
    // A random leader input within beta_0, switching every 0.3-1.3 s.
    double t = 0;
    s.leader_input.values.push_back(s.tree.accel_bound[0] * (2 * unit(rng) - 1));
    while ((t += 0.3 + unit(rng)) < 12) {
      s.leader_input.switch_times.push_back(t);
      s.leader_input.values.push_back(s.tree.accel_bound[0] * (unit(rng) < 0.5 ? -1 : 1));
    }
    for (bool handoff : {false, true}) {
      mp::SampledTreeOptions o;
      o.duration = 12;
      o.handoff = handoff;
      o.record_every = 0;
      o.communication_radius = r;
      const auto res = mp::simulate_sampled_tree(s, o);
      for (int i = 1; i < n; ++i)
        EXPECT_LE(res.agents[i].max_separation, r) << "trial " << trial << " agent " << i;
      ++runs;
    }
  }
  EXPECT_EQ(runs, 80);
}

TEST(SampledTree, OvershootGrowsWithDepthInAChain) {
  // A chain a_0 <- a_1 <- ... <- a_d behind a stationary leader, offsets 0.7 m; a_1 starts
  // e = 2.3 m from its formation point, every deeper link `gap` m from its own (gap 0: the
  // followers start in formation; then the link overshoot is 0 by definition, no approach
  // direction). Bounds 0.1375 m/s^2 per degree at 1 (leader), 7, 8, ... degrees (beta_i > beta_p).
  // Measured (100 Hz, hand-off 0.1 m): the deepest agent's formation overshoot grows with depth
  // for both starts, and its link overshoot too for gap = 0.5 m; the test asserts exactly that.
  for (double gap : {0.0, 0.5}) {
    std::vector<double> formation, link;
    for (int depth = 1; depth <= 6; ++depth) {
      const int n = depth + 1;
      mp::SampledTreeSetup s;
      s.tree.leader = 0;
      s.tree.parent.assign(n, -1);
      s.tree.accel_bound.assign(n, 0.1375);
      s.initial.assign(n, {});
      s.offset.assign(n, 0.7);
      for (int i = 1; i < n; ++i) {
        s.tree.parent[i] = i - 1;
        s.tree.accel_bound[i] = 0.1375 * (6 + i);
        s.initial[i] = {i == 1 ? 3.0 : s.initial[i - 1].position + 0.7 + gap, 0};
      }
      s.leader_input = PiecewiseConstantInput::constant(0);
      mp::SampledTreeOptions o;
      o.duration = 25;
      o.record_every = 0;
      const auto r = mp::simulate_sampled_tree(s, o);
      ASSERT_TRUE(r.all_handed_off) << "depth " << depth;
      ASSERT_TRUE(r.all_consensus) << "depth " << depth;
      formation.push_back(r.agents[depth].formation_overshoot);
      link.push_back(r.agents[depth].overshoot);
      // Shallower agents do not depend on the deeper ones.
      EXPECT_DOUBLE_EQ(r.agents[1].formation_overshoot, formation.front());
    }
    std::cout << "gap " << gap << " m: depth | formation overshoot (m) | link overshoot (m)\n";
    for (int d = 0; d < 6; ++d)
      std::cout << "  " << d + 1 << " | " << formation[d] << " | " << link[d] << "\n";
    for (int d = 1; d < 6; ++d) {
      EXPECT_GT(formation[d], formation[d - 1]) << "gap " << gap << " depth " << d + 1;
      if (gap > 0) {
        EXPECT_GT(link[d], link[d - 1]) << "gap " << gap << " depth " << d + 1;
      }
    }
    EXPECT_GT(formation[5], 10 * formation[0]);
  }
}

TEST(SampledTree, ExactPlantAcrossLeaderSwitchesInsideASample) {
  // The leader reverses inside a sample period; its state and path length must be exact.
  mp::SampledTreeSetup s = pair(0.5, 1.0, 0, PiecewiseConstantInput{{0.0137, 0.0519}, {0.5, -0.5, 0.2}});
  s.initial[0] = {0.0, -0.01};
  mp::SampledTreeOptions o;
  o.sample_period = 0.01;
  o.duration = 0.1;
  const auto r = mp::simulate_sampled_tree(s, o);
  double x = 0, v = -0.01, dist = 0;
  const double t[] = {0, 0.0137, 0.0519, 0.1}, u[] = {0.5, -0.5, 0.2};
  for (int k = 0; k < 3; ++k) {
    const double h = t[k + 1] - t[k];
    // Fine-grained path length (velocity is linear on each piece).
    for (int j = 0; j < 10000; ++j) dist += std::abs(v + u[k] * h * (j + 0.5) / 10000) * h / 10000;
    x += v * h + 0.5 * u[k] * h * h;
    v += u[k] * h;
  }
  EXPECT_NEAR(r.agents[0].final_position, x, 1e-15);
  EXPECT_NEAR(r.agents[0].final_velocity, v, 1e-15);
  EXPECT_NEAR(r.agents[0].distance, dist, 1e-9);
}

TEST(SampledTree, OutcomesDoNotDependOnAgentNumbering) {
  // The same tree with ids permuted: a star plus a chain, offsets and bounds per agent.
  const std::vector<int> parent = {-1, 0, 0, 1, 3, 2};
  const std::vector<double> bound = {0.1, 0.9, 0.95, 1.0, 1.1, 1.2};
  const std::vector<double> x0 = {0, 2.0, -1.5, 3.1, 4.4, -2.9}, offset = {0, 0.7, -0.7, 0.7, 0.7, -0.7};
  const PiecewiseConstantInput u0{{1.5}, {0.1, -0.05}};
  const std::vector<int> perm = {3, 0, 5, 1, 4, 2};  // new id of old agent i
  auto make = [&](bool permuted) {
    mp::SampledTreeSetup s;
    const int n = static_cast<int>(parent.size());
    s.tree.parent.assign(n, -1);
    s.tree.accel_bound.assign(n, 0);
    s.initial.assign(n, {});
    s.offset.assign(n, 0);
    for (int i = 0; i < n; ++i) {
      const int id = permuted ? perm[i] : i;
      s.tree.parent[id] = parent[i] < 0 ? -1 : (permuted ? perm[parent[i]] : parent[i]);
      s.tree.accel_bound[id] = bound[i];
      s.initial[id] = {x0[i], 0.1 * i};
      s.offset[id] = offset[i];
    }
    s.tree.leader = permuted ? perm[0] : 0;
    s.leader_input = u0;
    return s;
  };
  mp::SampledTreeOptions o;
  o.duration = 10;
  const auto a = mp::simulate_sampled_tree(make(false), o), b = mp::simulate_sampled_tree(make(true), o);
  for (int i = 0; i < 6; ++i) {
    const auto& p = a.agents[i];
    const auto& q = b.agents[perm[i]];
    EXPECT_EQ(p.final_position, q.final_position) << i;
    EXPECT_EQ(p.distance, q.distance) << i;
    EXPECT_EQ(p.depth, q.depth) << i;
    if (i > 0) {
      EXPECT_EQ(p.handoff_time, q.handoff_time) << i;
      EXPECT_EQ(p.consensus_time, q.consensus_time) << i;
      EXPECT_EQ(p.overshoot, q.overshoot) << i;
    }
  }
  EXPECT_TRUE(a.all_handed_off);
  EXPECT_TRUE(a.all_consensus);
}

TEST(SampledTree, SynchronousSamplingUsesParentStatesAtTheSample) {
  // After one step the child's input must be the law evaluated at the initial states, not at
  // the parent's new state.
  mp::SampledTreeSetup s;
  s.tree = {0, {-1, 0, 1}, {0.1, 0.9, 1.0}};
  s.initial = {{0, 0}, {1.0, 0}, {1.0 - 1e-5, 0}};
  s.offset = {0, 0, 0};
  s.leader_input = PiecewiseConstantInput::constant(0);
  mp::SampledTreeOptions o;
  o.sample_period = 0.01;
  o.duration = 0.01;
  o.handoff = false;
  const auto r = mp::simulate_sampled_tree(s, o);
  ASSERT_EQ(r.record.samples(), 2u);
  EXPECT_EQ(r.record.at(r.record.u, 0, 1), -0.9);  // e = 1 m, e' = 0: decelerate-first side
  // e = -1e-5 m against the parent at t_0 (accelerate towards it); against the parent's state
  // after its step e would be +3.5e-5 m and the sign the opposite.
  EXPECT_EQ(r.record.at(r.record.u, 0, 2), 1.0);
  EXPECT_DOUBLE_EQ(r.record.at(r.record.x, 1, 2), 1.0 - 1e-5 + 0.5 * 1.0 * 1e-4);
}

TEST(SampledTree, PiecewiseRunsAndRecordsMatchOneRun) {
  mp::SampledTreeSetup s = pair(0.1375, 2.3, 0, PiecewiseConstantInput{{0.7}, {0.1, 0}});
  s.offset[1] = 0.7;
  mp::SampledTreeOptions o;
  o.duration = 5;
  o.record_every = 7;
  mp::SampledTreeSimulation sim(s, o);
  sim.advance(123);
  sim.advance(1000);  // clipped to the 500 steps of the run
  EXPECT_EQ(sim.steps_done(), 500);
  const auto a = sim.result();
  const auto b = mp::simulate_sampled_tree(s, o);
  EXPECT_EQ(a.agents[1].final_position, b.agents[1].final_position);
  EXPECT_EQ(a.agents[1].handoff_time, b.agents[1].handoff_time);
  // Samples 0, 7, ..., 497 and the final one at 500.
  ASSERT_EQ(a.record.samples(), 500u / 7 + 2);
  EXPECT_DOUBLE_EQ(a.record.t.back(), 5.0);
  EXPECT_DOUBLE_EQ(a.record.at(a.record.e, 0, 1), 2.3 - 0.7);
  EXPECT_EQ(a.record.at(a.record.x, a.record.samples() - 1, 1), a.agents[1].final_position);
  sim.reset();
  sim.advance(500);
  EXPECT_EQ(sim.result().agents[1].distance, a.agents[1].distance);
  o.record_every = 0;
  EXPECT_EQ(mp::simulate_sampled_tree(s, o).record.samples(), 0u);
}

TEST(SampledTree, HandoffIsLatchedAndPidSettles) {
  mp::SampledTreeSetup s = pair(0.1375, 3.0, 0, PiecewiseConstantInput::constant(0));
  s.offset[1] = 0.7;
  mp::SampledTreeOptions o;
  o.duration = 12;
  const auto r = mp::simulate_sampled_tree(s, o);
  const auto& a = r.agents[1];
  ASSERT_TRUE(a.handed_off());
  ASSERT_TRUE(a.reached_consensus());
  // Hand-off near the time the continuous law reaches |e| = 0.1 m: full input beta_i until the
  // law's curve of b = beta_i - beta_0 (the leader stands still), then sliding along that curve
  // with the equivalent relative acceleration b.
  const double beta = kFollowerBound, b = kFollowerBound - 0.1375;
  const double t1 = std::sqrt(2 * 2.3 / (beta * (1 + beta / b))), v1 = beta * t1;
  EXPECT_NEAR(a.handoff_time, t1 + (v1 - std::sqrt(2 * b * 0.1)) / b, 0.05);
  EXPECT_GT(a.consensus_time, a.handoff_time);
  EXPECT_LT(std::abs(a.final_error), 1e-3);
  EXPECT_NEAR(a.distance, 2.3, 0.05);
  // The PID is critically damped and takes over in the direction the law was braking.
  EXPECT_LT(a.overshoot, 0.05);
}

TEST(SampledTree, ErrorsNameAgentsAndOptions) {
  auto message = [](auto&& f) {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  auto s = pair(0.1375, 2.3, 0, PiecewiseConstantInput::constant(0));
  s.tree.accel_bound[1] = 0.1;
  EXPECT_NE(message([&] { mp::simulate_sampled_tree(s); }).find("agent 1"), std::string::npos);
  s = pair(0.1375, 2.3, 0, PiecewiseConstantInput::constant(0.2));
  EXPECT_NE(message([&] { mp::simulate_sampled_tree(s); }).find("leader input of agent 0"),
            std::string::npos);
  s = pair(0.1375, 2.3, 0, PiecewiseConstantInput::constant(0));
  s.offset = {0};
  EXPECT_NE(message([&] { mp::simulate_sampled_tree(s); }).find("offsets"), std::string::npos);
  mp::SampledTreeOptions o;
  o.communication_radius = 2.0;
  EXPECT_NE(message([&] { mp::simulate_sampled_tree(pair(0.1, 2.3, 0, {}), o); }).find("agent"),
            std::string::npos);
  o = {};
  o.sample_period = -1;
  EXPECT_NE(message([&] { mp::simulate_sampled_tree(pair(0.1, 1, 0, PiecewiseConstantInput::constant(0)), o); })
                .find("sample_period"),
            std::string::npos);
}

TEST(SampledTree, RmsDeviation) {
  mp::DifferenceTrajectory a, b;
  // a: e = 1 - t^2/2 sampled every 0.1 s; b: the same every 0.03 s, shifted by 0.2 m.
  for (int k = 0; k <= 20; ++k) {
    const double t = 0.1 * k;
    a.t.push_back(t);
    a.e.push_back(1 - 0.5 * t * t);
    a.e_rate.push_back(-t);
  }
  for (int k = 0; k <= 66; ++k) {
    const double t = 0.03 * k;
    b.t.push_back(t);
    b.e.push_back(1.2 - 0.5 * t * t);
    b.e_rate.push_back(-t);
  }
  const auto d = mp::rms_deviation(a, b, 0.001);
  EXPECT_NEAR(d.position, 0.2, 1e-12);  // the reconstruction is exact for constant acceleration
  EXPECT_NEAR(d.velocity, 0, 1e-12);
  EXPECT_EQ(d.points, 1981);
  EXPECT_EQ(mp::rms_deviation(a, a, 0.01).combined, 0);
  b.t[3] = b.t[2];
  EXPECT_THROW(mp::rms_deviation(a, b, 0.01), std::invalid_argument);
  EXPECT_THROW(mp::rms_deviation(a, a, 0), std::invalid_argument);
}
