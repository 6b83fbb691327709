#include "mast/experiments/protocol/protocol_config.hpp"

#include <algorithm>
#include <cmath>
#include <random>

namespace mast::experiments::protocol {

namespace dp = dynamics::protocol;

std::vector<dp::ClockParameters> ClockSpread::draw(int n, std::uint64_t seed) const {
  std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ULL + 0x51ED27);
  std::uniform_real_distribution<double> off(-offset, offset), drift(-drift_ppm, drift_ppm);
  std::vector<dp::ClockParameters> c(static_cast<std::size_t>(n));
  for (auto& p : c) {
    p.offset = off(rng);
    p.drift_ppm = drift(rng);
    p.jitter = jitter;
  }
  return c;
}

nlohmann::json ClockSpread::inputs() const {
  return {{"offset_s", offset}, {"drift_ppm", drift_ppm}, {"jitter_s", jitter}};
}

ClockSpread read_clocks(const ConfigTable& root) {
  ClockSpread s;
  if (const auto t = root.optional_table("clocks")) {
    s.offset = t->number_or("offset_s", s.offset, Range::between(0, 1e6));
    s.drift_ppm = t->number_or("drift_ppm", s.drift_ppm, Range::between(0, 1e5));
    s.jitter = t->number_or("jitter_s", s.jitter, Range::between(0, 1.0));
  }
  return s;
}

dp::TdmaProtocolOptions read_tdma(const ConfigTable& root) {
  dp::TdmaProtocolOptions o;
  const auto t = root.optional_table("tdma");
  if (!t) return o;
  o.slot = t->number_or("slot_s", o.slot, Range{0.0, 10.0, false, true});
  o.frame_bytes = static_cast<int>(t->integer_or("frame_bytes", o.frame_bytes, Range::between(5, 1000)));
  o.sync_broadcasts = static_cast<int>(t->integer_or("sync_broadcasts", o.sync_broadcasts, Range::between(1, 1000)));
  o.sync_spacing = t->number_or("sync_spacing_s", o.sync_spacing, Range{0.0, 100.0, false, true});
  o.sync_spacing_jitter = t->number_or("sync_spacing_jitter_s", o.sync_spacing_jitter, Range::between(0, 50));
  if (o.sync_spacing_jitter >= o.sync_spacing / 2) t->fail("sync_spacing_jitter_s", "must be below half of sync_spacing_s");
  o.allotment = t->number_or("allotment_s", o.allotment, Range{0.0, 100.0, false, true});
  o.resync_phase = t->number_or("resync_phase_s", o.resync_phase, Range{0.0, 100.0, false, true});
  o.resync = t->boolean_or("resync", o.resync);
  o.reference_timeout = t->number_or("reference_timeout_s", o.reference_timeout, Range{0.0, 1e4, false, true});
  o.complete_loss_timeout = t->number_or("complete_loss_timeout_s", o.complete_loss_timeout, Range{0.0, 1e5, false, true});
  return o;
}

dp::ChannelOptions read_channel(const ConfigTable& root) {
  dp::ChannelOptions o;
  const auto t = root.optional_table("channel");
  if (!t) return o;
  o.range = t->number_or("range_m", o.range, Range{0.0, 1e7, false, true});
  o.bit_rate = t->number_or("bit_rate_bps", o.bit_rate, Range{0.0, 1e10, false, true});
  if (t->has("walls_m"))
    for (const auto& w : t->matrix("walls_m")) {
      if (w.size() != 4) t->fail_element("walls_m", {o.walls.size()}, "is not a row [x1, y1, x2, y2]");
      o.walls.push_back({{w[0], w[1]}, {w[2], w[3]}});
    }
  if (const auto l = t->optional_table("loss")) o.loss = read_loss(*l);
  return o;
}

dp::GilbertElliott read_loss(const ConfigTable& l) {
  dp::GilbertElliott g;
  const Range p = Range::between(0, 1);
  g.good_to_bad = l.number_or("good_to_bad", 0.0, p);
  g.bad_to_good = l.number_or("bad_to_good", 1.0, p);
  g.loss_good = l.number_or("loss_good", 0.0, p);
  g.loss_bad = l.number_or("loss_bad", 1.0, p);
  if (g.good_to_bad > 0 && g.bad_to_good == 0)
    l.fail("bad_to_good", "must be > 0 when good_to_bad > 0 (the bad state would never end)");
  return g;
}

