// The road cut into segments (lane_less_segments.hpp) gives the one-rank run, bit for bit:
// samples of every vehicle, graph switches and the overlap record, with 2 and 3 segments on
// threads (the MPI ranks are tested through `mast traffic-scale` in
// tests/experiments/test_traffic_scale_command.cpp).
#include <gtest/gtest.h>

#include <exception>
#include <random>

#include "mast/dynamics/traffic/lane_less_segments.hpp"
#include "mast/dynamics/traffic/random_traffic.hpp"
#include "tests/support/error_of.hpp"
#include "tests/support/has_substr.hpp"
#include "tests/support/moving_traffic.hpp"
#include "tests/support/thread_segment_links.hpp"

using namespace mast::dynamics::traffic;

namespace {

/// 900 vehicles three abreast on 1,950 m at 4-16 m/s with lateral drifts: vehicles overtake,
/// cross the cuts and switch graphs.
TrafficScene moving_scene(std::uint64_t seed) {
  mast::testing::MovingTraffic m;
  m.speed_min = 4, m.speed_span = 12;
  return mast::testing::moving_scene(seed, m);
}

/// 4 s, a sample every 0.5 s, one thread.
LaneLessOptions options() {
  LaneLessOptions o = mast::testing::moving_options(1);
  o.duration = 4;
  o.output_interval = 0.5;
  return o;
}

struct SegmentRun {
  std::vector<LaneLessSegmentsResult> ranks;
  std::vector<std::string> errors;  // per rank, empty when it finished
};

SegmentRun run_segments(const TrafficScene& scene, const LaneLessOptions& o, int ranks) {
  SegmentRun run;
  run.ranks.resize(static_cast<std::size_t>(ranks));
  run.errors.resize(static_cast<std::size_t>(ranks));
  mast::testing::ThreadSegmentLinks links(ranks);
  links.run([&](SegmentLink& link) {
    const auto r = static_cast<std::size_t>(link.rank());
    try {
      run.ranks[r] = simulate_lane_less_segments(scene, o, link);
    } catch (const std::exception& e) {
      run.errors[r] = e.what();
    }
  });
  return run;
}

void expect_same_trace(const LaneLessTrace& one, const LaneLessTrace& cut) {
  ASSERT_EQ(one.samples.size(), cut.samples.size());
  for (std::size_t k = 0; k < one.samples.size(); ++k) {
    EXPECT_EQ(one.samples[k].t, cut.samples[k].t);
    EXPECT_EQ(one.samples[k].leader_y, cut.samples[k].leader_y);
    ASSERT_EQ(one.samples[k].vehicles.size(), cut.samples[k].vehicles.size());
    for (std::size_t i = 0; i < one.samples[k].vehicles.size(); ++i) {
      const Vehicle &a = one.samples[k].vehicles[i], &b = cut.samples[k].vehicles[i];
      ASSERT_TRUE(a.x == b.x && a.y == b.y && a.vx == b.vx && a.vy == b.vy)
          << "vehicle " << i << " at t = " << one.samples[k].t << ": (x, y, vx, vy) = (" << a.x << ", " << a.y
          << ", " << a.vx << ", " << a.vy << ") against (" << b.x << ", " << b.y << ", " << b.vx << ", " << b.vy << ")";
    }
  }
  ASSERT_EQ(one.switches.size(), cut.switches.size());
  for (std::size_t k = 0; k < one.switches.size(); ++k) {
    EXPECT_EQ(one.switches[k].t, cut.switches[k].t);
    EXPECT_EQ(one.switches[k].changed, cut.switches[k].changed) << "switch at t = " << one.switches[k].t;
  }
  EXPECT_EQ(one.interval_start, cut.interval_start);
  EXPECT_EQ(one.updates, cut.updates);
  EXPECT_EQ(one.vehicle_updates, cut.vehicle_updates);
  EXPECT_EQ(one.max_off_road, cut.max_off_road);
  const OverlapRecord &a = one.overlaps, &b = cut.overlaps;
  EXPECT_EQ(a.events, b.events);
  EXPECT_EQ(a.instants, b.instants);
  EXPECT_TRUE(a.first_t == b.first_t || (std::isnan(a.first_t) && std::isnan(b.first_t)));
  EXPECT_EQ(std::tie(a.first_a, a.first_b, a.max_depth), std::tie(b.first_a, b.first_b, b.max_depth));
  EXPECT_EQ(std::tie(a.max_depth_a, a.max_depth_b), std::tie(b.max_depth_a, b.max_depth_b));
  EXPECT_EQ(std::tie(a.min_separation, a.min_separation_t, a.min_separation_a, a.min_separation_b),
            std::tie(b.min_separation, b.min_separation_t, b.min_separation_a, b.min_separation_b));
}

}  // namespace

