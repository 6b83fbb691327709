// Theorems 8-10 of the lane-less traffic model checked numerically on random scenarios,
// the violated assumption as an error, switching records, and exact derivatives of
// the model (AutoDiffScalar) against finite differences.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <unsupported/Eigen/AutoDiff>
#include <cmath>
#include <random>

#include "mast/dynamics/traffic/lane_less_simulation.hpp"
#include "mast/dynamics/traffic/random_traffic.hpp"
#include "tests/support/error_of.hpp"
#include "tests/support/property_cases.hpp"

using namespace mast::dynamics::traffic;

namespace {

TrafficScene homogeneous_scene(int index, int n) {
  std::mt19937_64 rng(static_cast<std::uint64_t>(900 + index));
  std::uniform_real_distribution<double> unit(0, 1);
  TrafficScene s = random_scene(n, 20 + 8.0 * n, 12, VehicleMix{}, 0.3, 8, 14,
                                static_cast<std::uint64_t>(index));
  for (Vehicle& v : s.vehicles) v.vx = unit(rng) - 0.5;
  return s;
}

LaneLessOptions theorem_options(double m, double k_tilde) {
  LaneLessOptions o;
  o.fixed_graph = true;            // Theorems 8-10: time-invariant graphs
  o.reweight_every_step = false;   // and weights
  o.gains.k_y = 0.8, o.gains.b_y = 1.6, o.gains.g_y = 6, o.gains.k_tilde = k_tilde;
  o.gains.k_x = 1.0, o.gains.b_x = 2.0, o.gains.m = m, o.gains.v_y0 = 11;
  o.duration = 400;
  o.step = 0.1;
  o.substeps = 2;
  o.output_interval = 0;
  o.keep_graphs = true;
  return o;
}

/// Checks the limits of Theorems 8/10 (Y) and 9/10 (X) at the end of a fixed-graph run; returns
/// the number of Y layers.
int expect_theorem_limits(const TrafficScene& scene, const LaneLessOptions& o, int index) {
  const LaneLessTrace trace = simulate_lane_less(scene, {}, o);
  EXPECT_EQ(trace.graphs.size(), 1u);
  const InfluenceGraphs& g = trace.graphs.at(0);
  const TrafficSample& end = trace.samples.back();
  const double spacing = o.gains.g_y + o.gains.k_tilde * o.gains.v_y0;
  for (int i = 0; i < scene.size(); ++i) {
    const Vehicle& a = end.vehicles[i];
    // 1. speeds converge to v_y0; (Thm 9 / 10.4) lateral speeds to 0.
    EXPECT_NEAR(a.vy, o.gains.v_y0, 1e-6) << "case " << index << " vehicle " << i;
    EXPECT_NEAR(a.vx, 0, 1e-6) << "case " << index << " vehicle " << i;
    // 3. a vehicle of layer l settles l (g_y + k~ v_y0) behind the pseudo-leader, so
    //    consecutive layers are g_y + k~ v_y0 apart and (2.) one layer is aligned.
    EXPECT_NEAR(end.leader_y - a.y, g.layer_y[i] * spacing, 1e-5) << "case " << index << " vehicle " << i;
    // Thm 9.2 / 10.5: x_i is the weighted average of its neighbours' X positions.
    double average = 0;
    for (const auto* side : {&g.left, &g.right})
      for (const Influence& e : (*side)[i])
        average += e.weight * (e.from == kLeftEdge ? 0.0
                               : e.from == kRightEdge ? scene.road.width
                                                      : end.vehicles[e.from].x);
    EXPECT_NEAR(a.x, average, 1e-6) << "case " << index << " vehicle " << i;
  }
  for (int i = 0; i < scene.size(); ++i)
    for (int j = 0; j < scene.size(); ++j) {
      if (g.layer_y[i] == g.layer_y[j]) {
        EXPECT_NEAR(end.vehicles[i].y, end.vehicles[j].y, 1e-5);
      }
      if (g.layer_y[j] == g.layer_y[i] + 1) {
        EXPECT_NEAR(end.vehicles[i].y - end.vehicles[j].y, spacing, 1e-5);
      }
    }
  return g.layers_y();
}

}  // namespace

TEST(LaneLessModel, Theorem8SpeedsLayersAndSpacingOnRandomScenarios) {
  const int cases = mast::testing::property_cases("MAST_TRAFFIC_CASES", 20);
  int deep = 0;  // scenarios with at least three layers
  for (int k = 0; k < cases; ++k) {
    const TrafficScene s = homogeneous_scene(k, 3 + k % 12);
    deep += expect_theorem_limits(s, theorem_options(0.0, 0.4), k) >= 3;
  }
  EXPECT_GT(deep, cases / 3);
}

