// The TDMA schedule (thesis 6.2.1): with synchronisation errors below the
// guard time no two slots overlap in 10,000 frames; a drift change that re-synchronisation does
// not see (resync off) produces collisions at the time the accumulated error exceeds the guard,
// and the record says when and why.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "mast/dynamics/protocol/tdma_frames.hpp"

namespace {

namespace mp = mast::dynamics::protocol;

std::vector<mp::ClockParameters> crystal_clocks(int n, std::uint64_t seed, double jitter) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> offset(-2.0, 2.0), drift(-50.0, 50.0);
  std::vector<mp::ClockParameters> c(static_cast<std::size_t>(n));
  for (auto& p : c) p = {offset(rng), drift(rng), jitter};
  return c;
}

TEST(TdmaFrames, NoCollisionInTenThousandFramesWhenSynchronisationBeatsTheGuard) {
  mp::TdmaOptions o;  // 20 ms slots, 20-byte frames at 115200 baud: 1.74 ms on the air
  const auto clocks = crystal_clocks(6, 3, 0.2e-3);  // +-50 ppm, 0.2 ms timestamp jitter
  const auto run = mp::simulate_tdma_frames(clocks, 10000, o, 1);
  EXPECT_EQ(run.transmissions, 60000);
  EXPECT_TRUE(run.collisions.empty()) << run.collisions.front().why;
  EXPECT_LT(run.max_sync_error, run.guard);
  EXPECT_LT(run.max_sync_error, 2e-3);  // the thesis's worst case: below 2 ms
  EXPECT_NEAR(run.guard, 0.020 - 20 * 10.0 / 115200, 1e-15);
  EXPECT_NEAR(run.setup, 9 * 0.23 + 1.0, 1e-12);
}

TEST(TdmaFrames, UnseenDriftCollidesWhenItsErrorExceedsTheGuardAndSaysWhy) {
  mp::TdmaOptions o;
  o.resync = false;  // the initial synchronisation only, as after a complete loss of reception
  auto clocks = crystal_clocks(6, 5, 0.0);
  const double change = 2000e-6, at = 5.0;  // node 4's drift changes by 2000 ppm at t = 5 s
  clocks[3].drift_change_ppm = change * 1e6;
  clocks[3].drift_change_at = at;
  const auto run = mp::simulate_tdma_frames(clocks, 1000, o, 1);
  ASSERT_FALSE(run.collisions.empty());
  const auto& c = run.collisions.front();
  EXPECT_TRUE(c.first == 4 || c.second == 4) << c.why;
  // Node 4 runs fast: its clock reaches each slot early, by change x (t - at) in true time,
  // and it hits node 3's transmission once that exceeds the guard.
  const double expected = at + run.guard / change;
  EXPECT_NEAR(c.time, expected, 2 * run.frame) << c.why;
  EXPECT_NE(c.why.find("guard"), std::string::npos);
  EXPECT_NE(c.why.find("node 4"), std::string::npos);
  // With re-synchronisation every frame the same change is learnt and nothing collides.
  o.resync = true;
  const auto kept = mp::simulate_tdma_frames(clocks, 1000, o, 1);
  EXPECT_TRUE(kept.collisions.empty()) << kept.collisions.front().why;
}

TEST(TdmaFrames, RejectsAFrameLongerThanItsSlot) {
  mp::TdmaOptions o;
  o.baud = 9600;  // 20 bytes take 20.8 ms
  EXPECT_THROW(mp::simulate_tdma_frames(crystal_clocks(3, 1, 0), 1, o, 1), std::invalid_argument);
}

}  // namespace
