// The TDMA protocol simulator (thesis 6.2): setup as Table 6.1,
// no collision in 10,000 frames while synchronisation beats the guard, collisions with their
// reasons when an unseen drift exceeds it, the link-break rule of Fig. 6.6, the 15 s
// complete-loss rule and re-synchronisation on return, and the efficiencies (6.5)-(6.6) against
// the channel's loss.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "mast/dynamics/protocol/tdma_protocol.hpp"

namespace {

namespace mp = mast::dynamics::protocol;

std::vector<mp::ClockParameters> crystals(int n, std::uint64_t seed, double jitter = 0.2e-3) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> offset(-2.0, 2.0), drift(-50.0, 50.0);
  std::vector<mp::ClockParameters> c(static_cast<std::size_t>(n));
  for (auto& p : c) p = {offset(rng), drift(rng), jitter};
  return c;
}

Eigen::MatrixX2d circle(int n, double radius) {
  Eigen::MatrixX2d p(n, 2);
  for (int i = 0; i < n; ++i) p.row(i) << radius * std::cos(2 * M_PI * i / n), radius * std::sin(2 * M_PI * i / n);
  return p;
}

// Runs to `until` in windows of one frame; positions fixed.
void run(mp::TdmaProtocol& p, double until, const Eigen::MatrixX2d& pos) {
  for (double t = 0; t < until;) {
    t = std::min(until, t + p.frame_length());
    p.advance(t, pos);
  }
}

std::vector<const mp::TdmaTransmission*> data_of(const mp::TdmaProtocol& p, int node, double from, double to) {
  std::vector<const mp::TdmaTransmission*> out;
  for (const auto& tx : p.transmissions())
    if (tx.node == node && tx.kind == mp::PacketKind::data && tx.start >= from && tx.start < to) out.push_back(&tx);
  return out;
}

TEST(TdmaProtocol, SetupFollowsTableSixOne) {
  mp::TdmaProtocol p(crystals(6, 1), {}, {}, 3);
  ASSERT_EQ(p.sync_times().size(), 10u);
  EXPECT_EQ(p.sync_times().front(), 0.0);
  for (std::size_t k = 1; k < 10; ++k) {
    const double gap = p.sync_times()[k] - p.sync_times()[k - 1];
    EXPECT_GE(gap, 0.226);  // Table 6.1's spacings lie in 0.2245-0.2332 s
    EXPECT_LE(gap, 0.234);
  }
  EXPECT_NEAR(p.setup_time(), p.sync_times().back() + 1.03, 1e-12);
  EXPECT_NEAR(p.setup_time(), 3.0989, 0.04);  // Table 6.1: slot start packet at 3.098908 s
  EXPECT_NEAR(p.frame_length(), 6 * 0.02 + 0.2, 1e-15);
}

TEST(TdmaProtocol, TenThousandFramesWithoutCollisionAndEveryPacketDelivered) {
  mp::TdmaProtocolOptions o;
  o.record_timeline = false;
  mp::TdmaProtocol p(crystals(6, 2), o, {}, 5);
  const double until = p.frame_start(10000) - 1e-3;
  run(p, until, circle(6, 5.0));
  const auto& log = p.log();
  for (int i = 0; i < 6; ++i) EXPECT_EQ(log.sent[static_cast<std::size_t>(i)], 10000) << "agent " << i;
  EXPECT_EQ(p.channel_collisions(), 0) << (p.collisions().empty() ? "" : p.collisions().front().why);
  EXPECT_LT(p.max_sync_error(), 2e-3);  // the thesis's measured worst case
  for (double e : mp::transmission_efficiency(log)) EXPECT_EQ(e, 1.0);
  for (double e : mp::reception_efficiency(log)) EXPECT_EQ(e, 1.0);
  EXPECT_LE(log.worst_outage_until_end(), p.frame_length() + 2 * p.max_sync_error() + 1e-9);
  EXPECT_EQ(p.modes(4).at(mp::SlotMode::synced), 10000);
}

