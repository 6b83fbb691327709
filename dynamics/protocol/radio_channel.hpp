#pragma once
// The shared radio channel of the protocol simulators: links from positions
// and a range, wall segments that cut the line of sight, scripted link cuts (Fig. 6.5's
// obstacle as a time interval), per-packet loss from a Gilbert-Elliott chain per directed link
// (independent loss is the one-state special case), transmission time from the frame length
// and the bit rate, and collisions: a receiver loses every packet that overlaps in time another
// packet from a transmitter it can hear, and a half-duplex radio hears nothing while it sends.
//
// Use: submit transmissions in nondecreasing order of start (every protocol here is a discrete-
// event loop), then settle(horizon) finalises every transmission that ends by the horizon and
// returns what each node received. The caller promises that every transmission starting before
// the horizon has been submitted; settle throws common::InternalError (MAST_ASSERT) if a later submission breaks
// that promise. TDMA and CSMA/CA run on this same channel, so their numbers compare.
#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <map>
#include <random>
#include <string>
#include <vector>

namespace mast::dynamics::protocol {

/// Per-packet loss on one directed link: a two-state Markov chain advanced once per packet that
/// reaches the receiver (in range, not collided). Stationary loss and mean burst length below.
struct GilbertElliott {
  double good_to_bad = 0;  // per packet
  double bad_to_good = 1;  // per packet
  double loss_good = 0;    // loss probability in the good state
  double loss_bad = 1;     // ... in the bad state
  double stationary_bad() const;
  double mean_loss() const;     // stationary packet loss
  double mean_bad_run() const;  // packets, 1 / bad_to_good
  /// Throws std::invalid_argument naming the field for a probability outside [0, 1] or
  /// bad_to_good = 0 with good_to_bad > 0 (an absorbing bad state).
  void validate() const;
};

struct WallSegment {
  Eigen::Vector2d a, b;  // m
};

/// Nodes a and b (b = -1: every other node) out of contact during [from, to) s of true time.
/// With deaf_only, only what a would receive is cut (its receiver fails, 6.2.2's "complete loss
/// of reception"); the others still hear a.
struct LinkCut {
  int a = 0, b = -1;
  double from = 0, to = 0;
  bool deaf_only = false;
};

struct ChannelOptions {
  double range = 100;          // m, reception and carrier-sense range
  double bit_rate = 115200;    // bit/s to the radio (the thesis's serial link)
  int bits_per_byte = 10;      // 8N1
  GilbertElliott loss;         // per directed link
  std::vector<WallSegment> walls;
  std::vector<LinkCut> cuts;
  std::vector<std::pair<int, int>> perfect;  // pairs never cut or lost (nodes 0 and 1: adjacent)
  void validate() const;  // throws std::invalid_argument naming the field and value
};

enum class PacketKind { data, sync, timestamp, marker, request };
const char* to_string(PacketKind k);

struct Transmission {
  int sender = 0;
  double start = 0, end = 0;   // s, true time
  PacketKind kind = PacketKind::data;
  long sequence = 0;           // the sender's counter (RBS pairs match on it)
  Eigen::Vector2d position{0, 0};  // m, payload of a data packet: the sender's position
  double stamp = 0;            // payload of a timestamp packet: node 1's reception time (local s)
};

enum class Outcome { delivered, out_of_range, blocked, cut, collided, receiver_busy, lost };
const char* to_string(Outcome o);

struct Reception {
  int receiver = 0;
  Transmission packet;
  Outcome outcome = Outcome::delivered;
};

class RadioChannel {
 public:
  /// Nodes 0..nodes-1. Throws std::invalid_argument for nodes < 2 or invalid options.
  RadioChannel(ChannelOptions options, int nodes, std::uint64_t seed);

  double airtime(int bytes) const { return bytes * o_.bits_per_byte / o_.bit_rate; }
  int nodes() const { return n_; }
  const ChannelOptions& options() const { return o_; }

  /// Can b hear a at true time t with these positions (nodes x 2, m)? Range, walls and cuts;
  /// no loss draw. Symmetric but for deaf_only cuts.
  bool linked(int a, int b, const Eigen::MatrixX2d& positions, double t) const;
  Outcome link_state(int a, int b, const Eigen::MatrixX2d& positions, double t) const;

  void submit(const Transmission& tx);
  /// Is any transmission that `node` can hear on the air at true time t (carrier sense)?
  bool busy(int node, const Eigen::MatrixX2d& positions, double t) const;
  /// Finalises every submitted transmission that ends at or before `horizon`. Returns one
  /// Reception per (transmission, other node) with its outcome, in order of transmission end.
  /// Links are judged with the `positions` of this call (the window in which a transmission
  /// ends; at 1.7 ms packets the difference from its start is negligible).
  std::vector<Reception> settle(double horizon, const Eigen::MatrixX2d& positions);

  long collisions() const { return collisions_; }  // receptions lost to overlap

 private:
  bool lost(int from, int to);
  ChannelOptions o_;
  int n_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> unit_{0.0, 1.0};
  std::vector<std::uint8_t> bad_;  // Gilbert-Elliott state per directed link, from * n + to
  std::deque<Transmission> air_;   // submitted, in order of start; kept while they can overlap
  std::deque<bool> settled_;
  double last_start_ = -1e300, settled_to_ = -1e300, longest_ = 0;
  long collisions_ = 0;
};

}  // namespace mast::dynamics::protocol
