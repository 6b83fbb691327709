// Algorithm 7.2.1: proper layering rooted at the pseudo-leader, layers equal
// to longest paths computed independently, weights, the Laplacians' spectra (7.3.2, 7.3.3),
// and the violated assumption reported as an error.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <functional>
#include <random>

#include "mast/dynamics/traffic/influence_graphs.hpp"
#include "mast/dynamics/traffic/random_traffic.hpp"
#include "tests/support/error_of.hpp"
#include "tests/support/property_cases.hpp"

using namespace mast::dynamics::traffic;

namespace {

struct Case {
  TrafficScene scene;
  ConeOptions cones;
  InfluenceOptions options;
  ConeGraphs cone;
  InfluenceGraphs graphs;
};

Case random_case(int index, double unmodelled_share) {
  std::mt19937_64 rng(static_cast<std::uint64_t>(500 + index));
  std::uniform_real_distribution<double> unit(0, 1);
  Case c;
  const int n = 2 + static_cast<int>(unit(rng) * 40);
  c.scene = random_scene(n, 30 + 4.0 * n + unit(rng) * 150, 12, VehicleMix{}, 0.1, 5, 15,
                         static_cast<std::uint64_t>(index));
  for (Vehicle& v : c.scene.vehicles) v.modelled = unit(rng) >= unmodelled_share;
  c.cones.aov_y = (20 + unit(rng) * 150) * M_PI / 180;
  c.cones.aov_x = (20 + unit(rng) * 150) * M_PI / 180;
  double front = -1e300;
  for (const Vehicle& v : c.scene.vehicles) front = std::max(front, v.front());
  c.options.leader_y = front + 5 + unit(rng) * 20;
  c.cone = cone_graphs_brute_force(c.scene, c.cones);
  c.graphs = influence_graphs(c.scene, c.cone, c.cones, c.options);
  return c;
}

/// Longest path from the pseudo-vehicle (length 0) to each vehicle, by memoised recursion over
/// the cone graph: an independent reference for the layers computed in topological order.
int longest_path(const Case& c, const std::vector<std::vector<int>>& cone, int i, std::vector<int>& memo) {
  if (memo[i] >= 0) return memo[i];
  int best = 0;
  for (int j : cone[i]) best = std::max(best, longest_path(c, cone, j, memo));
  return memo[i] = best + 1;
}

}  // namespace

TEST(InfluenceGraphs, LayersAreLongestPathsAndEveryKeptEdgeIsTight) {
  const int cases = mast::testing::property_cases(300);
  for (int k = 0; k < cases; ++k) {
    const Case c = random_case(k, k % 3 == 0 ? 0.3 : 0.0);
    const int n = c.scene.size();
    std::vector<int> memo(n, -1), memo_left(n, -1), memo_right(n, -1);
    for (int i = 0; i < n; ++i) {
      ASSERT_EQ(c.graphs.layer_y[i], longest_path(c, c.cone.ahead, i, memo)) << "case " << k << " vehicle " << i;
      ASSERT_EQ(c.graphs.layer_left[i], longest_path(c, c.cone.left, i, memo_left));
      ASSERT_EQ(c.graphs.layer_right[i], longest_path(c, c.cone.right, i, memo_right));
      if (!c.scene.vehicles[i].modelled) {
        EXPECT_TRUE(c.graphs.y[i].empty());
        continue;
      }
      // Proper layering: every kept Y edge spans exactly one layer; a_0^y only feeds layer 1.
      ASSERT_FALSE(c.graphs.y[i].empty()) << "infinite range: a_0^y is always visible";
      double sum = 0;
      for (const Influence& e : c.graphs.y[i]) {
        const int from_layer = e.from == kPseudoLeader ? 0 : c.graphs.layer_y[e.from];
        EXPECT_EQ(from_layer, c.graphs.layer_y[i] - 1);
        EXPECT_GT(e.weight, 0);
        sum += e.weight;
      }
      EXPECT_NEAR(sum, 1.0, 1e-12);
      // Weights inversely proportional to distance: w * d is the same for every neighbour.
      const Vehicle& a = c.scene.vehicles[i];
      std::vector<double> wd;
      for (const Influence& e : c.graphs.y[i]) {
        const double d = e.from == kPseudoLeader
                             ? c.options.leader_y - a.y
                             : std::hypot(a.x - c.scene.vehicles[e.from].x, a.y - c.scene.vehicles[e.from].y);
        wd.push_back(e.weight * std::max(d, c.options.min_distance));
      }
      for (double v : wd) EXPECT_NEAR(v, wd[0], 1e-9 * wd[0]);
      for (const auto* side : {&c.graphs.left, &c.graphs.right}) {
        double s = 0;
        for (const Influence& e : (*side)[i]) s += e.weight;
        EXPECT_NEAR(s, 0.5, 1e-12);
      }
    }
  }
}