TEST(LaneLessSegments, TwoAndThreeSegmentsGiveTheOneRankRunBitForBit) {
  for (std::uint64_t seed : {1u, 2u}) {
    const TrafficScene scene = moving_scene(seed);
    const LaneLessOptions o = options();
    const LaneLessTrace one = simulate_lane_less(scene, {}, o);
    ASSERT_GT(one.switches.size(), 10u) << "the scene must switch graphs";
    for (int ranks : {1, 2, 3}) {
      SCOPED_TRACE("seed " + std::to_string(seed) + ", " + std::to_string(ranks) + " segments");
      const SegmentRun run = run_segments(scene, o, ranks);
      for (const std::string& e : run.errors) ASSERT_EQ(e, "");
      expect_same_trace(one, run.ranks[0].trace);
      ASSERT_EQ(run.ranks[0].per_rank.size(), static_cast<std::size_t>(ranks));
      long owned = 0, migrated = 0, ghosts = 0, rounds = 0;
      for (const SegmentTraffic& t : run.ranks[0].per_rank) {
        owned += t.owned_end, migrated += t.migrated_in, ghosts += t.ghosts;
        rounds = std::max(rounds, t.layer_rounds);
      }
      EXPECT_EQ(owned, scene.size());  // every vehicle owned by one rank at the end
      if (ranks > 1) {
        // The test means something only when vehicles cross the cuts and the halo is used.
        EXPECT_GT(migrated, 0);
        EXPECT_GT(ghosts, 0);
        EXPECT_GE(rounds, one.updates + 1);  // at least one round per update
      }
    }
  }
}

TEST(LaneLessSegments, ThreadsInsideEachSegmentGiveTheSameRun) {
  // 2 segments of 1,500 vehicles, each on a pool of 2 threads (the pool needs 512 per rank).
  mast::testing::MovingTraffic m;
  m.vehicles = 3000;
  const TrafficScene scene = mast::testing::moving_scene(5, m);
  LaneLessOptions o = options();
  o.duration = 1;
  const LaneLessTrace one = simulate_lane_less(scene, {}, o);
  o.threads = 2;
  const SegmentRun run = run_segments(scene, o, 2);
  for (const std::string& e : run.errors) ASSERT_EQ(e, "");
  EXPECT_EQ(run.ranks[0].trace.threads, 2);
  expect_same_trace(one, run.ranks[0].trace);
}

TEST(LaneLessSegments, OptionsItCannotHonourFailOnEveryRankWithTheirName) {
  const TrafficScene scene = moving_scene(3);
  auto expect_error = [&](const LaneLessOptions& o, const TrafficScene& s, int ranks, const std::string& what) {
    const SegmentRun run = run_segments(s, o, ranks);
    for (const std::string& e : run.errors) EXPECT_PRED_FORMAT2(mast::testing::HasSubstr, e, what);
  };
  LaneLessOptions o = options();
  o.cones.range_y = std::numeric_limits<double>::infinity();
  expect_error(o, scene, 2, "range_y must be finite");
  o = options();
  o.free_vehicles = FreeVehicles::error;
  expect_error(o, scene, 2, "free_vehicles must be preferred_speed");
  o = options();
  o.min_hold = 0.5;
  expect_error(o, scene, 2, "min_hold must be 0");
  o = options();
  o.cone_skin = 1;
  expect_error(o, scene, 2, "cone_skin must be 0");
  TrafficScene unmodelled = scene;
  unmodelled.vehicles[7].modelled = false;
  expect_error(options(), unmodelled, 2, "vehicle 7 is unmodelled");
  // 45 vehicles on 100 m: the middle one of 3 segments is about 33 m, below the halo (35.5 m)
  // + the longest vehicle (4.5 m).
  TrafficScene short_road = grid_scene(45, 100, 12, 3, VehicleMix{}, 0.5, 10, 1);
  expect_error(options(), short_road, 3, "segment 1 of 3 is");
  // Three fronts tied where the cut falls: they all go ahead of it, the segment behind owns none.
  TrafficScene tied;
  for (int i = 0; i < 4; ++i) {
    Vehicle v;
    v.x = 2 + 4 * (i % 3), v.y = i < 3 ? 0 : 50, v.vy = 10;
    tied.vehicles.push_back(v);
  }
  expect_error(options(), tied, 2, "segment 0 of 2 owns no vehicle at t = 0: the fronts tie at y = 2.25 m");
}

