// Visibility cones: the indexed builders (sorted, Kd-tree) against the all-pairs builder on
// random scenarios, exact touching at a cone corner, and the validation of bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "mast/dynamics/traffic/random_traffic.hpp"
#include "mast/dynamics/traffic/visibility_cones.hpp"
#include "tests/support/error_of.hpp"
#include "tests/support/property_cases.hpp"

using namespace mast::dynamics::traffic;

namespace {

double cross(double ax, double ay, double bx, double by) { return ax * by - ay * bx; }

/// Rough (floating-point) count of footprint corners on each side of the triangle's edges: a
/// footprint "straddles" a cone when it has corners both inside and outside. Only used to show
/// that the random scenarios exercise such cases.
bool straddles(const ConeTriangle& c, const Vehicle& v) {
  int inside = 0;
  const double xs[4] = {v.left(), v.right(), v.right(), v.left()};
  const double ys[4] = {v.rear(), v.rear(), v.front(), v.front()};
  for (int q = 0; q < 4; ++q) {
    double s[3];
    for (int e = 0; e < 3; ++e) {
      const int f = (e + 1) % 3;
      s[e] = cross(c.x[f] - c.x[e], c.y[f] - c.y[e], xs[q] - c.x[e], ys[q] - c.y[e]);
    }
    const bool in = (s[0] >= 0 && s[1] >= 0 && s[2] >= 0) || (s[0] <= 0 && s[1] <= 0 && s[2] <= 0);
    inside += in;
  }
  return inside > 0 && inside < 4;
}

TrafficScene scenario(std::mt19937_64& rng, int index) {
  std::uniform_real_distribution<double> unit(0, 1);
  const int n = 2 + static_cast<int>(unit(rng) * 60);
  VehicleMix mix;
  mix.car_share = unit(rng);
  TrafficScene s = random_scene(n, 20 + 4.0 * n + unit(rng) * 200, 12, mix, 0.05, 5, 15,
                                static_cast<std::uint64_t>(1000 + index));
  for (Vehicle& v : s.vehicles) v.modelled = unit(rng) < 0.8;
  return s;
}

}  // namespace

TEST(VisibilityCones, IndexedGraphsEqualBruteForceOnRandomScenarios) {
  // At least 1,000 scenarios; MAST_CONE_CASES may raise it.
  const int cases = std::max(1000, mast::testing::property_cases("MAST_CONE_CASES", 1000));
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(0, 1);
  long edges = 0, straddling = 0;
  for (int c = 0; c < cases; ++c) {
    const TrafficScene s = scenario(rng, c);
    ConeOptions o;
    o.aov_y = (5 + unit(rng) * 170) * M_PI / 180;
    o.aov_x = (5 + unit(rng) * 170) * M_PI / 180;
    if (unit(rng) < 0.5) o.range_y = 5 + unit(rng) * 80;
    if (unit(rng) < 0.3) o.range_x = 0.5 + unit(rng) * 10;
    const ConeGraphs brute = cone_graphs_brute_force(s, o);
    for (ConeSearch search : {ConeSearch::sorted_y, ConeSearch::kd_tree}) {
      const ConeGraphs fast = cone_graphs(s, o, search);  // the same lists in the same order
      ASSERT_EQ(fast.ahead, brute.ahead) << "scenario " << c;
      ASSERT_EQ(fast.left, brute.left) << "scenario " << c;
      ASSERT_EQ(fast.right, brute.right) << "scenario " << c;
    }
    double farthest = -1e300;
    for (const Vehicle& v : s.vehicles) farthest = std::max(farthest, v.front());
    for (int i = 0; i < s.size(); ++i) {
      edges += static_cast<long>(brute.ahead[i].size() + brute.left[i].size() + brute.right[i].size());
      for (int j : brute.ahead[i])
        straddling += straddles(cone_triangle(s, i, ConeSide::ahead, o, farthest), s.vehicles[j]);
    }
  }
  // The scenarios are not trivial: many edges, and footprints cut by a cone edge among them.
  EXPECT_GT(edges, 20 * cases);
  EXPECT_GT(straddling, cases);
}

