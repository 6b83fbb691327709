// Verlet lists of the cone candidates: the graphs equal those built from scratch at every step
// of random motions (any angles and ranges, lateral drifts, overtaking), the lists are reused
// between rebuilds, and a simulation with a skin is the simulation without one.
#include <gtest/gtest.h>

#include <random>

#include "mast/common/chunk_pool.hpp"
#include "mast/dynamics/traffic/lane_less_simulation.hpp"
#include "mast/dynamics/traffic/random_traffic.hpp"
#include "tests/support/property_cases.hpp"

using namespace mast::dynamics::traffic;

namespace {

void expect_equal(const ConeGraphs& a, const ConeGraphs& b, int scene, int step) {
  ASSERT_EQ(a.ahead, b.ahead) << "scene " << scene << " step " << step;
  ASSERT_EQ(a.left, b.left) << "scene " << scene << " step " << step;
  ASSERT_EQ(a.right, b.right) << "scene " << scene << " step " << step;
}

}  // namespace

TEST(ConeVerletLists, GraphsEqualTheBuildFromScratchAtEveryStepOfRandomMotions) {
  const int scenes = mast::testing::property_cases(60);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(0, 1);
  long rebuilds = 0, reuses = 0, edges = 0;
  for (int c = 0; c < scenes; ++c) {
    const int n = 2 + static_cast<int>(unit(rng) * 60);
    // Speeds 8-12 m/s: up to 0.4 m per step between two vehicles, so overtaking happens and the
    // lists are rebuilt every few steps.
    TrafficScene s = random_scene(n, 20 + 4.0 * n + unit(rng) * 100, 12, VehicleMix{}, 0.05, 8, 12,
                                  static_cast<std::uint64_t>(300 + c));
    std::vector<double> vx(static_cast<std::size_t>(n));
    for (double& v : vx) v = 2 * (unit(rng) - 0.5);  // m/s, lateral drifts
    ConeOptions o;
    o.aov_y = (5 + unit(rng) * 170) * M_PI / 180;
    o.aov_x = (5 + unit(rng) * 170) * M_PI / 180;
    if (unit(rng) < 0.5) o.range_y = 5 + unit(rng) * 80;
    if (unit(rng) < 0.3) o.range_x = 0.5 + unit(rng) * 10;
    ConeCandidates lists;
    lists.skin = 0.5 + unit(rng) * 3;
    ConeGraphs verlet, scratch;
    const double dt = 0.1;
    for (int step = 0; step < 100; ++step) {
      cone_graphs(s, o, lists, verlet);
      cone_graphs(s, o, ConeSearch::sorted_y, scratch);
      expect_equal(verlet, scratch, c, step);
      for (int i = 0; i < n; ++i) edges += static_cast<long>(scratch.ahead[static_cast<std::size_t>(i)].size());
      for (std::size_t i = 0; i < s.vehicles.size(); ++i) {  // move: overtaking and drifting
        Vehicle& v = s.vehicles[i];
        v.y += v.vy * dt;
        v.x += vx[i] * dt;
        if (v.left() < 0 || v.right() > s.road.width) vx[i] = -vx[i];
      }
    }
    rebuilds += lists.rebuilds;
    reuses += lists.reuses;
    EXPECT_EQ(lists.rebuilds + lists.reuses, 100);
  }
  EXPECT_GT(rebuilds, scenes);  // the motion does invalidate the lists
  EXPECT_GT(reuses, rebuilds);  // and they are kept most of the time
  EXPECT_GT(edges, 1000L * scenes);
}

TEST(ConeVerletLists, ThreadsAndAChangedSceneGiveTheSameGraphs) {
  mast::common::ChunkPool pool(3);
  TrafficScene s = grid_scene(900, 1800, 12, 3, VehicleMix{}, 0.5, 10, 3);
  ConeOptions o;
  o.range_y = 30;
  ConeCandidates lists;
  lists.skin = 1;
  ConeGraphs verlet, scratch;
  for (int step = 0; step < 20; ++step) {
    cone_graphs(s, o, lists, verlet, &pool);
    cone_graphs(s, o, ConeSearch::sorted_y, scratch);
    expect_equal(verlet, scratch, 0, step);
    for (std::size_t i = 0; i < s.vehicles.size(); ++i) s.vehicles[i].y += (i % 7 == 0 ? 1.2 : 1.0);
  }
  EXPECT_GT(lists.reuses, 0);
  EXPECT_GT(lists.rebuilds, 1);
  // Fewer vehicles, larger ones, other options: rebuilt, still equal.
  s.vehicles.resize(600);
  cone_graphs(s, o, lists, verlet, &pool);
  expect_equal(verlet, cone_graphs(s, o), 1, 0);
  for (Vehicle& v : s.vehicles) v.length *= 1.3;
  cone_graphs(s, o, lists, verlet, &pool);
  expect_equal(verlet, cone_graphs(s, o), 2, 0);
  o.aov_x = 150 * M_PI / 180;
  cone_graphs(s, o, lists, verlet, &pool);
  expect_equal(verlet, cone_graphs(s, o), 3, 0);
  lists.skin = 0;
  EXPECT_THROW(cone_graphs(s, o, lists, verlet), std::invalid_argument);
}

