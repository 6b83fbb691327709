#pragma once
// The TDMA schedule of thesis 6.2.1 simulated frame by frame in true time:
// reference-broadcast synchronisation of nodes 2..n to node 1 (ten broadcasts of node 0), the
// slot start, 20 ms slots in ascending node order, and re-synchronisation at the end of every
// frame with a sliding window of ten. Each node starts its transmission when its own clock,
// mapped through its synchronisation, says its slot has begun; a transmission lasts the frame's
// length at the radio's serial rate. Two transmissions that overlap in true time collide at
// every receiver in range (here: all, the radio range and losses come with the full protocol
// simulator); each collision is recorded with the two nodes' synchronisation errors, the guard
// time and the frame.
//
// Not here: links, losses and the contingency rules (tdma_protocol.hpp), CSMA/CA (csma_ca.hpp),
// co-simulation (consensus_cosimulation.hpp).
#include <string>
#include <vector>

#include "mast/dynamics/protocol/node_clock.hpp"

namespace mast::dynamics::protocol {

struct TdmaOptions {
  double slot = 0.020;          // s, per node (thesis: 20 ms)
  double resync_window = 0.020;  // s, after the last slot: the sync broadcast of node 0
  int sync_broadcasts = 10;     // initial RBS broadcasts (thesis: ten)
  double sync_spacing = 0.23;   // s between them (Table 6.1: about 0.23 s)
  double allotment = 1.0;       // s from the last sync broadcast to the slot start packet
  int frame_bytes = 20;         // bytes on the wire (the position frame: 20)
  double baud = 115200;         // serial rate to the radio, 10 bits per byte (8N1)
  bool resync = true;           // re-synchronise at the end of every frame
  std::size_t sync_window = 10;  // pairs kept (thesis: ten)
};

struct TdmaCollision {
  int frame = 0;
  int first = 0, second = 0;    // nodes, first transmits earlier
  double time = 0;              // s, true time the overlap begins
  double overlap = 0;           // s
  double error_first = 0, error_second = 0;  // s, start minus the ideal start, each node
  std::string why;
};

struct TdmaRun {
  double guard = 0;             // s, slot minus transmission time
  double transmission = 0;      // s
  double frame = 0;             // s, n slots + the resync window
  double setup = 0;             // s, true time of the slot start packet
  long transmissions = 0;
  double max_sync_error = 0;    // s, largest |start - ideal start| of any transmission
  std::vector<TdmaCollision> collisions;
};

/// Nodes 1..n are clocks[0..n-1] (clocks[0] is node 1, the reference). Throws
/// std::invalid_argument for fewer than 2 nodes, a transmission longer than a slot, or
/// non-positive times.
TdmaRun simulate_tdma_frames(const std::vector<ClockParameters>& clocks, int frames,
                             const TdmaOptions& options, std::uint64_t seed);

}  // namespace mast::dynamics::protocol
