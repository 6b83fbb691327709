// The lane-less simulation and its cone graphs on several threads give the run of one thread,
// bit for bit: each driver's cones and each vehicle's rows of the model are computed alone and
// written into their own slots.
#include <gtest/gtest.h>

#include <random>

#include "mast/common/chunk_pool.hpp"
#include "mast/dynamics/traffic/lane_less_simulation.hpp"
#include "mast/dynamics/traffic/random_traffic.hpp"
#include "tests/support/moving_traffic.hpp"

using namespace mast::dynamics::traffic;

namespace {

/// 900 vehicles, a tenth unmodelled.
TrafficScene moving_scene(std::uint64_t seed) {
  mast::testing::MovingTraffic m;
  m.modelled_share = 0.9;
  return mast::testing::moving_scene(seed, m);
}

LaneLessOptions options(int threads) {
  LaneLessOptions o = mast::testing::moving_options(threads);
  o.keep_graphs = true;
  return o;
}

void expect_same_graphs(const InfluenceGraphs& a, const InfluenceGraphs& b, std::size_t k) {
  EXPECT_EQ(a.layer_y, b.layer_y) << "graph " << k;
  EXPECT_EQ(a.layer_left, b.layer_left) << "graph " << k;
  EXPECT_EQ(a.layer_right, b.layer_right) << "graph " << k;
  EXPECT_EQ(a.y, b.y) << "graph " << k;  // ids and weights (doubles) compared exactly
  EXPECT_EQ(a.left, b.left) << "graph " << k;
  EXPECT_EQ(a.right, b.right) << "graph " << k;
  EXPECT_EQ(a.free, b.free) << "graph " << k;
}

}  // namespace

TEST(LaneLessThreads, ConeGraphsOnThreeThreadsEqualOneThread) {
  mast::common::ChunkPool pool(3);
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const TrafficScene s = moving_scene(seed);
    ConeOptions o = options(1).cones;
    if (seed % 2 == 0) o.range_y = std::numeric_limits<double>::infinity();  // the cones reach far
    for (ConeSearch search : {ConeSearch::sorted_y, ConeSearch::kd_tree}) {
      ConeGraphs one, three;
      cone_graphs(s, o, search, one);
      cone_graphs(s, o, search, three, &pool);
      EXPECT_EQ(one.ahead, three.ahead) << "seed " << seed;
      EXPECT_EQ(one.left, three.left) << "seed " << seed;
      EXPECT_EQ(one.right, three.right) << "seed " << seed;
    }
  }
}

TEST(LaneLessThreads, SimulationOnThreeThreadsEqualsOneThreadBitForBit) {
  for (double skin : {0.0, 1.5}) {
    const TrafficScene s = moving_scene(11);
    LaneLessOptions o1 = options(1), o3 = options(3);
    o1.cone_skin = o3.cone_skin = skin;
    const LaneLessTrace one = simulate_lane_less(s, {}, o1);
    const LaneLessTrace three = simulate_lane_less(s, {}, o3);
    EXPECT_EQ(one.threads, 1);
    EXPECT_EQ(three.threads, 3);
    ASSERT_EQ(one.samples.size(), three.samples.size());
    for (std::size_t k = 0; k < one.samples.size(); ++k) {
      ASSERT_EQ(one.samples[k].t, three.samples[k].t);
      for (std::size_t i = 0; i < one.samples[k].vehicles.size(); ++i) {
        const Vehicle& a = one.samples[k].vehicles[i];
        const Vehicle& b = three.samples[k].vehicles[i];
        ASSERT_EQ(a.x, b.x) << "sample " << k << " vehicle " << i;
        ASSERT_EQ(a.y, b.y) << "sample " << k << " vehicle " << i;
        ASSERT_EQ(a.vx, b.vx) << "sample " << k << " vehicle " << i;
        ASSERT_EQ(a.vy, b.vy) << "sample " << k << " vehicle " << i;
      }
    }
    // The graphs switched during the run, identically.
    EXPECT_GT(one.switches.size(), 3u);
    ASSERT_EQ(one.graphs.size(), three.graphs.size());
    for (std::size_t k = 0; k < one.graphs.size(); ++k) expect_same_graphs(one.graphs[k], three.graphs[k], k);
    ASSERT_EQ(one.switches.size(), three.switches.size());
    for (std::size_t k = 0; k < one.switches.size(); ++k) EXPECT_EQ(one.switches[k].changed, three.switches[k].changed);
    EXPECT_EQ(one.overlaps.events, three.overlaps.events);
    EXPECT_EQ(one.overlaps.min_separation, three.overlaps.min_separation);
  }
}