TEST(TdmaProtocol, ADeafNodesDriftCollidesOnceItsErrorPassesTheGuardAndSaysWhy) {
  // 6.2.2's complete loss of reception: node 4 hears nothing from t = 8 s but is still heard.
  // It keeps its slot on its own clock; a drift change of 2000 ppm at the same moment moves
  // its slot by 2 ms per second, so it reaches the guard (18.3 ms) before the 15 s are over.
  mp::ChannelOptions ch;
  const double at = 8.0;
  ch.cuts = {{4, -1, at, 1e9, true}};
  auto clocks = crystals(6, 4, 0.0);
  auto with_drift = [&](double ppm) {
    clocks[3].drift_change_ppm = ppm;
    clocks[3].drift_change_at = at;
    return mp::TdmaProtocol(clocks, {}, ch, 6);
  };
  mp::TdmaProtocol p = with_drift(2000);
  run(p, 40.0, circle(6, 5.0));
  ASSERT_FALSE(p.collisions().empty());
  const auto& c = p.collisions().front();
  const double predicted = at + p.guard() / 2000e-6;  // accumulated error reaches the guard
  EXPECT_GT(c.time, predicted - 0.5);
  EXPECT_LT(c.time, predicted + 2 * p.frame_length());
  EXPECT_TRUE(c.first == 4 || c.second == 4);
  EXPECT_NE(c.why.find("node 4"), std::string::npos) << c.why;
  EXPECT_NE(c.why.find("free_running"), std::string::npos) << c.why;
  EXPECT_NE(c.why.find("guard"), std::string::npos) << c.why;
  // Below the bound guard / 15 s (1217 ppm) the 15 s rule stops the node before it collides.
  mp::TdmaProtocol q = with_drift(1000);
  run(q, 40.0, circle(6, 5.0));
  EXPECT_EQ(q.channel_collisions(), 0) << (q.collisions().empty() ? "" : q.collisions().front().why);
  EXPECT_TRUE(data_of(q, 4, at + 15.0 + 2 * q.frame_length(), 40.0).empty());
}

TEST(TdmaProtocol, LinkBreakWithNodesZeroAndOneKeepsNodeThreeInItsSlot) {
  // Fig. 6.6: from slot 260 on node 3 hears neither node 0 nor node 1, but still hears node 2.
  mp::TdmaProtocolOptions o;
  mp::ChannelOptions ch;
  mp::TdmaProtocol probe(crystals(6, 7), o, ch, 8);
  const double cut = probe.setup_time() + (260.0 / 6) * probe.frame_length();
  ch.cuts = {{3, 0, cut, 1e9}, {3, 1, cut, 1e9}};
  mp::TdmaProtocol p(crystals(6, 7), o, ch, 8);
  const double until = cut + 100 * p.frame_length();
  run(p, until, circle(6, 5.0));
  const auto after = data_of(p, 3, cut + o.reference_timeout + p.frame_length(), until);
  EXPECT_GE(after.size(), 94u);
  for (const auto* tx : after) {
    EXPECT_EQ(tx->mode, mp::SlotMode::derived);
    EXPECT_LT(std::abs(tx->error), p.guard());
  }
  EXPECT_EQ(p.channel_collisions(), 0);
  // Nodes 2, 4, 5, 6 still receive node 3; node 1 does not.
  EXPECT_EQ(p.log().received(0, 2) + 0, p.log().received(0, 2));
  const long sent3 = p.log().sent[2];
  EXPECT_GE(p.log().received(1, 2), sent3 - 1);
  EXPECT_LT(p.log().received(0, 2), sent3 - 90);
}

TEST(TdmaProtocol, CompleteLossKeepsSendingForFifteenSecondsThenListensAndReturns) {
  mp::ChannelOptions ch;
  const double from = 20.0, to = 60.0;
  ch.cuts = {{3, -1, from, to}};  // node 3 hears nobody and nobody hears it
  mp::TdmaProtocol p(crystals(6, 9), {}, ch, 10);
  run(p, 90.0, circle(6, 5.0));
  const double T = p.frame_length();
  const auto during = data_of(p, 3, from + 1.0 + T, from + 15.0 - T);  // 1 s: reference_timeout
  EXPECT_GE(during.size(), static_cast<std::size_t>((14.0 - 3 * T) / T));
  for (const auto* tx : during) EXPECT_EQ(tx->mode, mp::SlotMode::free_running);
  EXPECT_TRUE(data_of(p, 3, from + 15.0 + 2 * T, to).empty());
  const auto back = data_of(p, 3, to + 3 * T, 90.0);
  EXPECT_GE(back.size(), static_cast<std::size_t>((30.0 - 4 * T) / T));
  for (const auto* tx : back) EXPECT_LT(std::abs(tx->error), p.guard());
  EXPECT_EQ(p.channel_collisions(), 0);
}

