// Consensus over range-switching graphs pinned to facts that do not use the
// simulator: the matrix exponential of (6.2) while the graph is fixed, closed forms of free and
// saturated flight, and the distance rule at the reported switching instants.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <unsupported/Eigen/MatrixFunctions>

#include "mast/dynamics/consensus/consensus_network.hpp"
#include "mast/dynamics/consensus/range_switching_consensus.hpp"
#include "tests/support/error_of.hpp"
#include "tests/support/property_cases.hpp"

namespace md = mast::dynamics;
using Edges = std::vector<std::pair<int, int>>;

namespace {

md::SwarmState swarm(const std::vector<Eigen::Vector2d>& p, const std::vector<Eigen::Vector2d>& v) {
  md::SwarmState s{Eigen::MatrixX2d(p.size(), 2), Eigen::MatrixX2d(v.size(), 2)};
  for (std::size_t i = 0; i < p.size(); ++i) s.position.row(i) = p[i].transpose();
  for (std::size_t i = 0; i < v.size(); ++i) s.velocity.row(i) = v[i].transpose();
  return s;
}

// exp(alpha t) [p; v] per axis for a fixed graph: row i is agent i (n x 2 positions and speeds).
md::SwarmState exact(const Eigen::MatrixXd& L, double gamma, const md::SwarmState& s0, double t) {
  const Eigen::MatrixXd e = (md::consensus_closed_loop(L, gamma) * t).exp();
  const Eigen::Index n = L.rows();
  md::SwarmState out{Eigen::MatrixX2d(n, 2), Eigen::MatrixX2d(n, 2)};
  for (int a = 0; a < 2; ++a) {
    Eigen::VectorXd x0(2 * n);
    x0 << s0.position.col(a), s0.velocity.col(a);
    const Eigen::VectorXd x = e * x0;
    out.position.col(a) = x.head(n);
    out.velocity.col(a) = x.tail(n);
  }
  return out;
}

double pair_distance(const Eigen::MatrixX2d& p, int i, int j) {
  return (p.row(i) - p.row(j)).norm();
}

// The first time the exact solution's d_ij reaches `level`: a 0.01 s scan, then bisection.
double exact_crossing(const Eigen::MatrixXd& L, double gamma, const md::SwarmState& s0, int i,
                      int j, double level) {
  const auto side = [&](double t) {
    return pair_distance(exact(L, gamma, s0, t).position, i, j) > level;
  };
  const bool start = side(0);
  double lo = 0, hi = 0.01;
  for (; side(hi) == start; hi += 0.01) {
    lo = hi;
    if (hi > 100) {
      ADD_FAILURE() << "no crossing of " << level << " m";
      return NAN;
    }
  }
  while (hi - lo > 1e-13) {
    const double m = 0.5 * (lo + hi);
    (side(m) == start ? lo : hi) = m;
  }
  return 0.5 * (lo + hi);
}

struct RandomCase {
  md::SwarmState initial;
  md::RangeSwitchingOptions options;
  double horizon = 0;
  md::RangeSwitchingTrace trace;
};

// Swarms that switch: 3-5 agents in a 100 m square, speeds up to 5 m/s, range 50 m.
const std::vector<RandomCase>& random_cases() {
  static const std::vector<RandomCase> cases = [] {
    std::mt19937_64 rng(4301);
    std::uniform_real_distribution<double> u01(0, 1);
    std::vector<RandomCase> out;
    const int count = std::max(8, mast::testing::property_cases() / 8);
    for (int c = 0; c < count; ++c) {
      RandomCase rc;
      const int n = std::uniform_int_distribution<int>(3, 5)(rng);
      std::vector<Eigen::Vector2d> p, v;
      for (int i = 0; i < n; ++i) {
        p.emplace_back(100 * u01(rng), 100 * u01(rng));
        // Roughly towards the middle, so that links are made as well as broken.
        const double speed = 5 * u01(rng),
                     heading = std::atan2(50 - p.back().y(), 50 - p.back().x()) + 2 * u01(rng) - 1;
        v.emplace_back(speed * std::cos(heading), speed * std::sin(heading));
      }
      rc.initial = swarm(p, v);
      rc.options.damping = 0.1 + 0.9 * u01(rng);  // light damping: agents coast 5-50 m
      rc.options.form = c % 2 ? md::InteractionForm::laplacian : md::InteractionForm::centroid;
      rc.options.hysteresis = c % 3 == 0 ? 0.1 : 0.0;
      rc.options.max_speed = c % 4 < 2 ? std::numeric_limits<double>::infinity() : 5.0;
      rc.options.step = 4e-3;
      rc.options.output_interval = 0.05;
      rc.horizon = 15;
      rc.trace = md::simulate_range_switching_consensus(rc.initial, rc.horizon, rc.options);
      out.push_back(std::move(rc));
    }
    return out;
  }();
  return cases;
}

}  // namespace

