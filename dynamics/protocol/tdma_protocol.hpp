#pragma once
// The TDMA protocol of thesis 6.2 as a discrete-event simulator on the shared radio channel:
// node 0 (the reference, on agent 0 beside node 1) and nodes 1..n.
//
// Setup (6.2.1): ten sync broadcasts of node 0 about 0.23 s apart (Table 6.1), each answered by
// node 1's timestamp packet; a node that hears both of a pair adds (own stamp, node 1's stamp)
// to its ReferenceSync. The slot start packet of node 0 follows and marks frame 0.
// Frame: n data slots of 20 ms in ascending node order, then the resync phase: node 1's request,
// node 0's sync packet, node 1's timestamp, and node 0's marker whose end starts the next frame.
//
// What a node k >= 2 does at the start of each frame (its own decision, from what it heard):
//   synced        heard node 0 or 1 within reference_timeout and has a sync fit: its slot is
//                 its own clock mapped through the fit;
//   derived       lost nodes 0 and 1 (6.2.2, link break) but heard a data packet of node j in
//                 the last frame: its slot starts (k - j) slots after j's packet began (mod the
//                 frame), re-derived from every packet it hears before its slot;
//   free_running  hears nobody (6.2.2, complete loss): keeps its slot on its stale fit for
//                 complete_loss_timeout (15 s) after the last reception, then only listens,
//                 dropping its fit, until it hears again and re-synchronises.
// A node whose computed start has already passed transmits at once if its slot is still open by
// its own reckoning, and skips the frame otherwise.
//
// The derived slot is measured from the start of j's packet (its arrival minus the known
// airtime): the thesis adds 20 ms to the arrival, which would delay every hop by one airtime.
#include <Eigen/Core>
#include <deque>
#include <map>
#include <memory>
#include <queue>
#include <string>
#include <vector>

#include "mast/dynamics/protocol/node_clock.hpp"
#include "mast/dynamics/protocol/packet_network.hpp"
#include "mast/dynamics/protocol/radio_channel.hpp"

namespace mast::dynamics::protocol {

struct TdmaProtocolOptions {
  double slot = 0.020;             // s per node (thesis)
  int frame_bytes = 20;            // bytes on the wire of every packet (the position frame)
  int sync_broadcasts = 10;        // setup broadcasts (thesis: ten)
  double sync_spacing = 0.23;      // s between them (Table 6.1)
  double sync_spacing_jitter = 0.004;  // s, uniform +- on each spacing (Table 6.1: 0.2245-0.2332)
  double timestamp_delay = 0.010;  // s from a sync packet's end to node 1's timestamp packet
  double allotment = 1.03;         // s from the last sync broadcast to the slot start packet
  double resync_phase = 0.2;       // s after the last slot: request, sync, timestamp, marker
  std::size_t sync_window = 10;    // pairs kept (thesis: the last ten)
  bool resync = true;              // send the resync phase's sync and timestamp packets
  double reference_timeout = 1.0;  // s without node 0 or 1 before a node stops trusting its fit
  double complete_loss_timeout = 15.0;  // s (thesis)
  bool record_timeline = true;     // keep every transmission and reception (figures)
  void validate(int agents) const;  // throws std::invalid_argument naming field, value, limit
  double frame(int agents) const { return agents * slot + resync_phase; }
};

enum class SlotMode { reference, synced, derived, free_running };
const char* to_string(SlotMode m);

struct TdmaTransmission {
  int node = 0;      // thesis numbering: 0 reference, 1..n agents
  PacketKind kind = PacketKind::data;
  long frame = -1;   // data frame (-1 during setup)
  double start = 0;  // s, true time
  double error = 0;  // s, start minus the ideal start of its slot (data packets)
  SlotMode mode = SlotMode::reference;
};

struct TdmaReception {
  int receiver = 0, sender = 0;  // thesis numbering
  PacketKind kind = PacketKind::data;
  double time = 0;               // s, end of the packet
  Outcome outcome = Outcome::delivered;
};

struct TdmaCollisionRecord {
  double time = 0;
  int receiver = 0, first = 0, second = 0;
  std::string why;
};

class TdmaProtocol : public PacketNetwork {
 public:
  /// clocks[k] is the clock of node k+1 (clocks[0]: node 1, the reference clock). Throws
  /// std::invalid_argument for fewer than 2 agents or invalid options.
  TdmaProtocol(std::vector<ClockParameters> clocks, TdmaProtocolOptions options,
               ChannelOptions channel, std::uint64_t seed);
  ~TdmaProtocol() override;
  std::string name() const override { return "TDMA"; }
  int agents() const override { return n_; }
  std::vector<Delivery> advance(double until, const Eigen::MatrixX2d& positions) override;
  const TrafficLog& log() const override { return log_; }

