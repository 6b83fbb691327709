// Footprint overlaps and separations: known depths and gaps, the scan along the road against
// every pair on random scenes, and the record a simulation keeps.
#include <gtest/gtest.h>

#include <random>

#include "mast/dynamics/traffic/footprint_overlaps.hpp"
#include "mast/dynamics/traffic/lane_less_simulation.hpp"
#include "mast/common/chunk_pool.hpp"
#include "mast/dynamics/traffic/random_traffic.hpp"
#include "tests/support/property_cases.hpp"

using namespace mast::dynamics::traffic;

namespace {

Vehicle at(double x, double y, double length = 4, double width = 2) {
  Vehicle v;
  v.x = x, v.y = y, v.length = length, v.width = width;
  return v;
}

TrafficScene two(const Vehicle& a, const Vehicle& b) {
  TrafficScene s;
  s.road.width = 12;
  s.vehicles = {a, b};
  return s;
}

}  // namespace

TEST(FootprintOverlaps, OverlapByAKnownDepthGivesThatDepth) {
  // Side by side, 0.25 m of lateral overlap and 3.5 m along the road: the depth is the smaller.
  SceneContacts c = footprint_contacts(two(at(3, 10), at(4.75, 10.5)));
  ASSERT_EQ(c.overlaps.size(), 1u);
  EXPECT_EQ(c.overlaps[0], (FootprintOverlap{0, 1, 0.25}));
  EXPECT_EQ(c.min_separation, 0);
  // Nose to tail, 0.625 m into the car ahead (mixed sizes: lengths 4 and 2, widths 2 and 1).
  c = footprint_contacts(two(at(6, 30, 2, 1), at(6.25, 27.625)));
  ASSERT_EQ(c.overlaps.size(), 1u);
  EXPECT_EQ(c.overlaps[0].a, 0);
  EXPECT_EQ(c.overlaps[0].b, 1);
  EXPECT_EQ(c.overlaps[0].depth, 0.625);
}

TEST(FootprintOverlaps, SeparatedFootprintsGiveTheExactGap) {
  // Beside each other: 1.5 m between the sides.
  SceneContacts c = footprint_contacts(two(at(2, 0), at(5.5, 1)));
  EXPECT_TRUE(c.overlaps.empty());
  EXPECT_EQ(c.min_separation, 1.5);
  EXPECT_EQ(c.closest_a, 0);
  EXPECT_EQ(c.closest_b, 1);
  // Behind each other: 2.25 m from front to rear.
  c = footprint_contacts(two(at(6, 10), at(6.5, 3.75)));
  EXPECT_EQ(c.min_separation, 2.25);
  // Diagonal: gaps 3 m and 4 m, distance between the nearest corners 5 m.
  c = footprint_contacts(two(at(1, 0), at(6, 8)));
  EXPECT_EQ(c.min_separation, 5);
  // Touching sides: no overlap, separation 0.
  c = footprint_contacts(two(at(1, 0), at(3, 1)));
  EXPECT_TRUE(c.overlaps.empty());
  EXPECT_EQ(c.min_separation, 0);
  // One vehicle: nothing to separate.
  TrafficScene one;
  one.vehicles = {at(1, 0)};
  EXPECT_EQ(footprint_contacts(one).min_separation, std::numeric_limits<double>::infinity());
  EXPECT_EQ(footprint_contacts(one).closest_a, -1);
}

TEST(FootprintOverlaps, ScanAlongTheRoadEqualsEveryPairOnRandomScenes) {
  const int cases = mast::testing::property_cases(200);
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> unit(0, 1);
  long overlapping = 0;
  std::vector<int> order;  // reused across scenes, as the simulation reuses it
  for (int c = 0; c < cases; ++c) {
    const int n = 2 + static_cast<int>(unit(rng) * 80);
    TrafficScene s;
    s.road.width = 12;
    const double length = 5 + unit(rng) * 3.0 * n;  // dense to sparse
    for (int i = 0; i < n; ++i) {
      const bool car = unit(rng) < 0.7;
      Vehicle v = at(0, length * unit(rng), car ? 4.5 : 2.0, car ? 1.8 : 0.8);
      v.x = v.width / 2 + (12 - v.width) * unit(rng);
      if (unit(rng) < 0.1 && i > 0) v.y = s.vehicles[static_cast<std::size_t>(i - 1)].y;  // ties in y
      s.vehicles.push_back(v);
    }
    SceneContacts scan;
    footprint_contacts(s, order, scan);
    const SceneContacts all = footprint_contacts_all_pairs(s);
    ASSERT_EQ(scan.overlaps, all.overlaps) << "scene " << c;
    ASSERT_EQ(scan.min_separation, all.min_separation) << "scene " << c;
    ASSERT_EQ(scan.closest_a, all.closest_a) << "scene " << c;
    ASSERT_EQ(scan.closest_b, all.closest_b) << "scene " << c;
    overlapping += static_cast<long>(all.overlaps.size());
  }
  EXPECT_GT(overlapping, cases);  // the scenes do overlap, often
}

