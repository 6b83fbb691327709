#include "mast/dynamics/protocol/radio_channel.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include "mast/common/assert.hpp"

namespace mast::dynamics::protocol {
namespace {

void require_probability(double p, const char* field) {
  if (!(p >= 0 && p <= 1)) {
    std::ostringstream m;
    m << "Gilbert-Elliott " << field << " = " << p << " is not a probability in [0, 1]";
    throw std::invalid_argument(m.str());
  }
}

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

// Do the closed segments pq and ab cross (touching counts: a wall's end blocks)?
bool segments_cross(const Eigen::Vector2d& p, const Eigen::Vector2d& q, const Eigen::Vector2d& a,
                    const Eigen::Vector2d& b) {
  const double d1 = cross(b - a, p - a), d2 = cross(b - a, q - a);
  const double d3 = cross(q - p, a - p), d4 = cross(q - p, b - p);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0)))
    return true;
  auto on = [](const Eigen::Vector2d& s, const Eigen::Vector2d& e, const Eigen::Vector2d& x, double d) {
    return d == 0 && std::min(s.x(), e.x()) <= x.x() && x.x() <= std::max(s.x(), e.x()) &&
           std::min(s.y(), e.y()) <= x.y() && x.y() <= std::max(s.y(), e.y());
  };
  return on(a, b, p, d1) || on(a, b, q, d2) || on(p, q, a, d3) || on(p, q, b, d4);
}

bool overlaps(const Transmission& a, const Transmission& b) { return a.start < b.end && b.start < a.end; }

}  // namespace

double GilbertElliott::stationary_bad() const {
  const double s = good_to_bad + bad_to_good;
  return s > 0 ? good_to_bad / s : 0.0;
}
double GilbertElliott::mean_loss() const {
  const double pb = stationary_bad();
  return (1 - pb) * loss_good + pb * loss_bad;
}
double GilbertElliott::mean_bad_run() const { return bad_to_good > 0 ? 1 / bad_to_good : INFINITY; }

void GilbertElliott::validate() const {
  require_probability(good_to_bad, "good_to_bad");
  require_probability(bad_to_good, "bad_to_good");
  require_probability(loss_good, "loss_good");
  require_probability(loss_bad, "loss_bad");
  if (good_to_bad > 0 && bad_to_good == 0)
    throw std::invalid_argument("Gilbert-Elliott bad_to_good = 0 with good_to_bad > 0: the bad state would never end");
}

void ChannelOptions::validate() const {
  std::ostringstream m;
  if (!(range > 0 && std::isfinite(range))) m << "channel range = " << range << " m must be positive";
  else if (!(bit_rate > 0 && std::isfinite(bit_rate))) m << "channel bit_rate = " << bit_rate << " must be positive";
  else if (bits_per_byte < 8) m << "channel bits_per_byte = " << bits_per_byte << " must be at least 8";
  for (const auto& c : cuts)
    if (m.str().empty() && !(c.from <= c.to)) m << "link cut of node " << c.a << ": from " << c.from << " s after to " << c.to << " s";
  if (!m.str().empty()) throw std::invalid_argument(m.str());
  loss.validate();
}

const char* to_string(PacketKind k) {
  switch (k) {
    case PacketKind::data: return "data";
    case PacketKind::sync: return "sync";
    case PacketKind::timestamp: return "timestamp";
    case PacketKind::marker: return "marker";
    case PacketKind::request: return "request";
  }
  return "?";
}

const char* to_string(Outcome o) {
  switch (o) {
    case Outcome::delivered: return "delivered";
    case Outcome::out_of_range: return "out_of_range";
    case Outcome::blocked: return "blocked";
    case Outcome::cut: return "cut";
    case Outcome::collided: return "collided";
    case Outcome::receiver_busy: return "receiver_busy";
    case Outcome::lost: return "lost";
  }
  return "?";
}

RadioChannel::RadioChannel(ChannelOptions options, int nodes, std::uint64_t seed)
    : o_(std::move(options)), n_(nodes), rng_(seed) {
  if (nodes < 2) throw std::invalid_argument("radio channel: needs at least 2 nodes, got " + std::to_string(nodes));
  o_.validate();
  for (const auto& [a, b] : o_.perfect)
    if (a < 0 || b < 0 || a >= n_ || b >= n_) throw std::invalid_argument("radio channel: perfect pair names a node outside 0.." + std::to_string(n_ - 1));
  bad_.assign(static_cast<std::size_t>(n_) * static_cast<std::size_t>(n_), 0);
}

Outcome RadioChannel::link_state(int a, int b, const Eigen::MatrixX2d& pos, double t) const {
  for (const auto& [x, y] : o_.perfect)
    if ((x == a && y == b) || (x == b && y == a)) return Outcome::delivered;
  for (const auto& c : o_.cuts) {
    const bool deaf = c.a == b && (c.b < 0 || c.b == a);  // the receiver b is c.a
    const bool pair = deaf || (!c.deaf_only && c.a == a && (c.b < 0 || c.b == b));
    if (pair && t >= c.from && t < c.to) return Outcome::cut;
  }
  const Eigen::Vector2d p = pos.row(a).transpose(), q = pos.row(b).transpose();
  if ((p - q).norm() > o_.range) return Outcome::out_of_range;
  for (const auto& w : o_.walls)
    if (segments_cross(p, q, w.a, w.b)) return Outcome::blocked;
  return Outcome::delivered;
}

