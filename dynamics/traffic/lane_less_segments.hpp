#pragma once
// The lane-less simulation (lane_less_simulation.hpp, thesis 8.2) with the road cut into
// segments along Y, one per rank, for runs larger than one machine.
//
// Ownership. Rank r owns the vehicles whose front lies in [c_r, c_r+1) (c_0 = -inf,
// c_K = +inf), the cuts set at t = 0 so that each segment starts with about n / K vehicles and moving
// at the preferred speed v_y0, so that traffic moving as a whole stays balanced. A driver
// sees only footprints whose front is at or ahead of its own, so an owned vehicle's Y edges
// point into its own segment or forward.
//
// At every graph update:
//  1. Migration: vehicles whose front has crossed a cut move to the neighbouring rank, with
//     their last neighbour sets (to detect graph switches).
//  2. Halo: each rank sends its neighbours its vehicles whose centres lie within H of the cut,
//     H = the cones' reach along Y (range_y ahead; tan(aov_x / 2) times the side cones' depth,
//     at most the road's width + the widest vehicle + 1 m, to each side; at least the longest
//     vehicle, for the overlaps) + the longest vehicle + 1 m. These halo
//     vehicles (ghosts) complete every owned vehicle's cones and neighbours. The cones ahead
//     are cut at the whole road's largest front (one reduction), so each cone is the
//     one-rank triangle.
//  3. Layers: Algorithm 7.2.1's layers are longest paths, which cross the cuts. Each rank
//     layers its vehicles with its ghosts' layers given (GivenLayers), sends the layers its
//     neighbours hold as ghosts, and repeats until no ghost's layer changed on any rank. The
//     layers then satisfy the longest-path recursion at every vehicle, which has one solution
//     on an acyclic graph: the one-rank layers. The last update's layers start the iteration,
//     so a single round usually suffices (the rounds are counted).
//  4. RK4: each rank integrates its owned and its ghost rows; at every stage it computes the
//     owned rows' derivatives and receives the ghosts' rows from their owners, so the ghosts'
//     stages are the owners' to the last bit.
// The local scene lists owned and ghost vehicles in the order of their global ids, so cone
// lists (by centre y, then id) and neighbour lists (by id) come out in the one-rank order and
// every sum is taken in the same order: the trajectories, the graph switches and the overlap
// record equal the one-rank run's, bit for bit (tested with 2 and 3 segments on threads and with
// 2 and 3 MPI ranks). The smallest separation is the one-rank value whenever the closest pair is
// less than H apart.
//
// Limits (std::invalid_argument naming the option, thrown on every rank alike): every vehicle
// modelled (no tracks); a finite range_y; free_vehicles = preferred_speed (reachability from
// a_0^y is not carried across the cuts); no fixed_graph, min_hold, keep_graphs or cone_skin, and
// reweight_every_step (each keeps per-vehicle state of the local scene across updates); inner
// segments at least H + the longest vehicle long at t = 0. A vehicle that crosses a whole
// segment in one update stops the run on every rank, the rank that saw it naming it; so does a
// footprint that leaves the road by more than the widest vehicle (the halo would no longer
// cover its side cones), and layers that do not settle within 64 + 2 K rounds (a cycle of cone
// edges through both sides of a cut, which one rank reports as a cycle). Graph errors name the
// vehicles by their index in the segment's local scene.
#include <vector>

#include "mast/dynamics/traffic/lane_less_simulation.hpp"

namespace mast::dynamics::traffic {

/// How the segments talk: rank r's neighbours are r - 1 (behind) and r + 1 (ahead). Every rank
/// makes the same calls in the same order (each is a collective of the ranks).
class SegmentLink {
 public:
  virtual ~SegmentLink() = default;
  virtual int rank() const = 0;
  virtual int ranks() const = 0;
  /// Sends to_back to rank - 1 and to_front to rank + 1 (dropped where there is no such rank)
  /// and receives what those ranks sent this way (empty where there is none).
  virtual void exchange(const std::vector<double>& to_back, const std::vector<double>& to_front,
                        std::vector<double>& from_back, std::vector<double>& from_front) = 0;
  /// Element-wise maximum over the ranks, in place on every rank (same size everywhere).
  virtual void max_all(std::vector<double>& values) = 0;
  /// Every rank's vector on rank 0, in rank order; empty on the other ranks.
  virtual std::vector<std::vector<double>> gather(const std::vector<double>& mine) = 0;
};

/// The whole road on one rank (no neighbours): the same run as simulate_lane_less under the
/// limits above.
class WholeRoad : public SegmentLink {
 public:
  int rank() const override { return 0; }
  int ranks() const override { return 1; }
  void exchange(const std::vector<double>&, const std::vector<double>&, std::vector<double>& from_back,
                std::vector<double>& from_front) override {
    from_back.clear(), from_front.clear();
  }
  void max_all(std::vector<double>&) override {}
  std::vector<std::vector<double>> gather(const std::vector<double>& mine) override { return {mine}; }
};

/// What one rank exchanged over a run.
struct SegmentTraffic {
  int rank = 0;
  double cut_back = 0, cut_front = 0;  // m, the segment [cut_back, cut_front) of fronts at t = 0
  double cut_speed = 0;            // m/s, the cuts' speed (v_y0)
  double halo = 0;                 // m, H
  long owned_start = 0, owned_end = 0;  // vehicles owned at t = 0 and at the end
  long migrated_in = 0;            // vehicles received across the cuts
  long ghosts = 0;                 // halo vehicles received, summed over the halo exchanges
  long halo_exchanges = 0;         // one per update and one at the end
  long values_sent = 0;            // doubles sent to the neighbours (8 bytes each)
  long messages = 0;               // exchange calls (each one message per neighbour)
  long layer_rounds = 0;           // rounds of step 3, summed over the updates
  double seconds = 0;              // wall time of the run on this rank
  double link_seconds = 0;         // of which in the link's calls (exchanges, reductions)
};

struct LaneLessSegmentsResult {
  // On rank 0: the one-rank trace (samples of every vehicle, switches, overlaps, counts;
  // no graphs). On the others: the counts only.
  LaneLessTrace trace;
  SegmentTraffic traffic;                 // this rank's
  std::vector<SegmentTraffic> per_rank;   // rank 0: every rank's, in rank order
};

/// Every rank passes the same scene and options (the whole road at t = 0).
LaneLessSegmentsResult simulate_lane_less_segments(const TrafficScene& scene,
                                                   const LaneLessOptions& options,
                                                   SegmentLink& link);

}  // namespace mast::dynamics::traffic
