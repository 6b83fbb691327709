#include "mast/dynamics/protocol/tdma_protocol.hpp"

#include <cmath>
#include <deque>
#include <sstream>
#include <stdexcept>

namespace mast::dynamics::protocol {

struct TdmaProtocol::Node {
  Node(ClockParameters p, std::uint64_t seed, std::size_t window) : clock(p, seed), sync(window) {}
  LocalClock clock;
  ReferenceSync sync;
  std::map<long, double> sync_stamps;  // own stamps of sync packets awaiting node 1's timestamp
  bool has_base = false;               // heard a marker while synchronised
  double base_ref = 0;                 // reference time of the start of frame base_frame
  long base_frame = 0;
  double last_reference = -INFINITY, last_any = -INFINITY;  // s, true time of receptions
  bool listening = false;              // complete loss for longer than the timeout
  int heard_from = -1;                 // last data packet heard: its sender and start
  double heard_start = 0;
  long plan = -1, plan_frame = -1;     // the pending transmission and its frame
  SlotMode plan_mode = SlotMode::synced;
  std::map<SlotMode, long> counts;
  long sequence = 0;
};

namespace {

constexpr int settle_event = 0, transmit_event = 1, decide_event = 2;

std::string field_error(const char* field, double value, const char* limit) {
  std::ostringstream m;
  m << "TDMA option " << field << " = " << value << ": " << limit;
  return m.str();
}

}  // namespace

const char* to_string(SlotMode m) {
  switch (m) {
    case SlotMode::reference: return "reference";
    case SlotMode::synced: return "synced";
    case SlotMode::derived: return "derived";
    case SlotMode::free_running: return "free_running";
  }
  return "?";
}

void TdmaProtocolOptions::validate(int agents) const {
  auto need = [](bool ok, const char* field, double value, const char* limit) {
    if (!ok) throw std::invalid_argument(field_error(field, value, limit));
  };
  need(agents >= 2, "agents", agents, "needs at least 2");
  need(slot > 0 && std::isfinite(slot), "slot", slot, "must be positive");
  need(frame_bytes >= 5 && frame_bytes <= 1000, "frame_bytes", frame_bytes, "must be in [5, 1000]");
  need(sync_broadcasts >= 1 && sync_broadcasts <= 1000, "sync_broadcasts", sync_broadcasts, "must be in [1, 1000]");
  need(sync_spacing > 0, "sync_spacing", sync_spacing, "must be positive");
  need(sync_spacing_jitter >= 0 && sync_spacing_jitter < sync_spacing / 2, "sync_spacing_jitter", sync_spacing_jitter, "must be in [0, sync_spacing / 2)");
  need(timestamp_delay >= 0 && timestamp_delay < sync_spacing / 2, "timestamp_delay", timestamp_delay, "must be in [0, sync_spacing / 2)");
  need(allotment > 0, "allotment", allotment, "must be positive");
  need(resync_phase > 0, "resync_phase", resync_phase, "must be positive (it holds four packets)");
  need(sync_window >= 1, "sync_window", static_cast<double>(sync_window), "must be at least 1");
  need(reference_timeout > 0, "reference_timeout", reference_timeout, "must be positive");
  need(complete_loss_timeout > 0, "complete_loss_timeout", complete_loss_timeout, "must be positive");
}

TdmaProtocol::TdmaProtocol(std::vector<ClockParameters> clocks, TdmaProtocolOptions options,
                           ChannelOptions channel, std::uint64_t seed)
    : o_(options), n_(static_cast<int>(clocks.size())),
      channel_([&] {
        options.validate(static_cast<int>(clocks.size()));
        channel.perfect.emplace_back(0, 1);  // node 0 sits beside node 1 (6.2.1)
        return channel;
      }(), static_cast<int>(clocks.size()) + 1, seed * 2654435761ULL + 17),
      log_(static_cast<int>(clocks.size())),
      loss_run_(clocks.size() * clocks.size(), 0),
      rng_(seed) {
  const double air = channel_.airtime(o_.frame_bytes);
  if (air >= o_.slot) {
    std::ostringstream m;
    m << "TDMA: a " << o_.frame_bytes << "-byte packet takes " << air * 1e3 << " ms on the air, longer than the "
      << o_.slot * 1e3 << " ms slot";
    throw std::invalid_argument(m.str());
  }
  if (4 * air >= o_.resync_phase)
    throw std::invalid_argument(field_error("resync_phase", o_.resync_phase, "must hold four packets"));
  nodes_.push_back(std::make_unique<Node>(ClockParameters{}, seed * 7919ULL, o_.sync_window));  // node 0
  for (int k = 0; k < n_; ++k)
    nodes_.push_back(std::make_unique<Node>(clocks[static_cast<std::size_t>(k)], seed * 1000003ULL + static_cast<std::uint64_t>(k) + 1, o_.sync_window));
  schedule_reference();
}

TdmaProtocol::~TdmaProtocol() = default;

// The setup of 6.2.1 in true time: ten sync broadcasts with node 1's answers, then the slot
// start packet; frame 0 begins when it has been received.
void TdmaProtocol::schedule_reference() {
  const double air = channel_.airtime(o_.frame_bytes);
  std::uniform_real_distribution<double> jitter(-o_.sync_spacing_jitter, o_.sync_spacing_jitter);
  double t = 0;
  for (int s = 0; s < o_.sync_broadcasts; ++s) {
    if (s > 0) t += o_.sync_spacing + jitter(rng_);
    sync_times_.push_back(t);
    planned_[next_id_] = {0, PacketKind::sync, s, -1, t, 0, SlotMode::reference};
    events_.push({t, transmit_event, 0, next_id_++});
    planned_[next_id_] = {1, PacketKind::timestamp, s, -1, t + air + o_.timestamp_delay, 0, SlotMode::reference};
    events_.push({t + air + o_.timestamp_delay, transmit_event, 1, next_id_++});
  }
  setup_ = t + o_.allotment;
  planned_[next_id_] = {0, PacketKind::marker, 0, -1, setup_, 0, SlotMode::reference};
  events_.push({setup_, transmit_event, 0, next_id_++});
  r0_ = nodes_[1]->clock.read(setup_ + air);
  log_.data_start = setup_ + air;
  events_.push({setup_ + air, decide_event, 0, 0});
}

double TdmaProtocol::ideal_start(int node, long frame) const {
  return nodes_[1]->clock.true_time(r0_ + static_cast<double>(frame) * frame_length() + (node - 1) * o_.slot);
}

void TdmaProtocol::plan(int k, double start, SlotMode mode, long frame, double now) {
  const double air = channel_.airtime(o_.frame_bytes);
  if (start < now) {
    if (now + air > start + o_.slot) return;  // its slot is over by its own reckoning: skip
    start = now;
  }
  Node& d = *nodes_[static_cast<std::size_t>(k)];
  if (k >= 2) {
    planned_.erase(d.plan);  // a newer estimate replaces a pending one
    d.plan = next_id_;
    d.plan_frame = frame;
    d.plan_mode = mode;
  }
  planned_[next_id_] = {k, PacketKind::data, d.sequence, frame, start, start - ideal_start(k, frame), mode};
  events_.push({start, transmit_event, k, next_id_++});
}

// At the start of frame f (by node 1's clock): node 0 and node 1 schedule their packets; every
// other node decides how it will find its slot from what it has heard.
void TdmaProtocol::decide(long f, double now) {
  Node& one = *nodes_[1];
  const double T = frame_length(), air = channel_.airtime(o_.frame_bytes);
  const double rf = r0_ + static_cast<double>(f) * T, resync = rf + n_ * o_.slot;
  plan(1, now, SlotMode::reference, f, now);
  auto reference = [&](int node, PacketKind kind, double local) {
    const double t = one.clock.true_time(local);
    planned_[next_id_] = {node, kind, f + o_.sync_broadcasts, f, t, 0, SlotMode::reference};
    events_.push({t, transmit_event, node, next_id_++});
  };
  if (o_.resync) {
    reference(1, PacketKind::request, resync);
    reference(0, PacketKind::sync, resync + o_.resync_phase / 4);
    reference(1, PacketKind::timestamp, resync + o_.resync_phase / 2);
  }
  planned_[next_id_] = {0, PacketKind::marker, f + 1, f, one.clock.true_time(rf + T) - air, 0, SlotMode::reference};
  events_.push({one.clock.true_time(rf + T) - air, transmit_event, 0, next_id_++});
  events_.push({one.clock.true_time(rf + T), decide_event, 0, f + 1});
  scheduled_frames_ = f + 1;

  for (int k = 2; k <= n_; ++k) {
    Node& d = *nodes_[static_cast<std::size_t>(k)];
    if (d.listening) continue;
    const bool fit = d.sync.ready() && d.has_base;
    auto on_fit = [&] {
      const double target = d.base_ref + static_cast<double>(f - d.base_frame) * T + (k - 1) * o_.slot;
      return d.clock.true_time(d.sync.to_own(target));
    };
    auto from_heard = [&] {  // the heard packet's slot start moved to node k's slot, this frame
      const double base = d.heard_start + (k - d.heard_from) * o_.slot;
      return base + std::ceil((now - base) / T) * T;
    };
    const bool heard_recently = d.heard_from >= 1 && now - d.heard_start < T + o_.slot;
    if (fit && now - d.last_reference <= o_.reference_timeout) plan(k, on_fit(), SlotMode::synced, f, now);
    else if (heard_recently) plan(k, from_heard(), SlotMode::derived, f, now);
    else if ((fit || d.heard_from >= 1) && now - d.last_any <= o_.complete_loss_timeout)
      plan(k, fit ? on_fit() : from_heard(), SlotMode::free_running, f, now);
    else if (std::isfinite(d.last_any) && now - d.last_any > o_.complete_loss_timeout) {
      d.listening = true;  // 6.2.2: stop sending; re-synchronise from scratch on return
      d.sync = ReferenceSync(o_.sync_window);
      d.sync_stamps.clear();
      d.has_base = false;
      d.heard_from = -1;
    }
  }
}

void TdmaProtocol::transmit(const Event& e, const Eigen::MatrixX2d& cp) {
  const auto it = planned_.find(e.id);
  if (it == planned_.end()) return;  // replaced by a newer estimate
  const Planned p = it->second;
  planned_.erase(it);
  Node& d = *nodes_[static_cast<std::size_t>(p.node)];
  if (p.node >= 2) d.plan = -1;
  Transmission tx;
  tx.sender = p.node;
  tx.start = p.start;
  tx.end = p.start + channel_.airtime(o_.frame_bytes);
  tx.kind = p.kind;
  tx.sequence = p.seq;
  tx.position = cp.row(p.node).transpose();
  if (p.kind == PacketKind::timestamp) {
    const auto s = node1_stamps_.find(p.seq);
    if (s == node1_stamps_.end()) return;  // node 1 missed that sync packet: nothing to report
    tx.stamp = s->second;
    node1_stamps_.erase(s);
  }
  channel_.submit(tx);
  events_.push({tx.end, settle_event, p.node, -1});
  if (p.kind == PacketKind::data) {
    ++log_.sent[static_cast<std::size_t>(p.node - 1)];
    ++d.counts[p.mode];
    ++d.sequence;
    if (p.mode == SlotMode::synced || p.mode == SlotMode::derived) max_error_ = std::max(max_error_, std::abs(p.error));
  }
  const TdmaTransmission rec{p.node, p.kind, p.frame, p.start, p.error, p.mode};
  recent_.push_back(rec);
  if (recent_.size() > static_cast<std::size_t>(2 * n_ + 8)) recent_.pop_front();
  if (o_.record_timeline) timeline_.push_back(rec);
}

void TdmaProtocol::explain_collision(const Reception& r) {
  if (collisions_.size() >= 1000) return;
  for (const auto& y : recent_) {
    const double y_end = y.start + channel_.airtime(o_.frame_bytes);
    if (y.node == r.packet.sender || y.node == r.receiver || !(y.start < r.packet.end && r.packet.start < y_end)) continue;
    const TdmaTransmission* x = nullptr;
    for (const auto& z : recent_)
      if (z.node == r.packet.sender && z.start == r.packet.start) x = &z;
    std::ostringstream why;
    why << "t = " << r.packet.start << " s at node " << r.receiver << ": node " << r.packet.sender << "'s "
        << to_string(r.packet.kind) << " packet overlaps node " << y.node << "'s " << to_string(y.kind) << " packet by "
        << (std::min(r.packet.end, y_end) - std::max(r.packet.start, y.start)) * 1e3 << " ms; slot errors ";
    if (x) why << x->error * 1e3 << " ms (" << to_string(x->mode) << ")";
    why << " and " << y.error * 1e3 << " ms (" << to_string(y.mode) << ") against a guard of " << guard() * 1e3 << " ms";
    collisions_.push_back({r.packet.start, r.receiver, r.packet.sender, y.node, why.str()});
    return;
  }
}

void TdmaProtocol::receive(const Reception& r, std::vector<Delivery>& out) {
  if (o_.record_timeline) receptions_.push_back({r.receiver, r.packet.sender, r.packet.kind, r.packet.end, r.outcome});
  const bool data = r.packet.kind == PacketKind::data;
  if (data && r.receiver >= 1) {
    if (r.outcome == Outcome::collided) ++log_.collided;
    if (r.outcome == Outcome::lost) ++log_.lost;
    if (r.outcome == Outcome::out_of_range) ++log_.out_of_range;
    if (r.outcome == Outcome::blocked || r.outcome == Outcome::cut) ++log_.blocked;
    if (r.packet.sender >= 1) {
      long& run = loss_run_[static_cast<std::size_t>((r.receiver - 1) * n_ + r.packet.sender - 1)];
      run = r.outcome == Outcome::delivered ? 0 : run + 1;
      longest_run_ = std::max(longest_run_, run);
    }
  }
  if (r.outcome == Outcome::collided) explain_collision(r);
  if (r.outcome != Outcome::delivered || r.receiver == 0) return;
  Node& d = *nodes_[static_cast<std::size_t>(r.receiver)];
  const double t = r.packet.end;
  d.last_any = t;
  d.listening = false;
  if (r.packet.sender <= 1) d.last_reference = t;
  switch (r.packet.kind) {
    case PacketKind::sync:
      if (r.receiver == 1) node1_stamps_[r.packet.sequence] = d.clock.timestamp(t);
      else d.sync_stamps[r.packet.sequence] = d.clock.timestamp(t);
      while (d.sync_stamps.size() > 4) d.sync_stamps.erase(d.sync_stamps.begin());
      break;
    case PacketKind::timestamp: {
      const auto s = d.sync_stamps.find(r.packet.sequence);
      if (s != d.sync_stamps.end()) {
        d.sync.add(s->second, r.packet.stamp);
        d.sync_stamps.erase(s);
      }
      break;
    }
    case PacketKind::marker:
      if (r.receiver >= 2 && d.sync.ready()) {
        d.base_ref = d.sync.to_reference(d.clock.timestamp(t));
        d.base_frame = r.packet.sequence;
        d.has_base = true;
      }
      break;
    case PacketKind::data: {
      if (r.packet.sender == 0) break;
      Delivery del{r.receiver - 1, r.packet.sender - 1, r.packet.start, t, r.packet.position};
      log_.record(del);
      out.push_back(del);
      if (r.receiver < 2) break;
      d.heard_from = r.packet.sender;
      d.heard_start = d.clock.true_time(d.clock.timestamp(t) - channel_.airtime(o_.frame_bytes));
      // 6.2.2: without the reference, a packet of a lower-numbered node this frame fixes the slot.
      const long f = scheduled_frames_ - 1;
      const bool settled = d.plan_frame == f && (d.plan < 0 || d.plan_mode == SlotMode::synced);
      if (r.packet.sender < r.receiver && !settled)
        plan(r.receiver, d.heard_start + (r.receiver - r.packet.sender) * o_.slot, SlotMode::derived, f, t);
      break;
    }
    case PacketKind::request: break;
  }
}

std::vector<Delivery> TdmaProtocol::advance(double until, const Eigen::MatrixX2d& positions) {
  if (positions.rows() != n_) throw std::invalid_argument("TDMA: positions for " + std::to_string(positions.rows()) + " agents, expected " + std::to_string(n_));
  if (!(until >= now_)) throw std::invalid_argument("TDMA: advance to " + std::to_string(until) + " s, before the current time");
  Eigen::MatrixX2d cp(n_ + 1, 2);
  cp.row(0) = positions.row(0);
  cp.bottomRows(n_) = positions;
  std::vector<Delivery> out;
  while (!events_.empty() && events_.top().time < until) {
    const Event e = events_.top();
    events_.pop();
    now_ = e.time;
    for (const auto& r : channel_.settle(now_, cp)) receive(r, out);
    if (e.type == transmit_event) transmit(e, cp);
    else if (e.type == decide_event) decide(e.id, now_);
  }
  now_ = until;
  log_.end = until;
  return out;
}

std::map<SlotMode, long> TdmaProtocol::modes(int node) const {
  if (node < 1 || node > n_) throw std::invalid_argument("TDMA: node " + std::to_string(node) + " outside 1.." + std::to_string(n_));
  return nodes_[static_cast<std::size_t>(node)]->counts;
}

}  // namespace mast::dynamics::protocol