// The scan split in chunks over threads finds the same overlaps, in the same order, and the same
// closest pair as the scan on one thread and as every pair (scenes large enough to be split).
TEST(FootprintOverlaps, ScanOnThreadsEqualsOneThreadAndEveryPair) {
  mast::common::ChunkPool pool(3);
  std::mt19937_64 rng(37);
  std::uniform_real_distribution<double> unit(0, 1);
  std::vector<int> order;
  for (int c = 0; c < 8; ++c) {
    const int n = 600 + static_cast<int>(unit(rng) * 1400);
    TrafficScene s;
    s.road.width = 12;
    const double length = (0.5 + unit(rng) * 4) * n;  // dense to sparse
    for (int i = 0; i < n; ++i) {
      const bool car = unit(rng) < 0.7;
      Vehicle v = at(0, length * unit(rng), car ? 4.5 : 2.0, car ? 1.8 : 0.8);
      v.x = v.width / 2 + (12 - v.width) * unit(rng);
      s.vehicles.push_back(v);
    }
    SceneContacts one, three;
    footprint_contacts(s, order, one);
    footprint_contacts(s, order, three, &pool);
    const SceneContacts all = footprint_contacts_all_pairs(s);
    ASSERT_FALSE(all.overlaps.empty()) << "scene " << c;
    ASSERT_EQ(three.overlaps, all.overlaps) << "scene " << c;
    ASSERT_EQ(one.overlaps, all.overlaps) << "scene " << c;
    ASSERT_EQ(three.min_separation, all.min_separation) << "scene " << c;
    ASSERT_EQ(three.closest_a, all.closest_a) << "scene " << c;
    ASSERT_EQ(three.closest_b, all.closest_b) << "scene " << c;
  }
}

TEST(FootprintOverlaps, RecordKeepsTheFirstTheDeepestAndTheClosest) {
  OverlapRecord r;
  SceneContacts c;
  c.min_separation = 0.5, c.closest_a = 2, c.closest_b = 3;
  r.add(0, c);
  EXPECT_EQ(r.events, 0);
  EXPECT_TRUE(std::isnan(r.first_t));
  c.overlaps = {{0, 1, 0.1}, {1, 4, 0.3}};
  c.min_separation = 0, c.closest_a = 0, c.closest_b = 1;
  r.add(0.1, c);
  c.overlaps = {{0, 1, 0.2}};
  r.add(0.2, c);
  EXPECT_EQ(r.instants, 3);
  EXPECT_EQ(r.events, 3);
  EXPECT_EQ(r.first_t, 0.1);
  EXPECT_EQ(r.first_a, 1);
  EXPECT_EQ(r.first_b, 4);
  EXPECT_EQ(r.max_depth, 0.3);
  EXPECT_EQ(r.max_depth_t, 0.1);
  EXPECT_EQ(r.min_separation, 0);
  EXPECT_EQ(r.min_separation_t, 0.1);
}

TEST(FootprintOverlaps, SimulationRecordsTheCollisionItDrivesInto) {
  // A car at 8 m/s 4 m behind an unmodelled car standing still, pseudo-leader far ahead: the
  // car follows the standing one (y'' = k_y (y_j - y_i - g_y) - b_y v_yi), an underdamped
  // spring that overshoots the 4 m of the footprints, so the footprints overlap for a while.
  TrafficScene s;
  s.road.width = 12;
  Vehicle stop = at(6, 8, 4, 2);
  stop.modelled = false;
  Vehicle car = at(6, 0, 4, 2);
  car.vy = 8;
  s.vehicles = {stop, car};
  LaneLessOptions o;
  o.cones.range_y = 1000;
  o.leader_y0 = 200;
  o.gains.v_y0 = 10;
  o.duration = 3;
  o.output_interval = o.step;  // a sample at every instant the record checks
  const LaneLessTrace trace = simulate_lane_less(s, {}, o);
  const OverlapRecord& r = trace.overlaps;
  ASSERT_EQ(r.instants, 31);  // t = 0, 0.1, ..., 3
  ASSERT_EQ(trace.samples.size(), 31u);
  OverlapRecord expected;
  for (const TrafficSample& sample : trace.samples)
    expected.add(sample.t, footprint_contacts_all_pairs(TrafficScene{s.road, sample.vehicles, {}}));
  EXPECT_GT(r.events, 3);
  EXPECT_EQ(r.events, expected.events);
  EXPECT_EQ(r.first_t, expected.first_t);
  EXPECT_EQ(r.first_a, 0);
  EXPECT_EQ(r.first_b, 1);
  EXPECT_EQ(r.max_depth, expected.max_depth);
  EXPECT_EQ(r.max_depth_t, expected.max_depth_t);
  EXPECT_EQ(r.min_separation, 0);
  // The spring e = y_j - y_i - g_y, e(0) = 3 m, e'(0) = -8 m/s, reaches e = -1.835 m near
  // t = 1.6 s: 0.835 m into the standing car (closed form; the instants are 0.1 s apart).
  EXPECT_NEAR(r.max_depth, 0.835, 0.01);
  EXPECT_NEAR(r.max_depth_t, 1.6, 0.1);
  // The depth is the overlap along the road (less than the full 2 m across).
  const TrafficSample& deepest = trace.samples[static_cast<std::size_t>(std::lround(r.max_depth_t / o.step))];
  EXPECT_DOUBLE_EQ(r.max_depth, 4 - (deepest.vehicles[0].y - deepest.vehicles[1].y));
}