TEST(LaneLessModel, Theorem10CoupledModelKeepsTheLimits) {
  const int cases = mast::testing::property_cases("MAST_TRAFFIC_CASES", 20);
  for (int k = 0; k < cases; ++k) {
    const TrafficScene s = homogeneous_scene(100 + k, 3 + k % 12);
    // (7.5) with m > 0 and k~ = 0: spacing g_y between consecutive layers (Thm 10.3).
    expect_theorem_limits(s, theorem_options(0.3, 0.0), k);
  }
}

TEST(LaneLessModel, Theorem9LateralRestSolvesTheLaplacianSystem) {
  // Independent of the simulation: the rest positions solve L_ff x_f = -L_fb x_b (x_b the edges).
  const TrafficScene s = homogeneous_scene(7, 10);
  LaneLessOptions o = theorem_options(0, 0.4);
  const LaneLessTrace trace = simulate_lane_less(s, {}, o);
  const std::vector<int> ids = trace.modelled;
  const Eigen::MatrixXd L(lateral_laplacian(trace.graphs[0], ids));
  const int m = static_cast<int>(ids.size());
  const Eigen::VectorXd rest = L.block(1, 1, m, m).lu().solve(-L.col(m + 1).segment(1, m) * s.road.width);
  for (int r = 0; r < m; ++r) EXPECT_NEAR(trace.samples.back().vehicles[ids[r]].x, rest(r), 1e-6);
}

TEST(LaneLessModel, NoPathFromTheLeaderDuringASimulationIsAnErrorWithItsTime) {
  TrafficScene s;
  s.road.width = 12;
  Vehicle a, b;
  a.x = 3, a.y = 100, a.vy = 10;
  b.x = 9, b.y = 0, b.vy = 10;
  s.vehicles = {a, b};
  LaneLessOptions o;
  o.cones.aov_y = 20 * M_PI / 180;
  o.cones.range_y = 50;
  o.duration = 1;
  const std::string e = mast::testing::error_of([&] { simulate_lane_less(s, {}, o); });
  EXPECT_NE(e.find("at t = 0 s: influence graph Y: vehicle 1"), std::string::npos) << e;
  EXPECT_NE(e.find("no path from the pseudo-leader"), std::string::npos) << e;
  o.free_vehicles = FreeVehicles::preferred_speed;
  const LaneLessTrace t = simulate_lane_less(s, {}, o);
  EXPECT_EQ(t.samples.back().vehicles.size(), 2u);
}

TEST(LaneLessModel, OvertakingAroundASlowUnmodelledVehicleSwitchesTheGraphs) {
  // A car behind a slow truck (M-bar, constant speed) in a sparse scene: its cones change as it
  // closes in, and every switch is recorded with the vehicles whose neighbours changed.
  TrafficScene s;
  s.road.width = 12;
  Vehicle car, truck, other;
  car.x = 4, car.y = 0, car.vy = 12;
  truck.x = 4, truck.y = 40, truck.vy = 6, truck.length = 10, truck.width = 2.5, truck.modelled = false;
  other.x = 9, other.y = 10, other.vy = 12;
  s.vehicles = {car, truck, other};
  LaneLessOptions o;
  o.gains.v_y0 = 12;
  o.gains.g_y = 8;
  o.duration = 20;
  o.leader_y0 = 60;
  o.keep_graphs = true;
  const LaneLessTrace t = simulate_lane_less(s, {}, o);
  ASSERT_FALSE(t.switches.empty());
  ASSERT_EQ(t.graphs.size(), t.switches.size() + 1);
  ASSERT_EQ(t.interval_start.size(), t.graphs.size());
  for (std::size_t k = 0; k < t.switches.size(); ++k) {
    EXPECT_FALSE(t.switches[k].changed.empty());
    for (int id : t.switches[k].changed) EXPECT_FALSE(t.graphs[k].same_neighbours(t.graphs[k + 1], id));
  }
  // The truck moved at its own speed, untouched by the model.
  EXPECT_NEAR(t.samples.back().vehicles[1].y, 40 + 6 * 20, 1e-9);
  // With hysteresis the graphs are kept at least min_hold: fewer switches, all spaced.
  o.min_hold = 2.0;
  const LaneLessTrace held = simulate_lane_less(s, {}, o);
  for (std::size_t k = 1; k < held.interval_start.size(); ++k)
    EXPECT_GE(held.interval_start[k] - held.interval_start[k - 1], 2.0 - 1e-9);
}