TEST(RangeSwitchingConsensus, AllWithinRangeIsTheLinearSolutionAndReachesTheConsensusPoint) {
  std::mt19937_64 rng(4302);
  std::uniform_real_distribution<double> u01(0, 1);
  const int count = std::max(5, mast::testing::property_cases() / 20);
  for (int c = 0; c < count; ++c) {
    const int n = std::uniform_int_distribution<int>(2, 6)(rng);
    std::vector<Eigen::Vector2d> p, v;
    for (int i = 0; i < n; ++i) {  // a 10 m disc at 1 m/s never leaves the 50 m range
      p.emplace_back(7 * u01(rng) - 3.5, 7 * u01(rng) - 3.5);
      v.emplace_back(1.4 * u01(rng) - 0.7, 1.4 * u01(rng) - 0.7);
    }
    const md::SwarmState s0 = swarm(p, v);
    md::RangeSwitchingOptions o;
    o.damping = 1 + 2 * u01(rng);
    o.form = c % 2 ? md::InteractionForm::laplacian : md::InteractionForm::centroid;
    o.step = 5e-3;
    o.output_interval = 1.0;
    const double horizon = 60;
    const auto tr = md::simulate_range_switching_consensus(s0, horizon, o);
    ASSERT_TRUE(tr.completed) << tr.message;
    ASSERT_TRUE(tr.switches.empty()) << "case " << c;
    ASSERT_EQ(tr.t.size(), 61u);
    const Eigen::MatrixXd L = md::interaction_matrix(md::range_graph(s0.position, o.range), o.form);
    double worst = 0;
    for (std::size_t k = 0; k < tr.t.size(); ++k) {
      const md::SwarmState x = exact(L, o.damping, s0, tr.t[k]);
      worst = std::max({worst, (x.position - tr.samples[k].position).cwiseAbs().maxCoeff(),
                        (x.velocity - tr.samples[k].velocity).cwiseAbs().maxCoeff()});
    }
    EXPECT_LT(worst, 1e-8) << "case " << c;
    // The complete graph has mu = 1 (centroid) or n (Laplacian), so with gamma in [1, 3] every
    // mode but consensus decays at least like exp(-0.38 t) (gamma = 3, mu = 1): 60 s is enough.
    for (int a = 0; a < 2; ++a) {
      const double point =
          md::consensus_point(L, s0.position.col(a), s0.velocity.col(a), o.damping);
      EXPECT_NEAR(tr.intervals[0].predicted_limit(0, a), point, 1e-9);
      EXPECT_LT((tr.final_state.position.col(a).array() - point).abs().maxCoeff(), 1e-7)
          << "case " << c;
    }
    EXPECT_LT(tr.final_state.velocity.cwiseAbs().maxCoeff(), 1e-7);
  }
}

