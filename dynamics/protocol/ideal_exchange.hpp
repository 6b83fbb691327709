#pragma once
// An ideal periodic position exchange: the reference the real protocols (TDMA,
// CSMA/CA) are compared against, and the network under which the co-simulation must reproduce
// the sampled-data analysis of sampled_consensus.hpp.
//
// Exchanges happen at t_k = k * period, k = 0, 1, 2, ... (the first at t = 0). At each exchange
// every agent transmits once, and every other agent within `range` (m, Euclidean, <=) and, if a
// fixed link graph was given, adjacent to it, receives the packet instantly and without loss:
// Delivery.sampled = Delivery.received = t_k.
//
// The PacketNetwork interface holds the positions over a window, so the payload of an exchange
// at t_k is the position passed for the window containing t_k; it is the true position at t_k
// when t_k is the window start (choose window = period / m, m integer, for an exact exchange).
// An exchange belongs to the window [previous until, until): half-open, so that the exchange at
// a window boundary is sent with that window's (exact) positions. A tolerance of 1e-9 period
// absorbs the rounding of k * period against the caller's window boundaries.
#include <cmath>
#include <optional>

#include "mast/dynamics/graphs/communication_graph.hpp"
#include "mast/dynamics/protocol/packet_network.hpp"

namespace mast::dynamics::protocol {

class IdealExchange : public PacketNetwork {
 public:
  /// Throws std::invalid_argument unless agents >= 1, period > 0 and finite, range > 0.
  IdealExchange(int agents, double period, double range = INFINITY);
  /// A fixed link graph on top of the range (the static graphs of thesis 6.3.2, Experiment 2):
  /// j -> i is delivered only if i and j are adjacent in `links` (and within range).
  IdealExchange(const CommunicationGraph& links, double period, double range = INFINITY);

  std::string name() const override { return "ideal exchange"; }
  int agents() const override { return log_.agents(); }
  std::vector<Delivery> advance(double until, const Eigen::MatrixX2d& positions) override;
  const TrafficLog& log() const override { return log_; }

 private:
  bool linked(int receiver, int sender, const Eigen::MatrixX2d& positions) const;
  double period_, range_;
  std::optional<CommunicationGraph> links_;
  TrafficLog log_;
  long next_ = 0;      // index k of the next exchange
  double until_ = 0;   // s, the end of the last window
};

}  // namespace mast::dynamics::protocol
