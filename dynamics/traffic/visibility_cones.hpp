#pragma once
// Visibility cones of lane-less traffic (thesis 7.2.1-7.2.2, Fig. 7.1-7.2).
//
// Each modelled driver has one cone ahead (for longitudinal motion) and one to each side (for
// lateral motion). A cone is the triangle with its apex at the driver's viewpoint, its axis
// along +Y (ahead), -X (left) or +X (right), full opening angle aov < 180 degrees and depth D
// along the axis:
//   ahead: apex (x, front), corners apex + D (-tan(aov_y/2), 1) and apex + D (tan(aov_y/2), 1)
//   left:  apex (left, y),  corners apex + D (-1, -tan(aov_x/2)) and apex + D (-1, tan(aov_x/2))
//   right: apex (right, y), corners apex + D (1, -tan(aov_x/2)) and apex + D (1, tan(aov_x/2))
// D is the configured range, cut to 1 m beyond the farthest footprint edge of the scene in that
// direction (ahead: the largest front; sideways: the road edge), so an unbounded range gives a
// triangle that holds everything the unbounded wedge would. The corners are rounded to doubles
// once; from then on the cone is that exact triangle.
//
// Vehicle j is inside driver i's cone when j's footprint (closed rectangle) intersects the
// closed triangle, decided by CGAL's exact predicates (Epick: filtered, exact fallback), so a
// footprint that only touches a cone edge counts and rounding never flips an answer. A driver
// never sees itself. Unmodelled drivers (M-bar) get cones too: they have no incoming edges in the
// dynamics (8.1.1), but they take their place in the layering (influence_graphs.hpp).
//
// cone_graphs finds candidates with an index over the footprint centres (sorted along the road,
// or a CGAL Kd-tree): a box query of the triangle's bounding box grown by the largest
// half-length and half-width (plus a margin for rounding) returns every vehicle whose
// footprint can touch the cone, then the exact test decides. The test first runs a
// separating-axis check in floating point with a margin far above its rounding error; only a
// footprint within that margin of touching goes to CGAL, so the answer is always the exact
// one. Building costs O(n log n) for the index plus one query per cone, O(log n + k) for k
// candidates: with a finite range and bounded density, O(n log n) for all graphs. (An
// unbounded range makes the cones reach the end of the road, and the graphs themselves have
// O(n^2) edges.) cone_graphs_brute_force tests every pair with CGAL's predicate alone.
//
// Threads: each driver's cones are independent, so the drivers are split in contiguous chunks
// over a common::ChunkPool and each writes only its own lists; the graphs do not depend on the
// number of threads.
//
// Verlet lists (ConeCandidates): a simulation moves every vehicle a little per step, so each
// driver keeps its candidates between steps: the vehicles whose centres were inside the union
// of its three query boxes grown by a skin s at the last rebuild. They hold every vehicle that
// can meet a cone now as long as (i) no vehicle has moved more than s/2 since the rebuild and
// (ii) no driver's query box has grown or moved out of its rebuild box by more than s/2; then
// a centre inside a box now was inside the grown box then. Both are checked at every step and
// any violation rebuilds all lists; the exact test then runs on the candidates only. Motion is
// measured relative to the traffic's mean motion along the road since the rebuild: shifting
// every vehicle by the same distance along Y moves every cone and every box by it and changes
// no graph, and on a road everyone moves forward, so absolute displacements would force a
// rebuild at every step. The graphs equal those built from scratch (tests; debug builds
// compare at every call).
#include <limits>
#include <vector>

#include "mast/dynamics/traffic/traffic_scene.hpp"

namespace mast::common {
class ChunkPool;
}

