#include "mast/dynamics/protocol/csma_ca.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace mast::dynamics::protocol {
namespace {

template <class T>
void require(bool ok, const char* field, T value, const char* limit) {
  if (ok) return;
  std::ostringstream m;
  m << "CSMA/CA " << field << " = " << value << " " << limit;
  throw std::invalid_argument(m.str());
}

// The MAC's back-off draws must not replay the channel's loss draws, which use `seed` directly.
std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

}  // namespace

void CsmaOptions::validate() const {
  require(rate_hz > 0 && std::isfinite(rate_hz), "rate_hz", rate_hz, "must be positive and finite");
  require(frame_bytes >= 1, "frame_bytes", frame_bytes, "must be at least 1");
  require(unit_backoff > 0 && std::isfinite(unit_backoff), "unit_backoff", unit_backoff, "s must be positive");
  require(cca > 0 && std::isfinite(cca), "cca", cca, "s must be positive");
  require(turnaround >= 0 && std::isfinite(turnaround), "turnaround", turnaround, "s must be at least 0");
  // 802.15.4 limits; BE <= 8 also keeps 2^BE - 1 back-off periods far from overflow.
  require(min_be >= 0, "min_be", min_be, "must be at least 0");
  require(max_be >= min_be, "max_be", max_be, "must be at least min_be");
  require(max_be <= 8, "max_be", max_be, "must be at most 8");
  require(max_backoffs >= 0 && max_backoffs <= 5, "max_backoffs", max_backoffs, "must be in 0..5");
  require(queue_limit >= 1, "queue_limit", queue_limit, "must be at least 1");
}

CsmaCa::CsmaCa(int agents, CsmaOptions options, ChannelOptions channel, std::uint64_t seed)
    : n_(agents), o_(options), channel_(std::move(channel), agents, seed),
      airtime_(channel_.airtime(o_.frame_bytes)), rng_(splitmix64(seed)),
      mac_(static_cast<std::size_t>(agents)), drops_(static_cast<std::size_t>(agents)), log_(agents) {
  o_.validate();
  // Carrier sense samples both ends of the CCA window; a frame shorter than it could slip between.
  require(airtime_ > o_.cca, "frame_bytes", o_.frame_bytes, "is too short: its airtime must exceed cca");
  std::uniform_real_distribution<double> phase(0.0, 1.0 / o_.rate_hz);
  for (int a = 0; a < n_; ++a) {
    mac_[static_cast<std::size_t>(a)].phase = phase(rng_);
    schedule(mac_[static_cast<std::size_t>(a)].phase, a, Step::generate);
  }
}

void CsmaCa::schedule(double t, int agent, Step s) { events_.push({t, order_++, agent, s}); }

std::vector<Delivery> CsmaCa::advance(double until, const Eigen::MatrixX2d& positions) {
  if (!(until > until_)) {
    std::ostringstream m;
    m << "CSMA/CA advance: until = " << until << " s must be after the previous " << until_ << " s";
    throw std::invalid_argument(m.str());
  }
  if (positions.rows() != n_)
    throw std::invalid_argument("CSMA/CA advance: positions for " + std::to_string(positions.rows()) + " agents, expected " + std::to_string(n_));
  // Events strictly before `until`: then every transmission starting before it is submitted, as
  // settle(until) requires; one starting at `until` itself may still be submitted next time.
  while (!events_.empty() && events_.top().t < until) {
    const Event e = events_.top();
    events_.pop();
    run(e, positions);
  }
  until_ = until;
  log_.end = until;
  return collect(channel_.settle(until, positions));
}

void CsmaCa::run(const Event& e, const Eigen::MatrixX2d& positions) {
  Mac& m = mac_[static_cast<std::size_t>(e.agent)];
  switch (e.step) {
    case Step::generate: generate(e.agent, e.t, positions); break;
    case Step::cca_start:
      m.sensed_busy = channel_.busy(e.agent, positions, e.t);
      schedule(e.t + o_.cca, e.agent, Step::cca_end);
      break;
    case Step::cca_end: assess(e.agent, e.t, positions); break;
    case Step::tx_start: transmit(e.agent, e.t); break;
    case Step::tx_end: finish(e.agent, e.t); break;
  }
}