TEST(ConeVerletLists, SimulationWithASkinIsTheSimulationWithout) {
  TrafficScene s = random_scene(40, 400, 12, VehicleMix{}, 0.3, 9, 11, 77);
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> unit(0, 1);
  for (Vehicle& v : s.vehicles) {
    v.vx = unit(rng) - 0.5;
    v.modelled = unit(rng) < 0.85;
  }
  LaneLessOptions o;
  o.cones.aov_y = 40 * M_PI / 180;
  o.cones.range_y = 60;
  o.free_vehicles = FreeVehicles::preferred_speed;
  o.gains.m = 0.3;
  o.duration = 20;
  o.keep_graphs = true;
  const LaneLessTrace scratch = simulate_lane_less(s, {}, o);
  o.cone_skin = 1;
  const LaneLessTrace verlet = simulate_lane_less(s, {}, o);
  ASSERT_EQ(scratch.samples.size(), verlet.samples.size());
  for (std::size_t k = 0; k < scratch.samples.size(); ++k)
    for (std::size_t i = 0; i < s.vehicles.size(); ++i) {
      ASSERT_EQ(scratch.samples[k].vehicles[i].x, verlet.samples[k].vehicles[i].x);
      ASSERT_EQ(scratch.samples[k].vehicles[i].y, verlet.samples[k].vehicles[i].y);
      ASSERT_EQ(scratch.samples[k].vehicles[i].vy, verlet.samples[k].vehicles[i].vy);
    }
  ASSERT_EQ(scratch.graphs.size(), verlet.graphs.size());
  for (std::size_t k = 0; k < scratch.graphs.size(); ++k) {
    EXPECT_EQ(scratch.graphs[k].y, verlet.graphs[k].y);
    EXPECT_EQ(scratch.graphs[k].left, verlet.graphs[k].left);
    EXPECT_EQ(scratch.graphs[k].right, verlet.graphs[k].right);
  }
  EXPECT_GT(scratch.switches.size(), 2u);
  EXPECT_EQ(scratch.cone_list_rebuilds, 0);
  // Cars catching up at twice the speed of others move more than s/2 per step relative to the
  // mean: here the lists are rebuilt at most steps; the equality above is the point.
  EXPECT_GT(verlet.cone_list_rebuilds, 0);
  EXPECT_LE(verlet.cone_list_rebuilds, verlet.updates);
}

// Rule (ii) on its own: nobody moves, so rule (i) keeps the lists, but a vehicle beyond the
// driver's grown box grows until its rear enters the driver's cone. Only the query box's
// growth (the largest half length is part of it) can tell that the lists are stale.
TEST(ConeVerletLists, AQueryBoxThatGrowsRebuildsTheListsWhenNobodyMoves) {
  TrafficScene s;
  s.road.width = 8;
  Vehicle driver;
  driver.x = 4, driver.y = 0;  // front at 2.25 m: the 30 m cone ahead reaches y = 32.25 m
  Vehicle far = driver;
  far.y = 36;  // rear at 33.75 m, centre beyond the box grown by the skin (34.5 + 1 m)
  s.vehicles = {driver, far};
  ConeOptions o;
  o.range_y = 30;
  ConeCandidates lists;
  lists.skin = 1;
  ConeGraphs verlet;
  cone_graphs(s, o, lists, verlet);
  EXPECT_TRUE(verlet.ahead[0].empty());
  s.vehicles[1].length = 12;  // rear at 30 m: inside the cone; no centre has moved
  cone_graphs(s, o, lists, verlet);
  EXPECT_EQ(verlet.ahead[0], std::vector<int>{1});
  expect_equal(verlet, cone_graphs(s, o), 0, 1);
  EXPECT_EQ(lists.rebuilds, 2);
  EXPECT_EQ(lists.reuses, 0);
}