TEST(RangeSwitchingConsensus, SwitchesHappenWhereThePairDistanceMeetsItsThreshold) {
  int switching_cases = 0, exact_checks = 0;
  for (const RandomCase& rc : random_cases()) {
    const md::RangeSwitchingOptions& o = rc.options;
    ASSERT_TRUE(rc.trace.completed) << rc.trace.message;
    switching_cases += !rc.trace.switches.empty();
    for (const md::GraphSwitch& sw : rc.trace.switches) {
      EXPECT_FALSE(sw.made.empty() && sw.broken.empty());
      for (const auto& [i, j] : sw.made)
        EXPECT_NEAR(pair_distance(sw.position, i, j) / o.range, 1.0, 1e-9)
            << "made " << i << "-" << j;
      for (const auto& [i, j] : sw.broken)
        EXPECT_NEAR(pair_distance(sw.position, i, j) / (o.range * (1 + o.hysteresis)), 1.0, 1e-9)
            << "broken " << i << "-" << j;
    }
    // Before the first switch the graph is fixed: the exact solution gives the first instant.
    if (std::isfinite(o.max_speed) || rc.trace.switches.empty()) continue;
    const md::GraphSwitch& first = rc.trace.switches.front();
    const md::VisitedGraph& g0 = rc.trace.graphs[rc.trace.intervals[0].graph];
    const md::SwarmState x = exact(g0.interaction, o.damping, rc.initial, first.t);
    EXPECT_LT((x.position - first.position).cwiseAbs().maxCoeff(), 1e-8);
    for (const auto& [i, j] : first.made)
      EXPECT_NEAR(pair_distance(x.position, i, j) / o.range, 1.0, 1e-9);
    for (const auto& [i, j] : first.broken)
      EXPECT_NEAR(pair_distance(x.position, i, j) / (o.range * (1 + o.hysteresis)), 1.0, 1e-9);
    ++exact_checks;
  }
  EXPECT_GT(3 * switching_cases, static_cast<int>(random_cases().size()));  // not vacuous
  EXPECT_GT(exact_checks, 0);
}

TEST(RangeSwitchingConsensus, EachIntervalHoldsTheGraphTheDistanceRuleGives) {
  // Inside an interval its graph G is a fixed point of the rule: no link of G is beyond
  // range (1 + h) and no pair outside G is within range.
  for (const RandomCase& rc : random_cases()) {
    const md::RangeSwitchingTrace& tr = rc.trace;
    std::size_t interval = 0;
    for (std::size_t k = 0; k < tr.t.size(); ++k) {
      while (tr.intervals[interval].end < tr.t[k]) ++interval;
      const md::GraphInterval& in = tr.intervals[interval];
      if (tr.t[k] - in.start < 1e-6 || in.end - tr.t[k] < 1e-6) continue;  // away from switches
      const md::VisitedGraph& g = tr.graphs[in.graph];
      const md::CommunicationGraph rule =
          md::range_graph(tr.samples[k].position, rc.options.range, rc.options.hysteresis, g.graph);
      EXPECT_EQ(md::edge_list(rule), g.edges) << "t = " << tr.t[k];
    }
  }
}

TEST(RangeSwitchingConsensus, DwellTimesAreSwitchingTimeDifferencesAndSumToTheHorizon) {
  for (const RandomCase& rc : random_cases()) {
    const md::RangeSwitchingTrace& tr = rc.trace;
    const std::vector<double> ts = tr.switching_times(), dwell = tr.dwell_times();
    ASSERT_EQ(dwell.size(), ts.size() + 1);
    ASSERT_EQ(tr.intervals.size(), dwell.size());
    double sum = 0;
    for (std::size_t k = 0; k < dwell.size(); ++k) {
      const double start = k == 0 ? 0.0 : ts[k - 1], end = k == ts.size() ? rc.horizon : ts[k];
      EXPECT_EQ(dwell[k], end - start);
      EXPECT_GE(dwell[k], 0.0);
      sum += dwell[k];
    }
    EXPECT_NEAR(sum, rc.horizon, 1e-12 * rc.horizon);
    // Each visited graph is listed once, with the interaction matrix of its edges.
    for (const md::VisitedGraph& g : tr.graphs) {
      const int n = static_cast<int>(rc.initial.position.rows());
      EXPECT_EQ(g.interaction,
                md::interaction_matrix(md::graph_from_edges(n, g.edges), rc.options.form));
      for (const md::VisitedGraph& h : tr.graphs) EXPECT_TRUE(&g == &h || g.edges != h.edges);
    }
  }
}