void CsmaCa::generate(int a, double t, const Eigen::MatrixX2d& positions) {
  Mac& m = mac_[static_cast<std::size_t>(a)];
  CsmaDrops& d = drops_[static_cast<std::size_t>(a)];
  const Packet p{t, positions.row(a).transpose()};
  if (o_.latest_only && !m.queue.empty()) {
    m.queue.back() = p;  // the contention in progress carries on with the newer position
    ++d.superseded;
  } else if (!o_.latest_only && static_cast<int>(m.queue.size()) >= o_.queue_limit) {
    ++d.overflows;
    ++log_.dropped;
  } else {
    m.queue.push_back(p);
  }
  if (!m.active) start_attempt(a, t);
  // From the phase and a counter rather than t + period, so rounding does not accumulate.
  ++m.generated;
  schedule(m.phase + static_cast<double>(m.generated) / o_.rate_hz, a, Step::generate);
}

void CsmaCa::start_attempt(int a, double t) {
  Mac& m = mac_[static_cast<std::size_t>(a)];
  m.active = true;
  m.nb = 0;
  m.be = o_.min_be;
  back_off(a, t);
}

void CsmaCa::back_off(int a, double t) {
  const int be = mac_[static_cast<std::size_t>(a)].be;
  std::uniform_int_distribution<int> periods(0, (1 << be) - 1);
  schedule(t + periods(rng_) * o_.unit_backoff, a, Step::cca_start);
}

void CsmaCa::assess(int a, double t, const Eigen::MatrixX2d& positions) {
  Mac& m = mac_[static_cast<std::size_t>(a)];
  if (!m.sensed_busy && !channel_.busy(a, positions, t)) {
    m.committed = m.queue.front();  // from here on a newer position waits for the next packet
    m.queue.pop_front();
    schedule(t + o_.turnaround, a, Step::tx_start);
    return;
  }
  ++m.nb;
  m.be = std::min(m.be + 1, o_.max_be);
  if (m.nb <= o_.max_backoffs) {
    back_off(a, t);
    return;
  }
  m.queue.pop_front();  // channel access failure
  ++drops_[static_cast<std::size_t>(a)].access_failures;
  ++log_.dropped;
  finish(a, t);
}

void CsmaCa::transmit(int a, double t) {
  Mac& m = mac_[static_cast<std::size_t>(a)];
  Transmission tx;
  tx.sender = a;
  tx.start = t;
  tx.end = t + airtime_;
  tx.kind = PacketKind::data;
  tx.sequence = m.sequence++;
  tx.position = m.committed.position;
  channel_.submit(tx);
  sampled_[{a, tx.sequence}] = m.committed.sampled;
  ++log_.sent[static_cast<std::size_t>(a)];
  schedule(tx.end, a, Step::tx_end);
}

void CsmaCa::finish(int a, double t) {
  Mac& m = mac_[static_cast<std::size_t>(a)];
  m.active = false;
  if (!m.queue.empty()) start_attempt(a, t);
}

std::vector<Delivery> CsmaCa::collect(const std::vector<Reception>& receptions) {
  std::vector<Delivery> out;
  for (const Reception& r : receptions) {
    switch (r.outcome) {
      case Outcome::delivered: {
        const Delivery d{r.receiver, r.packet.sender, sampled_.at({r.packet.sender, r.packet.sequence}),
                         r.packet.end, r.packet.position};
        log_.record(d);
        out.push_back(d);
        break;
      }
      // Half-duplex loss only happens when two contenders cleared CCA together: a collision too.
      case Outcome::collided:
      case Outcome::receiver_busy: ++log_.collided; break;
      case Outcome::lost: ++log_.lost; break;
      case Outcome::out_of_range: ++log_.out_of_range; break;
      case Outcome::blocked:
      case Outcome::cut: ++log_.blocked; break;
    }
  }
  // Every settled transmission has a reception per other node, so all of them were seen.
  for (const Reception& r : receptions) sampled_.erase({r.packet.sender, r.packet.sequence});
  return out;
}

}  // namespace mast::dynamics::protocol
