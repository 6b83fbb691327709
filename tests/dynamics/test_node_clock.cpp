// Clocks and reference-broadcast synchronisation (thesis 6.2.1): exact recovery of offset and
// drift without jitter, the least-squares error prediction against Monte Carlo, and the sliding
// window of ten following a drift that changes.
#include <gtest/gtest.h>

#include <cmath>

#include "mast/dynamics/protocol/node_clock.hpp"

namespace {

namespace mp = mast::dynamics::protocol;

TEST(NodeClock, ReadAndTrueTimeAreInverse) {
  const mp::LocalClock c({0.37, -42.0, 0.0});
  for (double t : {0.0, 1.5, 3600.0}) EXPECT_NEAR(c.true_time(c.read(t)), t, 1e-9);
  EXPECT_NEAR(c.read(1000.0) - 1000.0, 0.37 - 0.042, 1e-12);
}

TEST(NodeClock, TenBroadcastsRecoverOffsetAndDriftExactlyWithoutJitter) {
  mp::LocalClock ref({0.1, 20.0, 0.0}), own({-2.5, -35.0, 0.0});
  mp::ReferenceSync sync;
  for (int k = 0; k < 10; ++k) {  // broadcasts every 0.23 s, as in Table 6.1
    const double t = 0.23 * k;
    sync.add(own.timestamp(t), ref.timestamp(t));
  }
  for (double t : {2.5, 60.0, 600.0}) EXPECT_NEAR(sync.to_reference(own.read(t)), ref.read(t), 1e-9) << t;
  EXPECT_NEAR(sync.rate(), (1 + 20e-6) / (1 - 35e-6), 1e-12);
  EXPECT_NEAR(sync.to_own(sync.to_reference(5.0)), 5.0, 1e-12);
}

TEST(NodeClock, SynchronisationErrorMatchesTheLeastSquaresPrediction) {
  const double jitter = 0.5e-3;  // 0.5 ms timestamp noise on both receivers
  const int runs = 4000;
  double sum2_near = 0, sum2_far = 0, predicted_near = 0, predicted_far = 0;
  for (int r = 0; r < runs; ++r) {
    mp::LocalClock ref({0.0, 10.0, jitter}, 2 * static_cast<std::uint64_t>(r) + 1),
        own({1.0, -25.0, jitter}, 2 * static_cast<std::uint64_t>(r) + 2);
    mp::ReferenceSync sync;
    for (int k = 0; k < 10; ++k) {
      const double t = 0.23 * k;
      sync.add(own.timestamp(t), ref.timestamp(t));
    }
    for (const double t : {1.0, 20.0}) {
      const double err = sync.to_reference(own.read(t)) - ref.read(t);
      (t < 10 ? sum2_near : sum2_far) += err * err;
      (t < 10 ? predicted_near : predicted_far) += sync.predicted_error(own.read(t), jitter);
    }
  }
  const double rms_near = std::sqrt(sum2_near / runs), rms_far = std::sqrt(sum2_far / runs);
  EXPECT_NEAR(rms_near, predicted_near / runs, 0.05 * rms_near);
  EXPECT_NEAR(rms_far, predicted_far / runs, 0.05 * rms_far);
  EXPECT_GT(rms_far, 5 * rms_near);  // extrapolating the drift 18 s beyond the broadcasts
}

TEST(NodeClock, SlidingWindowOfTenFollowsTheLatestPairs) {
  mp::ReferenceSync sync(10);
  for (int k = 0; k < 30; ++k) sync.add(k, k < 20 ? 2.0 * k : 100.0 + 3.0 * k);
  EXPECT_EQ(sync.pairs(), 10u);
  EXPECT_NEAR(sync.rate(), 3.0, 1e-12);
  EXPECT_NEAR(sync.to_reference(40.0), 220.0, 1e-9);
  EXPECT_THROW(mp::ReferenceSync{}.to_reference(0), std::logic_error);
}

}  // namespace
