#pragma once
// What a communication protocol offers the agents above it: advance the
// protocol through a window of true time with the agents' positions, and get back the data
// packets delivered in it. TDMA (tdma_protocol.hpp), CSMA/CA (csma_ca.hpp) and an ideal
// periodic exchange (ideal_exchange.hpp) implement it, so the consensus co-simulation and the
// experiments swap one for another.
//
// Agents are numbered 0..n-1: agent k is the thesis's node k+1 (node 0, TDMA's reference,
// rides on agent 0 and is not an agent).
//
// The traffic log holds the counts of (6.5)-(6.8) and the distributions of latencies and outages.
// (6.6) with errata 10 (docs/errata.md): eta_r,i = 1/(n-1) sum_{j != i} D_r,ij / D_t,j, where
// D_r,ij counts the packets node i received FROM node j (the thesis writes D_r,i, every packet i
// received).
#include <Eigen/Core>
#include <string>
#include <vector>

namespace mast::dynamics::protocol {

struct Delivery {
  int receiver = 0, sender = 0;  // agents
  double sampled = 0;            // s, true time the payload position was taken
  double received = 0;           // s, true time the packet was fully received
  Eigen::Vector2d position{0, 0};  // m, the sender's position at `sampled`
};

struct TrafficLog {
  explicit TrafficLog(int agents = 0);
  int agents() const { return static_cast<int>(sent.size()); }
  std::vector<long> sent;                     // D_t,i: data packets agent i transmitted
  Eigen::Matrix<long, Eigen::Dynamic, Eigen::Dynamic> received;  // (i, j): i got from j
  std::vector<double> latency;                // s, received - sampled, every delivery
  std::vector<double> outages;                // s, gaps between successive deliveries j -> i
                                              // (the wait for the first one is not a gap)
  Eigen::MatrixXd last_delivery;              // (i, j): s, NaN before the first
  Eigen::MatrixXd worst_outage;               // (i, j): s, longest gap so far
  long collided = 0, lost = 0, out_of_range = 0, blocked = 0, dropped = 0;
  double data_start = 0;  // s, when data transfer began (TDMA: the end of the slot start packet)
  double end = 0;         // s, the last advance
  void record(const Delivery& d);
  /// Longest gap of any pair (i, j) that had at least one delivery, counting the open gap
  /// from its last delivery to `end` (an outage that never ended is still an outage).
  double worst_outage_until_end() const;
};

/// (6.5): eta_t,i = D_t,i / D_t,1 (agent 0 is node 1). Throws std::invalid_argument if agent 0
/// sent nothing.
std::vector<double> transmission_efficiency(const TrafficLog& log);
/// (6.6) with errata 10. Senders that sent nothing are left out of the sum (and of n - 1).
std::vector<double> reception_efficiency(const TrafficLog& log);

struct EfficiencySummary {
  double eta_t = 0, eta_r = 0;        // (6.7), (6.8): mean over nodes, then over runs
  double eta_t_sd = 0, eta_r_sd = 0;  // spread of the per-run node means over runs
  int runs = 0;
};
EfficiencySummary summarise_efficiency(const std::vector<TrafficLog>& runs);

class PacketNetwork {
 public:
  virtual ~PacketNetwork() = default;
  virtual std::string name() const = 0;
  virtual int agents() const = 0;
  /// Runs the protocol from where it stopped up to true time `until` (> the previous until),
  /// with the agents' positions (agents x 2, m) held over the window; returns the data
  /// packets delivered in the window, in order of reception.
  virtual std::vector<Delivery> advance(double until, const Eigen::MatrixX2d& positions) = 0;
  virtual const TrafficLog& log() const = 0;
};

}  // namespace mast::dynamics::protocol