  double setup_time() const { return setup_; }           // s, the slot start packet (Table 6.1)
  const std::vector<double>& sync_times() const { return sync_times_; }  // s, setup broadcasts
  double frame_length() const { return o_.frame(n_); }  // s, on node 1's clock
  double frame_start(long frame) const { return ideal_start(1, frame); }  // s, true time
  double guard() const { return o_.slot - channel_.airtime(o_.frame_bytes); }
  double max_sync_error() const { return max_error_; }   // s, over synced and derived packets
  long channel_collisions() const { return channel_.collisions(); }
  const std::vector<TdmaCollisionRecord>& collisions() const { return collisions_; }
  const std::vector<TdmaTransmission>& transmissions() const { return timeline_; }
  const std::vector<TdmaReception>& receptions() const { return receptions_; }
  /// The longest run of data packets in a row that one agent failed to receive from another:
  /// TDMA's worst outage is at most (1 + this) frames plus twice the largest slot error.
  long longest_loss_run() const { return longest_run_; }
  /// That bound, s: (1 + longest_loss_run()) frames + twice the largest slot error.
  double outage_bound() const {
    return static_cast<double>(1 + longest_run_) * frame_length() + 2 * max_error_ + 1e-9;
  }
  /// Data packets node k (1..n) sent in each mode.
  std::map<SlotMode, long> modes(int node) const;

 private:
  struct Node;
  struct Event {
    double time;
    int type;  // 0 settle, 1 transmit, 2 decide a frame
    int node;
    long id;
    bool operator>(const Event& e) const { return time > e.time || (time == e.time && type > e.type); }
  };
  void schedule_reference();
  void decide(long frame, double now);
  void plan(int node, double start, SlotMode mode, long frame, double now);
  void transmit(const Event& e, const Eigen::MatrixX2d& channel_positions);
  void receive(const Reception& r, std::vector<Delivery>& out);
  void explain_collision(const Reception& r);
  double ideal_start(int node, long frame) const;

  TdmaProtocolOptions o_;
  int n_;
  RadioChannel channel_;
  std::vector<std::unique_ptr<Node>> nodes_;  // index = thesis node number, 0..n
  std::priority_queue<Event, std::vector<Event>, std::greater<Event>> events_;
  struct Planned {
    int node;
    PacketKind kind;
    long seq, frame;
    double start, error;
    SlotMode mode;
  };
  std::map<long, Planned> planned_;
  long next_id_ = 0;
  double setup_ = 0, r0_ = 0, now_ = 0, max_error_ = 0;
  std::vector<double> sync_times_;
  long scheduled_frames_ = 0;
  TrafficLog log_;
  std::vector<TdmaTransmission> timeline_;
  std::vector<TdmaReception> receptions_;
  std::vector<TdmaCollisionRecord> collisions_;
  std::deque<TdmaTransmission> recent_;  // the last few transmissions, to explain collisions
  std::vector<long> loss_run_;  // (receiver - 1) * n + sender - 1: data packets missed in a row
  long longest_run_ = 0;
  std::map<long, double> node1_stamps_;  // node 1's stamps of sync packets, by sequence
  std::mt19937_64 rng_;
};

}  // namespace mast::dynamics::protocol