TEST(InfluenceGraphs, LongitudinalLaplacianIsLowerTriangularInLayerOrderWithSpectrumZeroAndOnes) {
  const int cases = mast::testing::property_cases(300);
  for (int k = 0; k < cases; ++k) {
    const Case c = random_case(k, 0.0);
    const std::vector<int> ids = modelled_ids(c.scene);
    const Eigen::MatrixXd L(longitudinal_laplacian(c.graphs, ids));
    const int m = static_cast<int>(ids.size());
    // Order the nodes by layer (a_0^y first): the matrix becomes lower triangular, so its
    // eigenvalues are its diagonal, 0 for a_0^y and 1 for every vehicle (weights sum to 1).
    std::vector<int> order(m + 1);
    order[0] = 0;
    for (int r = 0; r < m; ++r) order[r + 1] = r + 1;
    std::stable_sort(order.begin() + 1, order.end(),
                     [&](int a, int b) { return c.graphs.layer_y[ids[a - 1]] < c.graphs.layer_y[ids[b - 1]]; });
    for (int r = 0; r <= m; ++r) {
      EXPECT_NEAR(L(order[r], order[r]), r == 0 ? 0.0 : 1.0, 1e-12);
      for (int q = r + 1; q <= m; ++q) {
        // Row order[r] must not depend on a later (deeper or same-layer) node.
        ASSERT_EQ(L(order[r], order[q]), 0.0) << "case " << k;
      }
    }
    // Rows sum to zero; row 0 (a_0^y) is zero.
    EXPECT_LT(L.rowwise().sum().cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_EQ(L.row(0).cwiseAbs().sum(), 0.0);
  }
}

TEST(InfluenceGraphs, LateralLaplacianHasADoubleZeroAndEigenvaluesWithPositiveRealParts) {
  const int cases = mast::testing::property_cases(300);
  double largest_imaginary = 0;
  for (int k = 0; k < cases; ++k) {
    const Case c = random_case(k, 0.0);
    const std::vector<int> ids = modelled_ids(c.scene);
    const Eigen::MatrixXd L(lateral_laplacian(c.graphs, ids));
    const int m = static_cast<int>(ids.size());
    EXPECT_EQ(L.row(0).cwiseAbs().sum(), 0.0);
    EXPECT_EQ(L.row(m + 1).cwiseAbs().sum(), 0.0);
    EXPECT_LT(L.rowwise().sum().cwiseAbs().maxCoeff(), 1e-12);
    // The vehicles' block is where the non-zero eigenvalues live (the two edge rows are zero,
    // so the spectrum is {0, 0} plus the block's). Nonsingular with Re(lambda) > 0: the zero
    // eigenvalue is exactly double, as 7.3.3 states.
    const Eigen::MatrixXd block = L.block(1, 1, m, m);
    const Eigen::VectorXcd lambda = Eigen::EigenSolver<Eigen::MatrixXd>(block).eigenvalues();
    for (int r = 0; r < m; ++r) {
      EXPECT_GT(lambda(r).real(), 1e-9) << "case " << k;
      largest_imaginary = std::max(largest_imaginary, std::abs(lambda(r).imag()));
    }
    // Gershgorin: each row of the block has diagonal 1 and off-diagonal sum <= 1.
    for (int r = 0; r < m; ++r) EXPECT_LE(block.row(r).cwiseAbs().sum() - 1.0, 1.0 + 1e-12);
  }
  RecordProperty("largest_imaginary_part", std::to_string(largest_imaginary));
}

TEST(InfluenceGraphs, AVehicleWithoutAPathFromThePseudoLeaderIsAnError) {
  TrafficScene s;
  s.road.width = 12;
  Vehicle a, b;
  a.x = 3, a.y = 100;  // sees the leader
  b.x = 9, b.y = 0;    // far behind, alone in its (narrow, short) cone
  s.vehicles = {a, b};
  ConeOptions cones;
  cones.aov_y = 20 * M_PI / 180;
  cones.range_y = 50;
  InfluenceOptions o;
  o.leader_y = 110;
  const ConeGraphs g = cone_graphs(s, cones);
  const std::string e = mast::testing::error_of([&] { influence_graphs(s, g, cones, o); });
  EXPECT_NE(e.find("vehicle 1 (x = 9 m, y = 0 m) has no path from the pseudo-leader"), std::string::npos) << e;
  EXPECT_NE(e.find("range_y = 50"), std::string::npos) << e;
  o.free_vehicles = FreeVehicles::preferred_speed;
  const InfluenceGraphs ok = influence_graphs(s, g, cones, o);
  EXPECT_TRUE(ok.free[1]);
  EXPECT_TRUE(ok.y[1].empty());
  EXPECT_FALSE(ok.free[0]);
  ASSERT_EQ(ok.y[0].size(), 1u);
  EXPECT_EQ(ok.y[0][0].from, kPseudoLeader);
}

TEST(InfluenceGraphs, ACarFollowsTheUnmodelledTruckAheadUntilTheTruckOvertakesTheLeader) {
  TrafficScene s;
  s.road.width = 12;
  Vehicle car, truck, lead;
  car.x = 6, car.y = 0;
  truck.x = 6, truck.y = 30, truck.length = 10, truck.width = 2.5, truck.modelled = false;
  lead.x = 7, lead.y = 60;  // modelled, ahead of the truck: the truck follows it (layer 2)
  s.vehicles = {car, truck, lead};
  ConeOptions cones;
  InfluenceOptions o;
  o.leader_y = 70;
  InfluenceGraphs g = influence_graphs(s, cone_graphs(s, cones), cones, o);
  EXPECT_EQ(g.layer_y[2], 1);
  EXPECT_EQ(g.layer_y[1], 2);  // the truck stands in the layering
  EXPECT_EQ(g.layer_y[0], 3);
  ASSERT_EQ(g.y[0].size(), 1u);  // the car follows the truck, not the car the truck follows
  EXPECT_EQ(g.y[0][0].from, 1);
  EXPECT_TRUE(g.y[1].empty());  // no incoming edges into M-bar
  EXPECT_NEAR(unmodelled_weight(g, {0, 2})(0), 1.0, 1e-12);
  // Without the lead car the truck is layer 1 and the car sees the truck and a_0^y (both layer
  // 1 and 0: the truck, one layer up, is the only tight edge).
  s.vehicles = {car, truck};
  o.leader_y = 40;
  g = influence_graphs(s, cone_graphs(s, cones), cones, o);
  ASSERT_EQ(g.y[0].size(), 1u);
  EXPECT_EQ(g.y[0][0].from, 1);
  o.leader_y = 25;  // the truck has overtaken the pseudo-leader: it stops influencing
  g = influence_graphs(s, cone_graphs(s, cones), cones, o);
  ASSERT_EQ(g.y[0].size(), 1u);
  EXPECT_EQ(g.y[0][0].from, kPseudoLeader);
}

TEST(InfluenceGraphs, TwoAbreastSplitTheRoadInThirds) {
  // Lateral rest of (7.4): each vehicle at the weighted average of its left and right
  // neighbours; for two vehicles side by side: x_a = (0 + x_b)/2, x_b = (x_a + d)/2.
  TrafficScene s;
  s.road.width = 12;
  Vehicle a, b;
  a.x = 3, a.y = 0;
  b.x = 7, b.y = 0.5;
  s.vehicles = {a, b};
  ConeOptions cones;
  InfluenceOptions o;
  o.leader_y = 20;
  const InfluenceGraphs g = influence_graphs(s, cone_graphs(s, cones), cones, o);
  ASSERT_EQ(g.left[0].size(), 1u);
  EXPECT_EQ(g.left[0][0].from, kLeftEdge);
  ASSERT_EQ(g.right[0].size(), 1u);
  EXPECT_EQ(g.right[0][0].from, 1);
  ASSERT_EQ(g.left[1].size(), 1u);
  EXPECT_EQ(g.left[1][0].from, 0);
  EXPECT_EQ(g.right[1][0].from, kRightEdge);
  const Eigen::MatrixXd L(lateral_laplacian(g, {0, 1}));
  // Rest: L x = 0 with x_0 = 0, x_3 = 12.
  const Eigen::Matrix2d A = L.block(1, 1, 2, 2);
  const Eigen::Vector2d rhs = -L.block(1, 3, 2, 1) * 12.0;
  const Eigen::Vector2d x = A.lu().solve(rhs);
  EXPECT_NEAR(x(0), 4.0, 1e-12);
  EXPECT_NEAR(x(1), 8.0, 1e-12);
}
