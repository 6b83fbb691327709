// The CSMA/CA baseline on the shared radio channel: with one pair and no loss
// every packet arrives within the closed-form back-off + CCA + turnaround + airtime bounds;
// independent loss p shows as reception efficiency 1 - p; hidden terminals collide where
// carrier sense cannot help; and the worst outage grows with the number of contenders, with
// drops once the offered load passes the channel's capacity (the thesis's case against CSMA/CA).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <stdexcept>
#include <string>

#include "mast/dynamics/protocol/csma_ca.hpp"

namespace {

namespace mp = mast::dynamics::protocol;

// Agents on a line `spacing` m apart.
Eigen::MatrixX2d line(int n, double spacing) {
  Eigen::MatrixX2d p = Eigen::MatrixX2d::Zero(n, 2);
  for (int i = 0; i < n; ++i) p(i, 0) = spacing * i;
  return p;
}

// Advances in windows of dt (as the co-simulation would) up to t_end.
std::vector<mp::Delivery> run(mp::CsmaCa& net, const Eigen::MatrixX2d& pos, double t_end, double dt) {
  std::vector<mp::Delivery> all;
  const int steps = static_cast<int>(std::lround(t_end / dt));
  for (int k = 1; k <= steps; ++k) {
    const auto d = net.advance(k * dt, pos);
    all.insert(all.end(), d.begin(), d.end());
  }
  return all;
}

long total_dropped(const mp::CsmaCa& net) {
  long s = 0;
  for (const auto& d : net.drops()) s += d.access_failures + d.overflows;
  return s;
}

TEST(CsmaCa, OnePairWithoutLossDeliversEveryPacketWithinTheClosedFormLatency) {
  mp::CsmaOptions o;
  mp::CsmaCa net(2, o, {}, 11);
  const double period = 1 / o.rate_hz, t_end = 200;
  auto got = run(net, line(2, 10), t_end, 0.05);
  const auto tail = net.advance(t_end + 0.1, line(2, 10));  // lets the packets generated before t_end land
  got.insert(got.end(), tail.begin(), tail.end());

  const double air = net.channel().airtime(o.frame_bytes);
  const double fixed = o.cca + o.turnaround + air;  // back-off of 0 periods
  const double longest = fixed + ((1 << o.min_be) - 1) * o.unit_backoff;
  // Each sender's first packet reveals its phase; the two must not contend for these bounds to
  // be exact (a property of the seed, checked rather than assumed).
  double phase[2] = {NAN, NAN};
  for (const auto& d : got)
    if (std::isnan(phase[d.sender])) phase[d.sender] = d.sampled;
  const double apart = std::fmod(std::abs(phase[0] - phase[1]), period);
  ASSERT_GT(std::min(apart, period - apart), 2 * longest) << "seed puts the two phases in contention";

  std::set<long> periods_seen;
  long next[2] = {0, 0};
  for (const auto& d : got) {
    if (d.sampled >= t_end) continue;
    // Consecutive generations, none missing: phase + k / rate for k = 0, 1, 2, ...
    EXPECT_NEAR(d.sampled, phase[d.sender] + next[d.sender]++ * period, 1e-9);
    const double latency = d.received - d.sampled;
    EXPECT_GE(latency, fixed - 1e-12);
    EXPECT_LE(latency, longest + 1e-12);
    const double k = (latency - fixed) / o.unit_backoff;  // a whole number of back-off periods
    EXPECT_NEAR(k, std::round(k), 1e-6);
    periods_seen.insert(std::lround(k));
  }
  for (int s = 0; s < 2; ++s)  // every packet generated in [0, t_end) arrived
    EXPECT_EQ(next[s], static_cast<long>(std::ceil((t_end - phase[s]) * o.rate_hz))) << "sender " << s;
  EXPECT_EQ(periods_seen.size(), 1u << o.min_be);  // uniform{0..2^min_be - 1}: all 8 occur in 1200 draws
  EXPECT_EQ(net.log().collided + net.log().lost + net.log().dropped, 0);
  EXPECT_EQ(net.drops()[0].superseded + net.drops()[1].superseded, 0);
}

TEST(CsmaCa, IndependentLossGivesReceptionEfficiencyOneMinusP) {
  const double p = 0.2;
  mp::ChannelOptions c;
  c.loss.loss_good = p;  // good_to_bad = 0: one state, independent loss
  mp::CsmaCa net(2, {}, c, 5);
  run(net, line(2, 10), 600, 0.1);
  const auto& log = net.log();
  // Of the packets that reached the receiver intact, a fraction p is lost: binomial.
  const double reached = static_cast<double>(log.received.sum() + log.lost);
  const double sigma = std::sqrt(p * (1 - p) / reached);
  ASSERT_GT(reached, 3000);
  EXPECT_NEAR(static_cast<double>(log.lost) / reached, p, 4 * sigma);
  const auto eta = mp::reception_efficiency(log);
  for (double e : eta) EXPECT_NEAR(e, 1 - p, 4 * std::sqrt(2.0) * sigma);  // each node has half the samples
  // Every transmission settled but the (at most one per sender) still on the air at the end.
  const long outcomes = log.received.sum() + log.lost + log.collided + log.out_of_range + log.blocked;
  EXPECT_LE(log.sent[0] + log.sent[1] - outcomes, 2);
  EXPECT_GE(log.sent[0] + log.sent[1] - outcomes, 0);
}

// Longest a packet can spend in one CSMA/CA attempt before its frame has been received: every
// back-off at its largest, every CCA, the turnaround and the airtime.
double attempt_bound(const mp::CsmaOptions& o, double airtime) {
  double periods = 0;
  for (int nb = 0; nb <= o.max_backoffs; ++nb) periods += (1 << std::min(o.min_be + nb, o.max_be)) - 1;
  return periods * o.unit_backoff + (o.max_backoffs + 1) * o.cca + o.turnaround + airtime;
}

double max_latency(const mp::TrafficLog& log) {
  double m = 0;
  for (double x : log.latency) m = std::max(m, x);
  return m;
}

const double kAirtime = mp::RadioChannel({}, 2, 0).airtime(20);  // 20 bytes, 115200 baud 8N1: 1.74 ms

struct MiddleLoss {
  double mean, se;  // over seeds
};

// Fraction of what agents 0 and 2 sent that agent 1 did not receive, one value per seed (each
// seed draws new phases, and the phase offset of 0 and 2 decides whether their frames overlap).
MiddleLoss loss_at_middle(double spacing, double rate, int seeds) {
  mp::CsmaOptions o;
  o.rate_hz = rate;
  double sum = 0, squares = 0;
  for (int s = 0; s < seeds; ++s) {
    mp::CsmaCa net(3, o, {}, 100 + static_cast<std::uint64_t>(s));  // range 100 m
    run(net, line(3, spacing), 1, 0.05);
    const auto& log = net.log();
    const double f = 1 - static_cast<double>(log.received(1, 0) + log.received(1, 2)) /
                             static_cast<double>(log.sent[0] + log.sent[2]);
    sum += f;
    squares += f * f;
  }
  const double mean = sum / seeds;
  return {mean, std::sqrt((squares / seeds - mean * mean) / (seeds - 1))};
}

TEST(CsmaCa, HiddenTerminalsCollideWhereCarrierSenseCannotHelp) {
  // Spacing 60 m with range 100 m: 0 and 2 cannot hear each other, 1 hears both. 0 and 2 then
  // send blind, and two periodic frames of length a overlap at 1 for a fraction 2 a rate of
  // uniformly drawn phase offsets (back-off jitter shifts the offset but not its average).
  const double rate = 50;
  const MiddleLoss hidden = loss_at_middle(60, rate, 200), heard = loss_at_middle(10, rate, 200);
  std::printf("loss at the middle agent at %.0f Hz: hidden %.4f +- %.4f (predicted %.4f), all in range %.4f +- %.4f\n",
              rate, hidden.mean, hidden.se, 2 * kAirtime * rate, heard.mean, heard.se);
  EXPECT_NEAR(hidden.mean, 2 * kAirtime * rate, 4 * hidden.se);
  // In range, carrier sense leaves only the CCA + turnaround window (0.32 ms) open.
  EXPECT_GT(hidden.mean, 3 * heard.mean);
}

struct LoadRun {
  double worst_outage, max_latency;
  long dropped, overflows, superseded;
  double frames_heard;  // distinct frames delivered, per receiver
};

LoadRun load(int n, double rate, bool latest_only, std::uint64_t seed, double t_end) {
  mp::CsmaOptions o;
  o.rate_hz = rate;
  o.latest_only = latest_only;
  mp::ChannelOptions c;
  c.range = 1000;  // all in range
  mp::CsmaCa net(n, o, c, seed);
  run(net, line(n, 1), t_end, 0.02);
  LoadRun r{net.log().worst_outage_until_end(), max_latency(net.log()), net.log().dropped, 0, 0,
            static_cast<double>(net.log().received.sum()) / (n - 1)};
  EXPECT_EQ(net.log().dropped, total_dropped(net));  // the log and the per-agent counts agree
  for (const auto& d : net.drops()) {
    r.overflows += d.overflows;
    r.superseded += d.superseded;
  }
  return r;
}

TEST(CsmaCa, WorstOutageGrowsWithLoadAndSaturationDropsPackets) {
  const double rate = 10, t_end = 10;  // offered load n * rate * 1.74 ms: 0.10, 0.52, 1.74
  const LoadRun a = load(6, rate, true, 1, t_end), b = load(30, rate, true, 1, t_end), c = load(100, rate, true, 1, t_end);
  std::printf("worst outage 6/30/100 agents at %.0f Hz: %.3f / %.3f / %.3f s, dropped %ld / %ld / %ld\n", rate,
              a.worst_outage, b.worst_outage, c.worst_outage, a.dropped, b.dropped, c.dropped);
  EXPECT_LT(a.worst_outage, b.worst_outage);
  EXPECT_LT(b.worst_outage, c.worst_outage);
  EXPECT_GT(c.worst_outage, 1.0);  // seconds, as the thesis reports
  EXPECT_EQ(a.dropped, 0);
  EXPECT_GT(c.dropped, 0);
  // All in range, overlapping frames collide everywhere, so the frames heard never overlap.
  EXPECT_LE(c.frames_heard, t_end / kAirtime);
  // No queueing in latest-only mode: one attempt, after waiting out at most the frame before.
  const double bound = attempt_bound({}, kAirtime) + 192e-6 + kAirtime;
  for (const LoadRun* r : {&a, &b, &c}) EXPECT_LE(r->max_latency, bound);
}

TEST(CsmaCa, FifoQueueingDelaysPositionsOnlyWhenTheRateOutrunsTheMac) {
  // One attempt lasts at most attempt_bound (39 ms with the defaults), so at 10 Hz the MAC is
  // always done before the next position: FIFO and latest-only are the same run.
  const LoadRun fifo10 = load(30, 10, false, 2, 5), latest10 = load(30, 10, true, 2, 5);
  EXPECT_EQ(fifo10.worst_outage, latest10.worst_outage);
  EXPECT_EQ(fifo10.dropped, latest10.dropped);
  EXPECT_EQ(fifo10.superseded + fifo10.overflows, 0);
  // At 100 Hz on a saturated channel the FIFO fills: stale positions wait, and overflow.
  const LoadRun fifo = load(10, 100, false, 2, 2), latest = load(10, 100, true, 2, 2);
  std::printf("10 agents at 100 Hz: max latency FIFO %.3f s, latest-only %.3f s; overflows %ld, superseded %ld\n",
              fifo.max_latency, latest.max_latency, fifo.overflows, latest.superseded);
  mp::CsmaOptions o;
  const double attempt = attempt_bound(o, kAirtime);
  EXPECT_GT(fifo.max_latency, attempt);
  EXPECT_GT(fifo.overflows, 0);
  EXPECT_GT(latest.superseded, 0);
  EXPECT_LE(latest.max_latency, attempt + o.turnaround + kAirtime);
  // Behind at most queue_limit - 1 unsent packets and one already committed to the air.
  EXPECT_LE(fifo.max_latency, o.queue_limit * attempt + o.turnaround + kAirtime);
}

TEST(CsmaCa, WindowLengthDoesNotChangeTheRun) {
  // Transmissions straddling a window boundary settle in a later advance; the result must not
  // depend on where the boundaries fall.
  mp::CsmaOptions o;
  o.rate_hz = 20;
  auto once = [&](double dt) {
    mp::CsmaCa net(8, o, {}, 9);
    return std::make_pair(run(net, line(8, 5), 3, dt), net.log().latency);
  };
  const auto [coarse, lc] = once(1.0);
  const auto [fine, lf] = once(0.001);
  ASSERT_EQ(coarse.size(), fine.size());
  for (std::size_t k = 0; k < coarse.size(); ++k) {
    EXPECT_EQ(coarse[k].sender, fine[k].sender);
    EXPECT_EQ(coarse[k].receiver, fine[k].receiver);
    EXPECT_DOUBLE_EQ(coarse[k].received, fine[k].received);
  }
  EXPECT_EQ(lc, lf);
}

TEST(CsmaCa, PayloadIsThePositionWhenThePacketWasGenerated) {
  mp::CsmaCa net(2, {}, {}, 4);
  for (int k = 1; k <= 100; ++k) {
    Eigen::MatrixX2d pos = line(2, 10);
    pos(0, 1) = k;  // agent 0's y says which window it was in: (k - 1) * 0.1 <= t < k * 0.1
    for (const auto& d : net.advance(k * 0.1, pos)) {
      if (d.sender != 0) continue;
      EXPECT_EQ(d.position.y(), std::floor(d.sampled / 0.1) + 1) << "sampled at " << d.sampled;
    }
  }
}

void expect_throws_naming(const mp::CsmaOptions& o, const std::string& field) {
  try {
    mp::CsmaCa net(3, o, {}, 1);
    ADD_FAILURE() << "no throw for " << field;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

TEST(CsmaCa, BadOptionsThrowNamingTheField) {
  auto with = [](auto change) { mp::CsmaOptions o; change(o); return o; };
  expect_throws_naming(with([](auto& o) { o.rate_hz = 0; }), "rate_hz");
  expect_throws_naming(with([](auto& o) { o.rate_hz = NAN; }), "rate_hz");
  expect_throws_naming(with([](auto& o) { o.frame_bytes = 0; }), "frame_bytes");
  expect_throws_naming(with([](auto& o) { o.frame_bytes = 1; }), "frame_bytes");  // shorter than the CCA
  expect_throws_naming(with([](auto& o) { o.unit_backoff = 0; }), "unit_backoff");
  expect_throws_naming(with([](auto& o) { o.cca = -1; }), "cca");
  expect_throws_naming(with([](auto& o) { o.turnaround = -1e-6; }), "turnaround");
  expect_throws_naming(with([](auto& o) { o.min_be = -1; }), "min_be");
  expect_throws_naming(with([](auto& o) { o.max_be = 2; }), "max_be");
  expect_throws_naming(with([](auto& o) { o.min_be = 9; o.max_be = 9; }), "max_be");
  expect_throws_naming(with([](auto& o) { o.max_backoffs = 6; }), "max_backoffs");
  expect_throws_naming(with([](auto& o) { o.queue_limit = 0; }), "queue_limit");
  try {
    mp::CsmaOptions o;
    o.max_backoffs = -1;
    o.validate();
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("-1"), std::string::npos) << e.what();  // the value too
  }
  EXPECT_THROW(mp::CsmaCa(1, {}, {}, 1), std::invalid_argument);
  mp::CsmaCa net(3, {}, {}, 1);
  EXPECT_THROW(net.advance(1, line(2, 1)), std::invalid_argument);
  net.advance(1, line(3, 1));
  EXPECT_THROW(net.advance(1, line(3, 1)), std::invalid_argument);
}

TEST(CsmaCa, SameSeedSameRunDifferentSeedDifferentRun) {
  mp::CsmaOptions o;
  o.rate_hz = 30;
  mp::ChannelOptions c;
  c.loss.loss_good = 0.1;
  auto go = [&](std::uint64_t seed) {
    mp::CsmaCa net(12, o, c, seed);
    run(net, line(12, 3), 5, 0.05);
    return net.log();
  };
  const auto a = go(7), b = go(7), d = go(8);
  EXPECT_EQ(a.sent, b.sent);
  EXPECT_EQ(a.received, b.received);
  EXPECT_EQ(a.latency, b.latency);
  EXPECT_EQ(a.collided, b.collided);
  EXPECT_EQ(a.lost, b.lost);
  EXPECT_EQ(a.dropped, b.dropped);
  EXPECT_NE(a.latency, d.latency);
}

}  // namespace