TEST(LaneLessModel, AutoDiffDerivativesOfTheModelMatchFiniteDifferences) {
  using AD = Eigen::AutoDiffScalar<Eigen::VectorXd>;
  const TrafficScene s = homogeneous_scene(3, 8);
  ConeOptions cones;
  InfluenceOptions io;
  io.leader_y = 200;
  const InfluenceGraphs g = influence_graphs(s, cone_graphs(s, cones), cones, io);
  const std::vector<int> ids = modelled_ids(s);
  std::vector<int> row_of(s.size(), -1);
  for (std::size_t r = 0; r < ids.size(); ++r) row_of[ids[r]] = static_cast<int>(r);
  LaneLessFrame f{&g, &ids, &row_of, &s.vehicles, s.road.width};
  Eigen::VectorXd state(4 * ids.size());
  for (std::size_t r = 0; r < ids.size(); ++r) {
    const Vehicle& v = s.vehicles[ids[r]];
    state.segment<4>(4 * r) << v.x, v.y, v.vx + 0.3, v.vy;
  }
  const double theta0[8] = {0.8, 1.6, 6, 0.4, 1.0, 2.0, 0.3, 11};
  auto gains_of = [](const auto* t) {
    using S = std::decay_t<decltype(t[0])>;
    LaneLessGains<S> p;
    p.k_y = t[0], p.b_y = t[1], p.g_y = t[2], p.k_tilde = t[3];
    p.k_x = t[4], p.b_x = t[5], p.m = t[6], p.v_y0 = t[7];
    return p;
  };
  AD theta[8];
  for (int q = 0; q < 8; ++q) theta[q] = AD(theta0[q], 8, q);
  const Eigen::Matrix<AD, Eigen::Dynamic, 1> ds =
      lane_less_rhs(f, gains_of(theta), AD(200.0), state.cast<AD>().eval());
  for (int q = 0; q < 8; ++q) {
    double up[8], down[8];
    std::copy(theta0, theta0 + 8, up);
    std::copy(theta0, theta0 + 8, down);
    const double h = 1e-6 * std::max(1.0, std::abs(theta0[q]));
    up[q] += h, down[q] -= h;
    const Eigen::VectorXd fd = (lane_less_rhs(f, gains_of(up), 200.0, state) -
                                lane_less_rhs(f, gains_of(down), 200.0, state)) / (2 * h);
    for (Eigen::Index r = 0; r < ds.size(); ++r) {
      // Entries that do not depend on the gains (x' = v_x) carry no derivative vector.
      const double exact = ds(r).derivatives().size() == 0 ? 0.0 : ds(r).derivatives()(q);
      EXPECT_NEAR(exact, fd(r), 1e-6 * (1 + std::abs(fd(r)))) << "parameter " << q;
    }
  }
}

TEST(LaneLessModel, LongitudinalDisagreementMatricesAreHurwitzWithTheLayerEigenvalues) {
  // Proof of Theorem 12: L~ + D~ is triangular with unit diagonal, so every eigenvalue of
  // Gamma~ solves lambda^2 + (b_y + k_y k~) lambda + k_y = 0.
  const TrafficScene s = homogeneous_scene(11, 6);
  ConeOptions cones;
  InfluenceOptions io;
  io.leader_y = 150;
  const InfluenceGraphs g = influence_graphs(s, cone_graphs(s, cones), cones, io);
  LaneLessGains<double> p;
  p.k_y = 0.8, p.b_y = 1.6, p.k_tilde = 0.4;
  const Eigen::MatrixXd A = longitudinal_disagreement_matrix(g, modelled_ids(s), p);
  const double b = p.b_y + p.k_y * p.k_tilde, disc = b * b - 4 * p.k_y;
  const std::complex<double> root1 = (-b + std::sqrt(std::complex<double>(disc))) / 2.0;
  const std::complex<double> root2 = (-b - std::sqrt(std::complex<double>(disc))) / 2.0;
  // Eigenvalues of a matrix with Jordan chains are ill-conditioned; check the characteristic
  // polynomial instead: (A^2 + b A + k_y I)^layers = 0.
  const Eigen::MatrixXd Q = A * A + b * A + p.k_y * Eigen::MatrixXd::Identity(A.rows(), A.cols());
  Eigen::MatrixXd power = Eigen::MatrixXd::Identity(A.rows(), A.cols());
  for (int l = 0; l < g.layers_y(); ++l) power = power * Q;
  EXPECT_LT(power.cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT(root1.real(), 0);
  EXPECT_LT(root2.real(), 0);
}