TEST(VisibilityCones, FootprintTouchingTheConeCornerCountsAndOneUlpBeyondDoesNot) {
  TrafficScene s;
  s.road.width = 12;
  Vehicle driver;
  driver.x = 6, driver.y = 0, driver.length = 4, driver.width = 2;
  s.vehicles.push_back(driver);
  ConeOptions o;
  o.aov_y = 50 * M_PI / 180;
  o.range_y = 8;  // the far right corner is near x = 9.7, inside the road
  // Depth = the range (the other vehicle's front will be farther than the range).
  const ConeTriangle c = cone_triangle(s, 0, ConeSide::ahead, o, 1e6);
  // Corner 2 is the far right corner: a footprint whose rear-left corner sits exactly on it.
  Vehicle other;
  other.length = 4, other.width = 2;
  other.x = c.x[2] + 1;  // left side at c.x[2] (exact: 1 and the half-width are exact)
  other.y = c.y[2] + 2;  // rear at c.y[2]
  ASSERT_EQ(other.left(), c.x[2]);
  ASSERT_EQ(other.rear(), c.y[2]);
  s.vehicles.push_back(other);
  EXPECT_EQ(cone_graphs(s, o).ahead[0], std::vector<int>{1});
  EXPECT_EQ(cone_graphs(s, o, ConeSearch::kd_tree).ahead[0], std::vector<int>{1});
  EXPECT_EQ(cone_graphs_brute_force(s, o).ahead[0], std::vector<int>{1});
  // Shift it right by one ulp of its left side: now it misses the triangle.
  s.vehicles[1].x = std::nextafter(c.x[2], 1e9) + 1;
  ASSERT_GT(s.vehicles[1].left(), c.x[2]);
  EXPECT_TRUE(cone_graphs(s, o).ahead[0].empty());
  EXPECT_TRUE(cone_graphs(s, o, ConeSearch::kd_tree).ahead[0].empty());
  EXPECT_TRUE(cone_graphs_brute_force(s, o).ahead[0].empty());
}

TEST(VisibilityCones, AheadLeftAndRightSeeTheRightVehicles) {
  TrafficScene s;
  s.road.width = 12;
  auto add = [&](double x, double y) {
    Vehicle v;
    v.x = x, v.y = y;
    s.vehicles.push_back(v);
  };
  add(6, 0);    // 0: the driver
  add(6, 20);   // 1: straight ahead
  add(6, -20);  // 2: behind
  add(2, 0);    // 3: to the left
  add(10, 1);   // 4: to the right
  add(1, 12);   // 5: ahead, far to the left: outside a 30-degree cone, inside 120 degrees
  ConeOptions o;
  o.aov_y = 30 * M_PI / 180;
  o.aov_x = 60 * M_PI / 180;
  const ConeGraphs g = cone_graphs(s, o);
  EXPECT_EQ(g.ahead[0], std::vector<int>{1});  // single entries: order does not matter
  EXPECT_EQ(g.left[0], std::vector<int>{3});
  EXPECT_EQ(g.right[0], std::vector<int>{4});
  for (int seen : {0, 1})  // the one behind sees both ahead of it
    EXPECT_NE(std::find(g.ahead[2].begin(), g.ahead[2].end(), seen), g.ahead[2].end());
  o.aov_y = 120 * M_PI / 180;
  std::vector<int> wide = cone_graphs(s, o).ahead[0];
  std::sort(wide.begin(), wide.end());
  EXPECT_EQ(wide, (std::vector<int>{1, 5}));
}

TEST(VisibilityCones, BadInputFailsWithTheQuantityAndTheLimit) {
  TrafficScene s;
  s.road.width = 12;
  Vehicle v;
  v.x = 6, v.y = 0;
  s.vehicles.push_back(v);
  ConeOptions o;
  o.aov_y = M_PI;  // 180 degrees
  EXPECT_NE(mast::testing::error_of([&] { cone_graphs(s, o); }).find("aov_y = 180 degrees must be in (0, 180)"),
            std::string::npos);
  o = ConeOptions{};
  o.aov_x = 200 * M_PI / 180;
  EXPECT_NE(mast::testing::error_of([&] { cone_graphs(s, o); }).find("aov_x"), std::string::npos);
  o = ConeOptions{};
  o.range_y = -1;
  EXPECT_NE(mast::testing::error_of([&] { cone_graphs(s, o); }).find("range_y = -1"), std::string::npos);
  o = ConeOptions{};
  s.vehicles[0].width = -1.8;
  EXPECT_NE(mast::testing::error_of([&] { cone_graphs(s, o); }).find("vehicle 0: width = -1.8 m must be > 0"),
            std::string::npos);
  s.vehicles[0].width = 1.8;
  s.vehicles[0].x = 11.5;
  // Inputs must be on the road (during a simulation the cones accept a footprint over an edge).
  EXPECT_EQ(cone_graphs(s, o).ahead.size(), 1u);
  const std::string outside = mast::testing::error_of([&] { validate_scene(s); });
  EXPECT_NE(outside.find("vehicle 0: x = 11.5"), std::string::npos) << outside;
  EXPECT_NE(outside.find("outside the road"), std::string::npos) << outside;
  s.road.width = 0;
  EXPECT_NE(mast::testing::error_of([&] { cone_graphs(s, o); }).find("road width = 0"), std::string::npos);
  s.road.width = 12;
  s.vehicles[0].x = 6;
  // cut_front (a road segment's whole-road front) may not lie behind the scene's own front.
  o.cut_front = 1;  // the vehicle's front is at 2.25 m
  EXPECT_NE(mast::testing::error_of([&] { cone_graphs(s, o); }).find("cut_front = 1 m is behind the scene's largest front, 2.25 m"),
            std::string::npos);
  o.cut_front = std::numeric_limits<double>::infinity();
  EXPECT_NE(mast::testing::error_of([&] { cone_graphs(s, o); }).find("cut_front = inf m must be finite"), std::string::npos);
  o.cut_front = 2.25;
  EXPECT_EQ(cone_graphs(s, o).ahead.size(), 1u);
}
