#pragma once
// Collisions of lane-less traffic: overlaps of the vehicles' footprints (traffic_scene.hpp:
// axis-aligned rectangles, length along Y, width along X) and the smallest separation between
// them. The model of thesis 7.3 tracks centres and has no collision term, so a run can bring
// footprints together; the simulation measures it at every graph update.
//
// For footprints a and b the gaps along each axis are
//   gap_x = |x_a - x_b| - (w_a + w_b) / 2,   gap_y = |y_a - y_b| - (l_a + l_b) / 2.
// They overlap when both gaps are negative (touching is not an overlap); the penetration depth
// is then min(-gap_x, -gap_y), the shortest translation that separates them. Otherwise their
// separation (the Euclidean distance between the rectangles) is gap_x when gap_y <= 0, gap_y
// when gap_x <= 0, and sqrt(gap_x^2 + gap_y^2) when both are positive (0 for touching
// footprints and for overlapping ones).
//
// footprint_contacts scans the vehicles in their order along the road: a pair can only overlap
// when |y_a - y_b| < (l_a + l_b) / 2, and a pair is only closer than the best separation found
// so far when |y_a - y_b| - (l_a + l_max) / 2 is below it, so each vehicle looks ahead over a
// window of about a vehicle length plus that separation. footprint_contacts_all_pairs tests
// every pair with the same formulas: the reference for tests.
#include <limits>
#include <vector>

#include "mast/dynamics/traffic/traffic_scene.hpp"

namespace mast::common {
class ChunkPool;
}

namespace mast::dynamics::traffic {

struct FootprintOverlap {
  int a = -1, b = -1;  // vehicle ids, a < b
  double depth = 0;    // m, penetration depth, > 0
  bool operator==(const FootprintOverlap&) const = default;
};

struct SceneContacts {
  std::vector<FootprintOverlap> overlaps;  // sorted by (a, b)
  // m, smallest separation over all pairs (0 when some overlap or touch; +inf for < 2 vehicles)
  double min_separation = std::numeric_limits<double>::infinity();
  int closest_a = -1, closest_b = -1;  // the pair at min_separation: the smallest (a, b) of ties
};

/// Gaps of two footprints along X and Y (m, negative when their projections overlap).
struct FootprintGaps {
  double x = 0, y = 0;
};
FootprintGaps footprint_gaps(const Vehicle& a, const Vehicle& b);
/// Separation of two footprints by the rule above (m, 0 when they touch or overlap).
double footprint_separation(const FootprintGaps& g);

/// Overlaps and the closest pair of a scene, scanning in the order along the road. `order` is
/// the workspace of sort_by_key (sorted_order.hpp): the previous call's order makes the sort
/// O(n) when the vehicles moved little.
/// With a pool, the scan runs in chunks of the order along the road (the same result).
void footprint_contacts(const TrafficScene& scene, std::vector<int>& order, SceneContacts& out,
                        common::ChunkPool* pool = nullptr);
SceneContacts footprint_contacts(const TrafficScene& scene);

/// The same from every pair (O(n^2)).
SceneContacts footprint_contacts_all_pairs(const TrafficScene& scene);

/// Overlaps accumulated over a run: one event per (pair, instant) with overlapping footprints.
struct OverlapRecord {
  long events = 0;
  long instants = 0;  // instants checked
  double first_t = std::numeric_limits<double>::quiet_NaN();  // s, first instant with an overlap
  int first_a = -1, first_b = -1;  // the deepest pair at first_t
  double max_depth = 0;            // m, largest penetration depth
  double max_depth_t = std::numeric_limits<double>::quiet_NaN();  // s
  int max_depth_a = -1, max_depth_b = -1;
  double min_separation = std::numeric_limits<double>::infinity();  // m, over the run
  double min_separation_t = std::numeric_limits<double>::quiet_NaN();  // s
  int min_separation_a = -1, min_separation_b = -1;

  /// Adds the contacts of the scene at time t (instants in increasing t).
  void add(double t, const SceneContacts& c);
  /// The same from a summary of the contacts: the number of overlaps, the deepest one (the
  /// smallest (a, b) among equal depths; ignored when count is 0) and the closest pair.
  void add(double t, long count, const FootprintOverlap& deepest, double min_separation, int closest_a,
           int closest_b);
};

/// Whether o goes before d as the deepest: d is none (a = -1), o is deeper, or as deep with a
/// smaller (a, b).
bool deeper_than(const FootprintOverlap& o, const FootprintOverlap& d);
/// The deepest of `overlaps` by deeper_than; a = -1 when there is none.
FootprintOverlap deepest_overlap(const std::vector<FootprintOverlap>& overlaps);

}  // namespace mast::dynamics::traffic
