#pragma once
// Influence graphs of lane-less traffic: Algorithm 7.2.1 and its lateral counterpart (thesis
// 7.1-7.2, 8.1).
//
// Longitudinal (Y). Nodes: the pseudo-leader a_0^y (a line across the road at leader_y moving
// at the preferred speed) and the vehicles, modelled or not. Vehicle j is seen by i when j is
// inside i's cone ahead; a_0^y is when its line crosses that cone (leader_y - front_i in
// [0, depth]: always, for an unbounded range). Unmodelled vehicles that have overtaken the
// pseudo-leader (y_j > leader_y) are not seen (8.2; the text's rule, not the inequality printed
// after it, which has the sign reversed). a_0^y is layer 0; every vehicle gets the longest path
// length from it (step 3 of Algorithm 7.2.1, computed in topological order), and only the tight
// edges are kept (step 4): the neighbours N_i of a modelled vehicle are the vehicles of the
// leading layer l(i) - 1 inside i's cone. Unmodelled vehicles (M-bar) have no incoming edges in
// the dynamics (8.1.1), but they stand in the layering where their footprints are: a car behind
// a truck follows the truck, not the car the truck follows. The graph is acyclic because a vehicle only sees footprints whose
// front is at or ahead of its own (aov < 180 degrees, Remark 7); a cycle needs overlapping
// footprints and is reported as an error.
//
// Assumption of Algorithm 7.2.1: a directed path from a_0^y to every modelled vehicle. A
// vehicle with nothing in its cone and the pseudo-leader out of range (or behind it) violates
// it; FreeVehicles::error reports that vehicle (default), FreeVehicles::preferred_speed lets
// it drive at the preferred speed alone (no position term: a pseudo-leader at infinity) and
// start a layering of its own (layer 1).
//
// Lateral (X). The same on the left cones with a_0^x (the left road edge, x = 0) as source and
// on the right cones with a_{n+1}^x (x = width); a road edge is always visible, so every
// vehicle has a path from both. Left neighbours get total weight 1/2 and right neighbours 1/2.
//
// Weights (8.4 item 1): inversely proportional to the distance from i (centre to centre; to
// the leader's line along Y; to a road edge along X), at least min_distance, normalised per
// vehicle (Y: sum 1; X: sum 1/2 per side).
#include <Eigen/SparseCore>
#include <cmath>
#include <vector>

#include "mast/dynamics/traffic/traffic_scene.hpp"
#include "mast/dynamics/traffic/visibility_cones.hpp"

namespace mast::common {
class ChunkPool;
}

namespace mast::dynamics::traffic {

inline constexpr int kPseudoLeader = -1;  // a_0^y
inline constexpr int kLeftEdge = -2;      // a_0^x, x = 0
inline constexpr int kRightEdge = -3;     // a_{n+1}^x, x = road width

/// Which of a vehicle's neighbour lists an edge belongs to.
enum class EdgeList { y, left, right };

/// Distance in the weights from vehicle (ax, ay) to the source of an edge: to the pseudo-leader's
/// line along Y, to a road edge along X, centre to centre for a vehicle at (bx, by); at least
/// `floor`. (bx, by are ignored for the pseudo-leader and the edges.) Templated so the identification can differentiate weights through positions.
template <class Scalar, class Other, class Leader>
Scalar edge_distance(int from, const Scalar& ax, const Scalar& ay, const Other& bx,
                     const Other& by, const Leader& leader_y, double road_width, double floor) {
  using std::sqrt;
  Scalar d;
  if (from == kPseudoLeader) {
    d = leader_y - ay;
  } else if (from == kLeftEdge) {
    d = ax;
  } else if (from == kRightEdge) {
    d = road_width - ax;
  } else {
    const Scalar dx = ax - bx, dy = ay - by;  // road scales: sqrt, not hypot
    d = sqrt(dx * dx + dy * dy);
  }
  if (!(d > floor)) d = ax * 0.0 + floor;  // a constant with ax's derivative size (AD)
  return d;
}

struct Influence {
  int from = 0;       // vehicle id, or kPseudoLeader / kLeftEdge / kRightEdge
  double weight = 0;  // w_ij > 0
  bool operator==(const Influence&) const = default;
};

enum class FreeVehicles { error, preferred_speed };

/// Layers fixed from outside, per vehicle (-1: compute it), in each graph: a road segment's
/// halo vehicles, whose layers their own segment computes (lane_less_segments.hpp). The other
/// vehicles get the longest-path layers over paths that stop at a given vehicle.
struct GivenLayers {
  std::vector<int> y, left, right;
  // Which graphs to lay out again; a false one is left as it is in the output, which must then
  // hold that graph of the same scene and cones (a later round of the segments' iteration, in
  // which only some given layers changed).
  bool redo_y = true, redo_left = true, redo_right = true;
};

struct InfluenceOptions {
  double leader_y = 0;  // m, position of a_0^y now
  FreeVehicles free_vehicles = FreeVehicles::error;
  double min_distance = 0.1;  // m, floor of the distance in the weights
  // Optional, sized to the scene; needs FreeVehicles::preferred_speed (reachability from a_0^y
  // is not settled through a given vehicle).
  const GivenLayers* given = nullptr;
  bool weights = true;  // false: every edge keeps weight 1 until reweight is called
  // Optional, sized to the scene: the ids that name its vehicles in error messages (a road
  // segment's global ids); nullptr: their indices in the scene.
  const std::vector<int>* names = nullptr;
};

/// Per vehicle (layers for every vehicle; neighbour lists empty for unmodelled ones). Neighbour
/// lists are sorted by `from`; the X
/// neighbours are kept per side (left: weights sum 1/2, right: 1/2).
struct InfluenceGraphs {
  std::vector<int> layer_y, layer_left, layer_right;
  std::vector<std::vector<Influence>> y, left, right;
  std::vector<char> free;  // 1: no path from a_0^y, drives at the preferred speed (policy)
  // Workspace of the layering orders, reused from step to step (the lateral ones only on the
  // error path: a cycle is reported through the sorted layering).
  std::vector<int> order_y, order_left, order_right;

