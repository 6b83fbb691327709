// Consensus over a packet network, pinned to independent results: the exact
// sampled-data map Phi and the RK4 simulation of sampled_consensus.hpp, Theorem 4's consensus
// point (errata 6, docs/errata.md), and a disconnected range graph.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

#include "mast/dynamics/consensus/consensus_network.hpp"
#include "mast/dynamics/consensus/sampled_consensus.hpp"
#include "mast/dynamics/graphs/communication_graph.hpp"
#include "mast/dynamics/protocol/consensus_cosimulation.hpp"
#include "mast/dynamics/protocol/ideal_exchange.hpp"

namespace md = mast::dynamics;
namespace mp = mast::dynamics::protocol;

namespace {

const md::CommunicationGraph kPath = md::graph_from_edges(4, {{0, 1}, {1, 2}, {2, 3}});

Eigen::MatrixX2d start_positions() {
  Eigen::MatrixX2d p(4, 2);
  p << 0, 0, 12, 3, 20, -4, 31, 6;
  return p;
}

Eigen::MatrixX2d start_velocities() {
  Eigen::MatrixX2d v(4, 2);
  v << 1, -0.5, 0, 0.3, -0.8, 0, 0.2, 0.4;
  return v;
}

// The sampled law for all agents of one axis: Phi of sampled_consensus.hpp is affine in mu, so
// substituting L for mu gives the exact map of [p; v] over one period.
Eigen::MatrixXd period_map(const Eigen::MatrixXd& L, double gamma, double h) {
  const auto n = L.rows();
  const double e = std::exp(-gamma * h), k = -std::expm1(-gamma * h) / gamma;
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd m(2 * n, 2 * n);
  m << I - L * (h - k) / gamma, k * I, -k * L, e * I;
  return m;
}

double spread_about_mean(const Eigen::VectorXd& p) { return (p.array() - p.mean()).abs().maxCoeff(); }

// (a) for one period h: the co-simulated positions at t = k h against Phi^k, and the per-axis
// disagreement against simulate_sampled_consensus. Returns the disagreement growth factor.
double check_sampled_law(double h, int periods) {
  const double gamma = 1;
  const Eigen::MatrixXd L = md::interaction_matrix(kPath, md::InteractionForm::centroid);
  mp::IdealExchange net(kPath, h);
  mp::CosimOptions o;
  o.damping = gamma;
  o.duration = periods * h;
  o.window = h;                 // exchanges at window starts: exact payloads
  o.record_every = h;
  o.neighbour_timeout = 2 * h;  // a neighbour is heard every period
  o.hold_own_position = true;   // the sampled law holds own position too
  const Eigen::MatrixX2d p0 = start_positions(), v0 = start_velocities();
  const mp::CosimResult r = mp::simulate_consensus_over(net, p0, v0, o);
  EXPECT_EQ(static_cast<int>(r.times.size()), periods + 1);
  const Eigen::MatrixXd m = period_map(L, gamma, h);
  for (int axis = 0; axis < 2; ++axis) {
    Eigen::VectorXd x(8);
    x << p0.col(axis), v0.col(axis);
    const auto rk4 = md::simulate_sampled_consensus(L, gamma, h, p0.col(axis), v0.col(axis), periods, 200);
    for (int k = 1; k <= periods; ++k) {
      x = m * x;
      const Eigen::VectorXd p = r.positions[static_cast<std::size_t>(k)].col(axis);
      EXPECT_LT((p - x.head(4)).norm(), 1e-9 * x.head(4).norm() + 1e-12) << "h " << h << " k " << k;
      const double expected = rk4.disagreement[static_cast<std::size_t>(k - 1)];
      EXPECT_NEAR(spread_about_mean(p), expected, 1e-6 * expected) << "h " << h << " k " << k;
    }
  }
  return r.disagreement.back() / r.disagreement.front();
}

template <class F>
void expect_invalid(F&& f, const std::string& field) {
  try {
    f();
    ADD_FAILURE() << "no throw for " << field;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(ConsensusCosimulation, IdealExchangeReproducesTheSampledMapAboveAndBelowTheCriticalRate) {
  const Eigen::MatrixXd L = md::interaction_matrix(kPath, md::InteractionForm::centroid);
  const auto crit = md::critical_exchange(L, 1.0);
  const double fast = 0.7 * crit.period, slow = 1.3 * crit.period;
  EXPECT_LT(check_sampled_law(fast, 60), 1e-2) << "faster than critical " << crit.rate << " Hz: converges";
  EXPECT_GT(check_sampled_law(slow, 60), 10) << "slower than critical: the disagreement grows";
}

TEST(ConsensusCosimulation, FastIdealExchangeReachesTheoremFoursPoint) {
  const Eigen::MatrixX2d p0 = start_positions(), v0 = start_velocities();
  for (auto form : {md::InteractionForm::centroid, md::InteractionForm::laplacian}) {
    const Eigen::MatrixXd L = md::interaction_matrix(kPath, form);
    for (bool hold : {false, true}) {
      mp::IdealExchange net(kPath, 0.01);
      mp::CosimOptions o;
      o.form = form;
      o.duration = 80;
      o.hold_own_position = hold;
      // Held own position with exchanges at window starts conserves w^T (v + gamma p) exactly;
      // live own position against packets up to a window old only approximately.
      if (hold) o.window = 0.01;
      const mp::CosimResult r = mp::simulate_consensus_over(net, p0, v0, o);
      // Live: measured 1.8e-3 m (centroid) and 9.4e-3 m (laplacian) at window 0.02 s.
      const double tol = hold ? 1e-6 : 2e-2;
      for (int axis = 0; axis < 2; ++axis) {
        const double expected = md::consensus_point(L, p0.col(axis), v0.col(axis), o.damping);
        for (int i = 0; i < 4; ++i)
          EXPECT_NEAR(r.final_positions(i, axis), expected, tol)
              << (form == md::InteractionForm::centroid ? "centroid" : "laplacian") << " hold " << hold;
      }
      EXPECT_LT(r.final_velocities.cwiseAbs().maxCoeff(), 1e-6);
      EXPECT_FALSE(std::isnan(r.time_to_consensus));
      EXPECT_EQ(r.log.sent[0], 8000);  // one packet per exchange, t = 0, 0.01, ..., 79.99
    }
  }
}

TEST(ConsensusCosimulation, DisconnectedRangeGraphNeverReachesConsensus) {
  Eigen::MatrixX2d p0(4, 2);
  p0 << 0, 0, 3, 1, 50, 0, 53, -2;  // two pairs 3-4 m apart, 47 m between them
  mp::IdealExchange net(4, 0.1, 10.0);
  mp::CosimOptions o;
  o.duration = 30;
  const mp::CosimResult r = mp::simulate_consensus_over(net, p0, Eigen::MatrixX2d::Zero(4, 2), o);
  EXPECT_TRUE(std::isnan(r.time_to_consensus));
  EXPECT_GT(r.disagreement.back(), 40);
  // Each pair meets at its own midpoint (centroid form, zero velocities, symmetric pair).
  EXPECT_LT((r.final_positions.row(0) - r.final_positions.row(1)).norm(), 1e-3);
  EXPECT_LT((r.final_positions.row(2) - r.final_positions.row(3)).norm(), 1e-3);
  EXPECT_LT((r.final_positions.row(0) - Eigen::RowVector2d(1.5, 0.5)).norm(), 1e-2);
  EXPECT_EQ(r.log.received(0, 2), 0);
  EXPECT_EQ(r.log.received(0, 1), 300);
  EXPECT_EQ(r.log.out_of_range, 300 * 8);  // 8 of 12 ordered pairs are cut at every exchange
}

// A network that goes silent at `silence` s: after neighbour_timeout the agents drop their
// neighbours and coast to rest, so the timeout is what stops them acting on stale packets.
class SilentAfter : public mp::PacketNetwork {
 public:
  SilentAfter(int n, double period, double silence) : inner_(n, period), silence_(silence) {}
  std::string name() const override { return "silent after"; }
  int agents() const override { return inner_.agents(); }
  std::vector<mp::Delivery> advance(double until, const Eigen::MatrixX2d& p) override {
    std::vector<mp::Delivery> out;
    for (const auto& d : inner_.advance(until, p))
      if (d.received < silence_) out.push_back(d);
    return out;
  }
  const mp::TrafficLog& log() const override { return inner_.log(); }

 private:
  mp::IdealExchange inner_;
  double silence_;
};

TEST(ConsensusCosimulation, StaleNeighboursAreDroppedAfterTheTimeout) {
  Eigen::MatrixX2d p0(3, 2);
  p0 << 0, 0, 40, 0, 0, 40;
  mp::CosimOptions o;
  o.neighbour_timeout = 0.5;
  const auto run = [&](double duration) {
    SilentAfter net(3, 0.1, 1.0);
    o.duration = duration;
    return mp::simulate_consensus_over(net, p0, Eigen::MatrixX2d::Zero(3, 2), o);
  };
  // Last packet at 0.9 s, dropped at 1.4 s; from then on v' = -gamma v only, so every agent
  // coasts to p(1.4) + v(1.4) / gamma and stops there.
  const mp::CosimResult until_drop = run(1.4), r = run(20);
  const Eigen::MatrixX2d coast = until_drop.final_positions + until_drop.final_velocities / o.damping;
  EXPECT_LT((r.final_positions - coast).norm(), 1e-6);
  EXPECT_GT(until_drop.final_velocities.norm(), 1);  // still moving when the neighbours go
  EXPECT_LT(r.final_velocities.cwiseAbs().maxCoeff(), 1e-6);
}

TEST(ConsensusCosimulation, SaturationLimitsTheSpeed) {
  mp::IdealExchange net(4, 0.05);
  mp::CosimOptions o;
  o.duration = 30;
  o.max_speed = 5;
  o.record_every = 0.01;
  const mp::CosimResult r = mp::simulate_consensus_over(net, start_positions(), Eigen::MatrixX2d::Zero(4, 2), o);
  double fastest = 0;
  for (std::size_t k = 1; k < r.times.size(); ++k)
    for (int i = 0; i < 4; ++i)
      fastest = std::max(fastest, (r.positions[k].row(i) - r.positions[k - 1].row(i)).norm() / 0.01);
  // The velocity is projected after each step; within a step the position may run ahead of
  // the limit by about |u| step / 2.
  EXPECT_GT(fastest, 4.9);
  EXPECT_LE(fastest, 5 * 1.02);
  EXPECT_FALSE(std::isnan(r.time_to_consensus));
}

TEST(ConsensusCosimulation, BadInputsNameTheField) {
  const Eigen::MatrixX2d p0 = start_positions(), v0 = start_velocities();
  mp::CosimOptions good;
  good.duration = 1;
  const auto run = [&](const Eigen::MatrixX2d& p, const Eigen::MatrixX2d& v, const mp::CosimOptions& o) {
    mp::IdealExchange net(4, 0.1);
    mp::simulate_consensus_over(net, p, v, o);
  };
  const auto with = [&](const std::function<void(mp::CosimOptions&)>& change) {
    mp::CosimOptions o = good;
    change(o);
    return [&run, &p0, &v0, o] { run(p0, v0, o); };
  };
  expect_invalid([&] { run(p0.topRows(3), v0.topRows(3), good); }, "p0 rows");
  expect_invalid([&] { run(p0, v0.topRows(3), good); }, "v0 rows");
  expect_invalid(with([](auto& o) { o.step = 0; }), "step");
  expect_invalid(with([](auto& o) { o.duration = -1; }), "duration");
  expect_invalid(with([](auto& o) { o.damping = 0; }), "damping");
  expect_invalid(with([](auto& o) { o.window = 0; }), "window");
  expect_invalid(with([](auto& o) { o.record_every = -0.1; }), "record_every");
  expect_invalid(with([](auto& o) { o.neighbour_timeout = 0; }), "neighbour_timeout");
  expect_invalid(with([](auto& o) { o.max_speed = -1; }), "max_speed");
  expect_invalid([] { mp::IdealExchange(4, 0); }, "period");
  expect_invalid([] { mp::IdealExchange(4, 0.1, -1); }, "range");
  expect_invalid([] {
    mp::IdealExchange net(2, 0.1);
    net.advance(1, Eigen::MatrixX2d::Zero(3, 2));
  }, "positions rows");
}