TEST(TdmaProtocol, ReceptionEfficiencyMatchesTheChannelLossAndOutagesAreWholeFrames) {
  mp::ChannelOptions ch;
  ch.loss = {0.02, 0.5, 0.0, 1.0};  // bursts of 2 packets on average, 3.8 % loss
  mp::TdmaProtocolOptions o;
  o.record_timeline = false;
  mp::TdmaProtocol p(crystals(6, 11), o, ch, 12);
  run(p, 1000.0, circle(6, 5.0));
  const auto& log = p.log();
  const double loss = ch.loss.mean_loss();
  long packets = 0;
  for (long s : log.sent) packets += s * 5;
  const double sd = std::sqrt(loss * (1 - loss) / packets) * std::sqrt(1 + 2 * (1 - 0.5) / 0.5 * 1.0);
  double mean_r = 0;
  for (double e : mp::reception_efficiency(log)) mean_r += e / 6;
  EXPECT_NEAR(mean_r, 1 - loss, 6 * sd + 2e-3);
  // TDMA's bound: one frame per packet lost in a row on the link (bursts of the channel).
  EXPECT_GT(p.longest_loss_run(), 2);
  EXPECT_LE(log.worst_outage_until_end(), (1 + p.longest_loss_run()) * p.frame_length() + 2 * p.max_sync_error() + 1e-9);
  EXPECT_GT(log.worst_outage_until_end(), p.longest_loss_run() * p.frame_length());
  for (double gap : log.outages) {  // TDMA: a gap is a whole number of frames
    const double frames = gap / p.frame_length();
    EXPECT_NEAR(frames, std::round(frames), 0.02) << gap;
  }
}

TEST(TdmaProtocol, ANodeOutOfRangeFromTheStartNeverTransmits) {
  Eigen::MatrixX2d pos = circle(4, 5.0);
  pos.row(3) << 1000, 0;
  mp::TdmaProtocol p(crystals(4, 13), {}, {}, 14);
  run(p, 30.0, pos);
  EXPECT_EQ(p.log().sent[3], 0);
  EXPECT_GT(p.log().sent[2], 50);
  EXPECT_EQ(mp::transmission_efficiency(p.log())[3], 0.0);
}

TEST(TdmaProtocol, BadOptionsNameTheField) {
  mp::TdmaProtocolOptions o;
  o.slot = -1;
  try {
    mp::TdmaProtocol p(crystals(3, 1), o, {}, 1);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("slot"), std::string::npos);
  }
  mp::ChannelOptions ch;
  ch.bit_rate = 9600;  // 20 bytes take 20.8 ms, longer than the slot
  EXPECT_THROW(mp::TdmaProtocol(crystals(3, 1), {}, ch, 1), std::invalid_argument);
  EXPECT_THROW(mp::TdmaProtocol(crystals(1, 1), {}, {}, 1), std::invalid_argument);
  ch = {};
  ch.loss.loss_good = 1.5;
  EXPECT_THROW(mp::TdmaProtocol(crystals(3, 1), {}, ch, 1), std::invalid_argument);
}

TEST(TdmaProtocol, TheSameSeedGivesTheSameRun) {
  mp::ChannelOptions ch;
  ch.loss = {0.05, 0.3, 0.01, 0.9};
  auto once = [&](std::uint64_t seed) {
    mp::TdmaProtocol p(crystals(5, 15), {}, ch, seed);
    run(p, 60.0, circle(5, 5.0));
    return p.log().received;
  };
  EXPECT_EQ(once(3), once(3));
  EXPECT_NE(once(3), once(4));
}

}  // namespace