TEST(RangeSwitchingConsensus, TwoAgentsJoinAtTheClosedFormInstantAndThePointJumps) {
  // Out of range, agent 0 coasts: x0(t) = v (1 - exp(-gamma t)) / gamma, so the gap 80 - x0
  // reaches 50 m at t = -ln(1 - 30 gamma / v) / gamma. Each free agent's p + v / gamma is
  // invariant (37.5 m and 80 m); linked, both head for their mean: the kink of Fig. 6.13.
  const double gamma = 0.4, v = 15;
  const md::SwarmState s0 = swarm({{0, 0}, {80, 0}}, {{v, 0}, {0, 0}});
  md::RangeSwitchingOptions o;
  o.damping = gamma;
  o.step = 5e-3;
  const auto tr = md::simulate_range_switching_consensus(s0, 120, o);
  ASSERT_EQ(tr.switches.size(), 1u);
  EXPECT_EQ(tr.switches[0].made, (Edges{{0, 1}}));
  EXPECT_TRUE(tr.switches[0].broken.empty());
  EXPECT_NEAR(tr.switches[0].t, -std::log(1 - 30 * gamma / v) / gamma, 1e-9);
  EXPECT_NEAR(tr.intervals[0].predicted_limit(0, 0), 37.5, 1e-12);
  EXPECT_NEAR(tr.intervals[0].predicted_limit(1, 0), 80, 1e-12);
  EXPECT_NEAR(tr.intervals[1].predicted_limit(0, 0), 58.75, 1e-9);
  EXPECT_NEAR(tr.intervals[1].predicted_limit(1, 0), 58.75, 1e-9);
  EXPECT_NEAR(tr.final_state.position(0, 0), 58.75,
              1e-6);  // the pair's modes decay like exp(-gamma t / 2)
  EXPECT_NEAR(tr.final_state.position(1, 0), 58.75, 1e-6);
  ASSERT_EQ(tr.graphs.size(), 2u);
  EXPECT_FALSE(tr.graphs[0].connected);
  EXPECT_TRUE(tr.graphs[1].connected);
}

TEST(RangeSwitchingConsensus, ChainLosesItsEndLinkOnceAtTheExactInstant) {
  // 0 - 1 - 2 on the x axis, 45 m and 48 m apart; agent 2 flies off at 25 m/s. The 1-2 link
  // breaks at range (1 + h) (the instant from the exact chain solution), then agent 2 coasts to
  // rest well outside range of the pair 0-1, which meets at its own consensus point.
  for (double h : {0.0, 0.1}) {
    const double gamma = 0.5;
    const md::SwarmState s0 = swarm({{0, 0}, {45, 0}, {93, 0}}, {{0, 0}, {0, 0}, {25, 0}});
    md::RangeSwitchingOptions o;
    o.damping = gamma;
    o.hysteresis = h;
    o.step = 2e-3;
    const auto tr = md::simulate_range_switching_consensus(s0, 100, o);
    ASSERT_EQ(tr.switches.size(), 1u) << "h = " << h;
    EXPECT_EQ(tr.graphs[tr.intervals[0].graph].edges, (Edges{{0, 1}, {1, 2}}));
    EXPECT_EQ(tr.switches[0].broken, (Edges{{1, 2}}));
    EXPECT_EQ(tr.graphs[tr.intervals[1].graph].edges, (Edges{{0, 1}}));
    const Eigen::MatrixXd chain = tr.graphs[0].interaction;
    const double t_break = exact_crossing(chain, gamma, s0, 1, 2, 50 * (1 + h));
    EXPECT_NEAR(tr.switches[0].t, t_break, 1e-9);
    const md::SwarmState at = exact(chain, gamma, s0, t_break);
    const double coast = at.position(2, 0) + at.velocity(2, 0) / gamma;
    const double pair = 0.5 * (at.position(0, 0) + at.position(1, 0) +
                               (at.velocity(0, 0) + at.velocity(1, 0)) / gamma);
    EXPECT_NEAR(tr.intervals[1].predicted_limit(2, 0), coast, 1e-7);
    EXPECT_NEAR(tr.intervals[1].predicted_limit(0, 0), pair, 1e-7);
    EXPECT_NEAR(tr.final_state.position(2, 0), coast, 1e-5);
    EXPECT_NEAR(tr.final_state.position(0, 0), pair, 1e-5);
    EXPECT_GT(coast - pair, 50 * (1 + h));
    // The connected chain's disagreement mode is Hurwitz (the family the lead certifies).
    const Eigen::MatrixXd a = md::disagreement_closed_loop(chain, gamma);
    EXPECT_LT(a.eigenvalues().real().maxCoeff(), 0);
  }
}

