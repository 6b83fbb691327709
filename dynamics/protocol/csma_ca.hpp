#pragma once
// The CSMA/CA baseline: every agent broadcasts its position at a fixed rate
// with unslotted IEEE 802.15.4 CSMA/CA (what the XBee uses) on the same RadioChannel as TDMA,
// so the outage lengths the thesis cites for CSMA/CA (6.2: "up to 2 s", no bound on the delay)
// can be measured against TDMA's guaranteed slots.
//
// Per packet: NB = 0, BE = min_be; wait uniform{0..2^BE-1} unit back-off periods; clear channel
// assessment over `cca` s; clear -> transmit after `turnaround`; busy -> NB += 1,
// BE = min(BE + 1, max_be) and back off again, or give up (drop) when NB > max_backoffs.
// Broadcasts carry no acknowledgement, so there are no retries.
//
// Carrier sense samples the channel at the start and the end of the CCA window; frames are
// required to last longer than the CCA, so any frame overlapping the window is caught.
#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <queue>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "mast/dynamics/protocol/packet_network.hpp"
#include "mast/dynamics/protocol/radio_channel.hpp"

namespace mast::dynamics::protocol {

struct CsmaOptions {
  double rate_hz = 3;          // position packets per second per agent (TDMA's throughput per node)
  int frame_bytes = 20;        // same as TDMA's position frame
  double unit_backoff = 320e-6;  // s, aUnitBackoffPeriod (20 symbols at 250 kbit/s)
  double cca = 128e-6;         // s, 8 symbols
  double turnaround = 192e-6;  // s, aTurnaroundTime: CCA clear -> start of transmission
  int min_be = 3, max_be = 5;  // macMinBE, macMaxBE
  int max_backoffs = 4;        // macMaxCSMABackoffs: NB > this -> channel access failure, drop
  /// true: a new position replaces an unsent one (only the newest matters). false: FIFO of at
  /// most queue_limit unsent packets, a packet generated into a full queue is dropped.
  bool latest_only = true;
  int queue_limit = 16;
  /// Throws std::invalid_argument naming the field, its value and the limit it breaks.
  void validate() const;
};

/// Why packets never made it to the air, per agent.
struct CsmaDrops {
  long access_failures = 0;  // NB exceeded max_backoffs (counted in TrafficLog::dropped)
  long overflows = 0;        // FIFO full on generation (counted in TrafficLog::dropped)
  long superseded = 0;       // latest_only: replaced by a newer position before it was sent
};

class CsmaCa : public PacketNetwork {
 public:
  /// Agent k is channel node k (no reference node). Each agent's packet generation starts at a
  /// uniform random phase in [0, 1 / rate_hz). Throws std::invalid_argument for bad options or
  /// fewer than 2 agents.
  CsmaCa(int agents, CsmaOptions options, ChannelOptions channel, std::uint64_t seed);

  std::string name() const override { return "CSMA/CA"; }
  int agents() const override { return n_; }
  std::vector<Delivery> advance(double until, const Eigen::MatrixX2d& positions) override;
  const TrafficLog& log() const override { return log_; }

  const std::vector<CsmaDrops>& drops() const { return drops_; }
  const RadioChannel& channel() const { return channel_; }
  const CsmaOptions& options() const { return o_; }

 private:
  enum class Step { generate, cca_start, cca_end, tx_start, tx_end };
  struct Event {
    double t;
    long order;  // ties at equal t run in scheduling order, so a seed fixes the run
    int agent;
    Step step;
    bool operator>(const Event& e) const { return t != e.t ? t > e.t : order > e.order; }
  };
  struct Packet {
    double sampled = 0;
    Eigen::Vector2d position{0, 0};
  };
  struct Mac {
    std::deque<Packet> queue;  // unsent packets; the front is the one contending
    Packet committed;          // cleared CCA, in turnaround or on the air
    bool active = false;       // contending, in turnaround or transmitting
    bool sensed_busy = false;  // carrier at the start of the current CCA
    int nb = 0, be = 0;
    long generated = 0, sequence = 0;
    double phase = 0;
  };

  void schedule(double t, int agent, Step s);
  void run(const Event& e, const Eigen::MatrixX2d& positions);
  void generate(int a, double t, const Eigen::MatrixX2d& positions);
  void start_attempt(int a, double t);
  void back_off(int a, double t);
  void assess(int a, double t, const Eigen::MatrixX2d& positions);
  void transmit(int a, double t);
  void finish(int a, double t);
  std::vector<Delivery> collect(const std::vector<Reception>& receptions);

  int n_;
  CsmaOptions o_;
  RadioChannel channel_;
  double airtime_;
  std::mt19937_64 rng_;
  std::vector<Mac> mac_;
  std::vector<CsmaDrops> drops_;
  std::priority_queue<Event, std::vector<Event>, std::greater<Event>> events_;
  std::map<std::pair<int, long>, double> sampled_;  // (sender, sequence) on the air -> generation time
  long order_ = 0;
  double until_ = 0;
  TrafficLog log_;
};

}  // namespace mast::dynamics::protocol