bool RadioChannel::linked(int a, int b, const Eigen::MatrixX2d& pos, double t) const {
  return link_state(a, b, pos, t) == Outcome::delivered;
}

void RadioChannel::submit(const Transmission& tx) {
  if (tx.sender < 0 || tx.sender >= n_) throw std::invalid_argument("radio channel: sender " + std::to_string(tx.sender) + " outside the nodes");
  if (!(tx.end > tx.start)) throw std::invalid_argument("radio channel: a transmission must end after it starts");
  if (tx.start < last_start_ || tx.start < settled_to_) {
    std::ostringstream m;
    m << "radio channel: node " << tx.sender << " submitted a transmission starting at " << tx.start
      << " s, before one already submitted (" << last_start_ << " s) or the settled horizon ("
      << settled_to_ << " s)";
    common::internal_error(__FILE__, __LINE__, "tx.start >= last_start_ && tx.start >= settled_to_", m.str());
  }
  last_start_ = tx.start;
  longest_ = std::max(longest_, tx.end - tx.start);
  air_.push_back(tx);
  settled_.push_back(false);
}

bool RadioChannel::busy(int node, const Eigen::MatrixX2d& pos, double t) const {
  // air_ is in order of start: only the tail that started within `longest_` can be on the air.
  for (auto it = air_.rbegin(); it != air_.rend() && it->start > t - longest_ - 1e-12; ++it)
    if (it->sender != node && it->start <= t && t < it->end && linked(it->sender, node, pos, it->start)) return true;
  return false;
}

bool RadioChannel::lost(int from, int to) {
  auto& s = bad_[static_cast<std::size_t>(from) * static_cast<std::size_t>(n_) + static_cast<std::size_t>(to)];
  const bool loss = unit_(rng_) < (s ? o_.loss.loss_bad : o_.loss.loss_good);
  if (s) { if (unit_(rng_) < o_.loss.bad_to_good) s = 0; }
  else if (unit_(rng_) < o_.loss.good_to_bad) s = 1;
  return loss;
}

std::vector<Reception> RadioChannel::settle(double horizon, const Eigen::MatrixX2d& pos) {
  if (pos.rows() != n_) throw std::invalid_argument("radio channel: positions for " + std::to_string(pos.rows()) + " nodes, expected " + std::to_string(n_));
  std::vector<std::size_t> due;
  for (std::size_t k = 0; k < air_.size(); ++k)
    if (!settled_[k] && air_[k].end <= horizon) due.push_back(k);
  std::stable_sort(due.begin(), due.end(), [&](std::size_t a, std::size_t b) { return air_[a].end < air_[b].end; });
  std::vector<Reception> out;
  std::vector<std::size_t> overlapping;
  for (std::size_t k : due) {
    const Transmission& tx = air_[k];
    // Candidates start in (tx.start - longest_, tx.end): a window of the start-ordered deque.
    overlapping.clear();
    const auto first = std::lower_bound(air_.begin(), air_.end(), tx.start - longest_ - 1e-12,
                                        [](const Transmission& a, double t) { return a.start < t; });
    for (auto it = first; it != air_.end() && it->start < tx.end; ++it) {
      const auto m = static_cast<std::size_t>(it - air_.begin());
      if (m != k && overlaps(*it, tx)) overlapping.push_back(m);
    }
    for (int r = 0; r < n_; ++r) {
      if (r == tx.sender) continue;
      Outcome o = link_state(tx.sender, r, pos, tx.start);
      if (o == Outcome::delivered) {
        for (std::size_t m : overlapping)
          if (air_[m].sender == r) { o = Outcome::receiver_busy; break; }
      }
      if (o == Outcome::delivered) {
        for (std::size_t m : overlapping) {
          const auto& y = air_[m];
          if (y.sender != tx.sender && y.sender != r && linked(y.sender, r, pos, y.start)) {
            o = Outcome::collided;
            ++collisions_;
            break;
          }
        }
      }
      if (o == Outcome::delivered) {
        bool perfect = false;
        for (const auto& [x, y] : o_.perfect) perfect = perfect || (x == tx.sender && y == r) || (x == r && y == tx.sender);
        if (!perfect && lost(tx.sender, r)) o = Outcome::lost;
      }
      out.push_back({r, tx, o});
    }
    settled_[k] = true;
  }
  settled_to_ = std::max(settled_to_, horizon);
  // Keep what can still overlap an unsettled transmission (those start after horizon - longest).
  while (!air_.empty() && settled_.front() && air_.front().end < settled_to_ - longest_) {
    air_.pop_front();
    settled_.pop_front();
  }
  return out;
}

}  // namespace mast::dynamics::protocol