nlohmann::json tdma_inputs(const dp::TdmaProtocolOptions& o) {
  return {{"slot_s", o.slot},
          {"frame_bytes", o.frame_bytes},
          {"sync_broadcasts", o.sync_broadcasts},
          {"sync_spacing_s", o.sync_spacing},
          {"sync_spacing_jitter_s", o.sync_spacing_jitter},
          {"allotment_s", o.allotment},
          {"resync_phase_s", o.resync_phase},
          {"resync", o.resync},
          {"reference_timeout_s", o.reference_timeout},
          {"complete_loss_timeout_s", o.complete_loss_timeout}};
}

nlohmann::json channel_inputs(const dp::ChannelOptions& o) {
  nlohmann::json walls = nlohmann::json::array();
  for (const auto& w : o.walls) walls.push_back({w.a.x(), w.a.y(), w.b.x(), w.b.y()});
  return {{"range_m", o.range},
          {"bit_rate_bps", o.bit_rate},
          {"walls_m", walls},
          {"loss",
           {{"good_to_bad", o.loss.good_to_bad},
            {"bad_to_good", o.loss.bad_to_good},
            {"loss_good", o.loss.loss_good},
            {"loss_bad", o.loss.loss_bad},
            {"mean_loss", o.loss.mean_loss()},
            {"mean_bad_run_packets", o.loss.mean_bad_run()}}}};
}

dp::CsmaOptions read_csma(const ConfigTable& root, int default_frame_bytes) {
  dp::CsmaOptions o;
  o.frame_bytes = default_frame_bytes;
  const auto t = root.optional_table("csma");
  if (!t) return o;
  o.frame_bytes = static_cast<int>(t->integer_or("frame_bytes", o.frame_bytes, Range::between(1, 1000)));
  o.unit_backoff = t->number_or("unit_backoff_s", o.unit_backoff, Range{0.0, 1.0, false, true});
  o.cca = t->number_or("cca_s", o.cca, Range{0.0, 1.0, false, true});
  o.turnaround = t->number_or("turnaround_s", o.turnaround, Range::between(0, 1.0));
  o.min_be = static_cast<int>(t->integer_or("min_be", o.min_be, Range::between(0, 8)));
  o.max_be = static_cast<int>(t->integer_or("max_be", o.max_be, Range::between(0, 8)));
  if (o.max_be < o.min_be) t->fail("max_be", "must be at least min_be = " + std::to_string(o.min_be));
  o.max_backoffs = static_cast<int>(t->integer_or("max_backoffs", o.max_backoffs, Range::between(0, 5)));
  o.latest_only = t->boolean_or("latest_only", o.latest_only);
  o.queue_limit = static_cast<int>(t->integer_or("queue_limit", o.queue_limit, Range::between(1, 1e6)));
  return o;
}

nlohmann::json csma_inputs(const dp::CsmaOptions& o) {
  return {{"frame_bytes", o.frame_bytes}, {"unit_backoff_s", o.unit_backoff}, {"cca_s", o.cca},
          {"turnaround_s", o.turnaround}, {"min_be", o.min_be},           {"max_be", o.max_be},
          {"max_backoffs", o.max_backoffs}, {"latest_only", o.latest_only}, {"queue_limit", o.queue_limit}};
}

Eigen::MatrixX2d random_positions(int n, double width, double height, std::uint64_t seed) {
  std::mt19937_64 rng(seed * 0xD1B54A32D192ED03ULL + 7);
  std::uniform_real_distribution<double> x(0, width), y(0, height);
  Eigen::MatrixX2d p(n, 2);
  for (int i = 0; i < n; ++i) p.row(i) << x(rng), y(rng);
  return p;
}

}  // namespace mast::experiments::protocol

namespace mast::experiments::protocol {

void advance_static(dynamics::protocol::PacketNetwork& net, double until, const Eigen::MatrixX2d& positions,
                    double window) {
  double t = net.log().end;
  while (t < until) {
    t = std::min(until, t + window);
    net.advance(t, positions);
  }
}

MeanSd mean_sd(const std::vector<double>& v) {
  MeanSd s;
  if (v.empty()) return {NAN, NAN, NAN, NAN};
  s.min = s.max = v.front();
  for (double x : v) {
    s.mean += x;
    s.min = std::min(s.min, x);
    s.max = std::max(s.max, x);
  }
  s.mean /= static_cast<double>(v.size());
  double ss = 0;
  for (double x : v) ss += (x - s.mean) * (x - s.mean);
  s.sd = v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : 0.0;
  return s;
}

}  // namespace mast::experiments::protocol