TEST(RangeSwitchingConsensus, ExperimentThreeStartsOnAPathAndGainsTheMissingLink) {
  // Table 6.6's start: nodes 1 and 3 (ids 0 and 2) are 46 m and 42 m from node 2 and 64 m apart,
  // the path of Fig. 6.12a. Moving towards node 2 they come within 50 m: the graph becomes
  // complete (Fig. 6.12b) and the predicted point moves from the centroid-form weights
  // (2, 3, 2) / 7 of the start to the equal weights of the complete graph.
  const md::SwarmState s0 =
      swarm({{29.61, -29.39}, {-1.87, 3.91}, {27.05, 34.58}}, {{0, 0}, {0, 0}, {0, 0}});
  md::RangeSwitchingOptions o;  // centroid form, range 50 m
  o.damping = 1;
  const auto tr = md::simulate_range_switching_consensus(s0, 80, o);
  ASSERT_EQ(tr.switches.size(), 1u);
  EXPECT_EQ(tr.switches[0].made, (Edges{{0, 2}}));
  EXPECT_EQ(tr.graphs[0].edges, (Edges{{0, 1}, {1, 2}}));
  EXPECT_EQ(tr.graphs[1].edges, (Edges{{0, 1}, {0, 2}, {1, 2}}));
  const Eigen::RowVector2d start =
      (2 * s0.position.row(0) + 3 * s0.position.row(1) + 2 * s0.position.row(2)) / 7;
  EXPECT_LT((tr.intervals[0].predicted_limit.row(1) - start).norm(), 1e-9);
  const Eigen::RowVector2d after = tr.intervals[1].predicted_limit.row(0);
  EXPECT_GT((after - start).norm(), 0.1);  // the kink (0.26 m here)
  EXPECT_LT((tr.final_state.position.rowwise() - after).rowwise().norm().maxCoeff(), 1e-6);
  for (const md::VisitedGraph& g : tr.graphs) {
    EXPECT_TRUE(g.connected);
    EXPECT_LT(
        md::disagreement_closed_loop(g.interaction, o.damping).eigenvalues().real().maxCoeff(), 0);
  }
}

TEST(RangeSwitchingConsensus, SaturatedCommandFollowsTheClosedFormAndBoundsTheSpeed) {
  // 45 m apart with gamma = 0.5: the centroid command 45 / (2 gamma) m/s is far above 5 m/s, so
  // while the gap exceeds 5 m agent 0 obeys v' = gamma (5 - v): v = 5 (1 - exp(-gamma t)).
  const double gamma = 0.5, limit = 5;
  const md::SwarmState s0 = swarm({{0, 0}, {45, 0}}, {{0, 0}, {0, 0}});
  md::RangeSwitchingOptions o;
  o.damping = gamma;
  o.max_speed = limit;
  o.step = 5e-3;
  const auto tr = md::simulate_range_switching_consensus(s0, 80, o);
  EXPECT_TRUE(tr.switches.empty());
  int checked = 0;
  for (std::size_t k = 0; k < tr.t.size(); ++k) {
    const auto& s = tr.samples[k];
    if (s.position(1, 0) - s.position(0, 0) < 6) break;
    const double t = tr.t[k], e = std::exp(-gamma * t);
    EXPECT_NEAR(s.velocity(0, 0), limit * (1 - e), 1e-9) << "t = " << t;
    EXPECT_NEAR(s.position(0, 0), limit * (t - (1 - e) / gamma), 1e-8) << "t = " << t;
    ++checked;
  }
  EXPECT_GT(checked, 20);
  EXPECT_NEAR(tr.final_state.position(0, 0), 22.5, 1e-3);  // symmetric: they meet in the middle
  // Random swarms with the limit: no sample flies faster than it.
  int limited = 0;
  for (const RandomCase& rc : random_cases()) {
    if (!std::isfinite(rc.options.max_speed)) continue;
    double fastest = 0;
    for (const auto& s : rc.trace.samples)
      fastest = std::max(fastest, s.velocity.rowwise().norm().maxCoeff());
    EXPECT_LE(fastest, rc.options.max_speed * (1 + 1e-12));
    ++limited;
  }
  EXPECT_GT(limited, 0);
}