  int size() const { return static_cast<int>(y.size()); }
  int layers_y() const;  // largest layer_y (0 when no vehicle is modelled)
  /// Same neighbour sets (ids only) for vehicle i in the Y and X graphs.
  bool same_neighbours(const InfluenceGraphs& other, int i) const;
};

/// Algorithm 7.2.1 on `cones` (from cone_graphs on the same scene and options). Throws
/// std::invalid_argument for a vehicle without a path from a_0^y (FreeVehicles::error) naming
/// it, its position and what it sees, or for a cycle (overlapping footprints) naming two of its
/// vehicles.
InfluenceGraphs influence_graphs(const TrafficScene& scene, const ConeGraphs& cones,
                                 const ConeOptions& cone_options, const InfluenceOptions& options);
/// The same into `out`, reusing its lists' memory; with a pool, the three layerings run side
/// by side and the weights in chunks (the same graphs for any number of threads).
void influence_graphs(const TrafficScene& scene, const ConeGraphs& cones,
                      const ConeOptions& cone_options, const InfluenceOptions& options,
                      InfluenceGraphs& out, common::ChunkPool* pool = nullptr);

/// Weights of the same edges recomputed from the distances in `scene` with the pseudo-leader
/// at leader_y (the rule above); per vehicle, in chunks on `pool` when given.
void reweight(InfluenceGraphs& g, const TrafficScene& scene, double leader_y, double min_distance,
              common::ChunkPool* pool = nullptr);

/// Laplacians over the modelled vehicles in the order `modelled` (ids), with entries
/// l_ij = -w_ij and l_ii = sum_j w_ij (7.1), edges from unmodelled vehicles left out.
/// Y: (k+1) x (k+1), node 0 = a_0^y, node r+1 = modelled[r]; row 0 is zero.
/// X: (k+2) x (k+2), node 0 = a_0^x, node r+1 = modelled[r], node k+1 = a_{n+1}^x; rows 0 and
/// k+1 are zero.
Eigen::SparseMatrix<double> longitudinal_laplacian(const InfluenceGraphs& g,
                                                   const std::vector<int>& modelled);
Eigen::SparseMatrix<double> lateral_laplacian(const InfluenceGraphs& g,
                                              const std::vector<int>& modelled);
/// D-bar of (8.2): diagonal, entry r = total Y weight modelled[r] gives to unmodelled vehicles.
Eigen::VectorXd unmodelled_weight(const InfluenceGraphs& g, const std::vector<int>& modelled);

/// The ids of the modelled vehicles, ascending.
std::vector<int> modelled_ids(const TrafficScene& scene);

}  // namespace mast::dynamics::traffic