namespace mast::dynamics::traffic {

struct ConeOptions {
  double aov_y = 1.0471975511965976;  // rad, full angle of the cone ahead, in (0, pi); 60 deg
  double range_y = std::numeric_limits<double>::infinity();  // m, depth ahead, > 0
  double aov_x = 2.0943951023931953;  // rad, full angle of each side cone, in (0, pi); 120 deg
  double range_x = std::numeric_limits<double>::infinity();  // m, depth sideways, > 0
  // m, the largest front the cones ahead are cut at (1 m beyond it), at least the scene's;
  // NaN: the scene's own. A segment of a road (lane_less_segments.hpp) passes the whole road's,
  // so its cones are the whole road's triangles.
  double cut_front = std::numeric_limits<double>::quiet_NaN();
};

/// Workspace of the index over the centres sorted along the road, reused from build to build
/// (a simulation builds at every step; allocating it each time cost page faults).
struct SortedCentres {
  struct Footprint {
    double x, y, left, right, rear, front;  // m, centre and edges
  };
  std::vector<int> order;       // ids ascending by (centre y, id); the last build's starts the sort
  std::vector<double> key;      // centre y by id
  std::vector<double> y;        // centre y in `order`, for the binary search
  std::vector<Footprint> at;    // footprints in `order`: the scan reads them in sequence
};

/// Per vehicle i: the ids of the vehicles inside its cones, along the road: ascending by
/// (centre y, id), from every builder (the sorted index finds them in that order; sorting by
/// id cost a fifth of a scale-case step once the ids no longer follow y).
struct ConeGraphs {
  std::vector<std::vector<int>> ahead, left, right;
  SortedCentres search;  // workspace of the sorted index, reused by the next build
};

/// Throws std::invalid_argument naming the key, value and limit for an angle outside (0, pi)
/// (aov >= 180 degrees would let a driver see behind itself and make the graphs cyclic) or a
/// range that is not positive.
void validate_cone_options(const ConeOptions& options);

/// One cone as its three corners (apex first), as used by both builders. farthest_front: the
/// largest front() in the scene.
enum class ConeSide { ahead, left, right };
struct ConeTriangle {
  double x[3], y[3];
};
ConeTriangle cone_triangle(const TrafficScene& scene, int i, ConeSide side,
                           const ConeOptions& options, double farthest_front);

/// How cone_graphs finds candidates: centres sorted along the road (binary search, then a scan
/// of the window: the road is a strip, so one sorted axis is the natural index), or a CGAL
/// Kd-tree with a box query. Same answers (both are tested against the brute force); the sorted
/// index is the faster one on roads (docs/benchmarks.md).
enum class ConeSearch { sorted_y, kd_tree };

/// Candidates + exact test. Validates the scene and the options.
ConeGraphs cone_graphs(const TrafficScene& scene, const ConeOptions& options,
                       ConeSearch search = ConeSearch::sorted_y);
/// The same into `out`, reusing its lists' memory (for a simulation's rebuild at every step),
/// the drivers split over `pool` when given.
void cone_graphs(const TrafficScene& scene, const ConeOptions& options, ConeSearch search,
                 ConeGraphs& out, common::ChunkPool* pool = nullptr);

/// Verlet lists of cone candidates kept between calls (the rule above). Set `skin` (m, > 0)
/// before the first call; the rest is state.
struct ConeCandidates {
  double skin = 2;     // m, s
  long rebuilds = 0;   // calls that rebuilt the lists (the first one included)
  long reuses = 0;     // calls that kept them

  // State of the last rebuild.
  int n = -1;
  ConeOptions options;
  std::vector<double> x, y;                 // centres at the rebuild
  std::vector<double> window;               // per driver x0, x1, y0, y1: the grown box
  std::vector<std::vector<int>> candidates;  // per driver, ids
  SortedCentres search;                     // the sorted index's workspace
  // Workspace of one call.
  std::vector<char> invalid;
};

/// Cone graphs of `scene` from the Verlet lists in `lists`, rebuilding them when the rule above
/// asks for it (or when the scene's size or the options changed; a change of the vehicles'
/// sizes changes the query boxes, which (ii) checks).
/// Same graphs as cone_graphs; validates the scene, the options and the skin.
void cone_graphs(const TrafficScene& scene, const ConeOptions& options, ConeCandidates& lists,
                 ConeGraphs& out, common::ChunkPool* pool = nullptr);

/// Every pair, same triangles and predicate: the reference for tests.
ConeGraphs cone_graphs_brute_force(const TrafficScene& scene, const ConeOptions& options);

}  // namespace mast::dynamics::traffic