TEST(RangeSwitchingConsensus, HysteresisRuleKeepsLinksUpToTheWiderRange) {
  const Eigen::MatrixX2d p = (Eigen::MatrixX2d(3, 2) << 0, 0, 52, 0, 104, 0).finished();
  const md::CommunicationGraph linked = md::graph_from_edges(3, {{0, 1}});
  EXPECT_TRUE(md::edge_list(md::range_graph(p, 50)).empty());
  EXPECT_EQ(md::edge_list(md::range_graph(p, 50, 0.05, linked)), (Edges{{0, 1}}));  // 52 <= 52.5
  EXPECT_TRUE(md::edge_list(md::range_graph(p, 50, 0.03, linked)).empty());         // 52 > 51.5
  EXPECT_EQ(md::edge_list(md::range_graph(p, 52)), (Edges{{0, 1}, {1, 2}}));        // <= range
}

TEST(RangeSwitchingConsensus, BadInputNamesTheArgumentAndItsValue) {
  using mast::testing::error_of;
  const md::SwarmState ok = swarm({{0, 0}, {10, 0}}, {{0, 0}, {0, 0}});
  const auto run = [&](auto change, md::SwarmState s = {}, double horizon = 1) {
    md::RangeSwitchingOptions o;
    change(o);
    if (s.position.rows() == 0 && s.velocity.rows() == 0) s = ok;
    return error_of([&] { md::simulate_range_switching_consensus(s, horizon, o); });
  };
  const auto contains = [](const std::string& msg, const std::string& a, const std::string& b) {
    return msg.find(a) != std::string::npos && msg.find(b) != std::string::npos;
  };
  EXPECT_PRED3(contains, run([](auto& o) { o.range = 0; }), "range", "= 0");
  EXPECT_PRED3(contains, run([](auto& o) { o.range = -5; }), "range", "-5");
  EXPECT_PRED3(contains, run([](auto& o) { o.damping = 0; }), "gamma", "= 0");
  EXPECT_PRED3(contains, run([](auto& o) { o.damping = -1; }), "gamma", "-1");
  EXPECT_PRED3(contains, run([](auto& o) { o.damping = NAN; }), "gamma", "nan");
  EXPECT_PRED3(contains, run([](auto& o) { o.max_speed = 0; }), "max_speed", "= 0");
  EXPECT_PRED3(contains, run([](auto& o) { o.max_speed = NAN; }), "max_speed", "nan");
  EXPECT_PRED3(contains, run([](auto& o) { o.hysteresis = -0.1; }), "hysteresis", "-0.1");
  EXPECT_PRED3(contains, run([](auto& o) { o.step = 0; }), "step", "= 0");
  EXPECT_PRED3(contains, run([](auto& o) { o.output_interval = NAN; }), "output_interval", "nan");
  EXPECT_PRED3(contains, run([](auto&) {}, ok, -1), "horizon", "-1");
  EXPECT_PRED3(contains, run([](auto&) {}, ok, NAN), "horizon", "nan");
  const md::SwarmState mismatched = swarm({{0, 0}, {10, 0}}, {{0, 0}});
  EXPECT_PRED3(contains, run([](auto&) {}, mismatched), "velocity rows", "= 1");
  const md::SwarmState nan_position = swarm({{0, 0}, {10, NAN}}, {{0, 0}, {0, 0}});
  EXPECT_PRED3(contains, run([](auto&) {}, nan_position), "position y of agent 1", "nan");
  const md::SwarmState inf_velocity = swarm({{0, 0}, {10, 0}}, {{INFINITY, 0}, {0, 0}});
  EXPECT_PRED3(contains, run([](auto&) {}, inf_velocity), "velocity x of agent 0", "inf");
  EXPECT_NE(error_of([] { md::range_graph(Eigen::MatrixX2d::Zero(2, 2), -1); }), "<no exception>");
  EXPECT_PRED3(contains, error_of([] {
                 md::range_graph(Eigen::MatrixX2d::Zero(2, 2), 50, 0.1,
                                 md::graph_from_edges(3, {}));
               }),
               "previous graph", "3");
}