TEST(LaneLessSegments, AVehicleThatJumpsAWholeSegmentStopsEveryRank) {
  // 3 segments of about 217 m; vehicle 0, at the back at 3 km/s, crosses the middle one within
  // an update of 1 s (the model brakes it to about a third of that distance).
  TrafficScene scene = grid_scene(300, 6.5 * 100, 12, 3, VehicleMix{}, 0.5, 10, 2);
  scene.vehicles[0].vy = 3000;
  LaneLessOptions o = options();
  o.step = 1;
  o.output_interval = 1;
  o.duration = 3;
  const SegmentRun run = run_segments(scene, o, 3);
  int named = 0;
  for (const std::string& e : run.errors) {
    EXPECT_NE(e, "");
    named += e.find("vehicle 0 (front at y = ") != std::string::npos && e.find("crossed a whole segment") != std::string::npos;
  }
  EXPECT_EQ(named, 1);  // the rank that received it names it; the others say another rank failed
}

TEST(LaneLessSegments, AFootprintFarOffTheRoadStopsEveryRankNamingIt) {
  // 20 m across the road in one update of 0.1 s: beyond the edge by more than the widest
  // vehicle, where the halo no longer covers the side cones.
  TrafficScene scene = moving_scene(3);
  scene.vehicles[5].vx = 200;
  const SegmentRun run = run_segments(scene, options(), 2);
  int named = 0;
  for (const std::string& e : run.errors) {
    EXPECT_NE(e, "");
    named += e.find("vehicle 5's footprint reaches") != std::string::npos;
  }
  EXPECT_GE(named, 1);  // the ranks that hold it; any other says another rank failed
}

TEST(LaneLessSegments, ACycleInsideASegmentIsReportedWithTheWholeScenesIds) {
  // 60 vehicles on 400 m (the cut near y = 200 m) and two cars with the same sides overlapping
  // at y = 350 m, ids 60 and 61: the back segment does not hold them, and the front segment's
  // scene holds about half the vehicles, so its own indices of the two are far below 60, yet
  // its error is the one-rank run's, ids and all.
  TrafficScene scene = grid_scene(60, 400, 12, 3, VehicleMix{}, 0.5, 10, 1);
  for (double y : {350.0, 351.0}) {
    Vehicle v;
    v.x = 6, v.y = y, v.vy = 10;
    scene.vehicles.push_back(v);
  }
  const LaneLessOptions o = options();
  const std::string one = mast::testing::error_of([&] { simulate_lane_less(scene, {}, o); });
  ASSERT_PRED_FORMAT2(mast::testing::HasSubstr, one, "lie on a cycle of cone edges");
  const std::string cause = one.substr(one.find("influence graph"));
  const SegmentRun run = run_segments(scene, o, 2);
  EXPECT_PRED_FORMAT2(mast::testing::HasSubstr, run.errors[0], "another rank failed");
  EXPECT_PRED_FORMAT2(mast::testing::HasSubstr, run.errors[1], cause);
}

TEST(LaneLessSegments, ACycleAcrossACutIsAnErrorOnEveryRankAsOnOne) {
  // Two cars side by side in x (the same left and right sides), overlapping along the road with
  // the cut between their fronts: each sees the other in its side cones. One rank reports the
  // cycle; two ranks hold each other's car as a halo vehicle and would raise its layers for ever.
  TrafficScene scene;
  for (double y : {0.0, 1.0}) {
    Vehicle v;
    v.x = 6, v.y = y, v.vy = 10;
    scene.vehicles.push_back(v);
  }
  LaneLessOptions o = options();
  const std::string one = mast::testing::error_of([&] { simulate_lane_less(scene, {}, o); });
  EXPECT_PRED_FORMAT2(mast::testing::HasSubstr, one, "lie on a cycle of cone edges");
  const SegmentRun run = run_segments(scene, o, 2);
  for (const std::string& e : run.errors) {
    EXPECT_PRED_FORMAT2(mast::testing::HasSubstr, e, "the layers did not settle in 68 rounds");
    EXPECT_PRED_FORMAT2(mast::testing::HasSubstr, e, "a cycle of cone edges across a cut");
  }
}
