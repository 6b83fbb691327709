#include "mast/dynamics/traffic/footprint_overlaps.hpp"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <tuple>
#include <utility>

#include "mast/common/chunk_pool.hpp"
#include "mast/dynamics/traffic/vehicle_chunks.hpp"
#include "mast/dynamics/traffic/sorted_order.hpp"

namespace mast::dynamics::traffic {

namespace {

/// Takes pair (a, b) into `out`: an overlap when both gaps are negative, and the closest pair
/// (ties: the smallest ids).
void consider(const TrafficScene& scene, int a, int b, SceneContacts& out) {
  if (a > b) std::swap(a, b);
  const FootprintGaps g = footprint_gaps(scene.vehicles[static_cast<std::size_t>(a)],
                                         scene.vehicles[static_cast<std::size_t>(b)]);
  if (g.x < 0 && g.y < 0) out.overlaps.push_back({a, b, std::min(-g.x, -g.y)});
  const double s = footprint_separation(g);
  if (s < out.min_separation ||
      (s == out.min_separation && std::tie(a, b) < std::tie(out.closest_a, out.closest_b))) {
    out.min_separation = s;
    out.closest_a = a, out.closest_b = b;
  }
}

void clear(SceneContacts& out) {
  out.overlaps.clear();
  out.min_separation = std::numeric_limits<double>::infinity();
  out.closest_a = out.closest_b = -1;
}

bool by_pair(const FootprintOverlap& p, const FootprintOverlap& q) { return std::tie(p.a, p.b) < std::tie(q.a, q.b); }

void sort_overlaps(SceneContacts& out) { std::sort(out.overlaps.begin(), out.overlaps.end(), by_pair); }

}  // namespace

FootprintGaps footprint_gaps(const Vehicle& a, const Vehicle& b) {
  return {std::abs(a.x - b.x) - (a.width + b.width) / 2, std::abs(a.y - b.y) - (a.length + b.length) / 2};
}

double footprint_separation(const FootprintGaps& g) {
  if (g.x <= 0 && g.y <= 0) return 0;
  if (g.y <= 0) return g.x;
  if (g.x <= 0) return g.y;
  return std::sqrt(g.x * g.x + g.y * g.y);
}

void footprint_contacts(const TrafficScene& scene, std::vector<int>& order, SceneContacts& out,
                        common::ChunkPool* pool) {
  clear(out);
  const int n = scene.size();
  std::vector<double> key(static_cast<std::size_t>(n));
  double max_length = 0;
  for (int j = 0; j < n; ++j) {
    const Vehicle& v = scene.vehicles[static_cast<std::size_t>(j)];
    key[static_cast<std::size_t>(j)] = v.y;
    max_length = std::max(max_length, v.length);
  }
  sort_by_key(order, key);
  // Positions [begin, end) of the order, each looking ahead to the end of the road. The pruning
  // bound is the separation found so far in this range: a larger one than the whole scan's
  // prunes less, never wrongly, so the overlaps and the closest pair are the same however the
  // order is split.
  auto scan = [&](std::size_t begin, std::size_t end, SceneContacts& part) {
    for (std::size_t k = begin; k < end; ++k) {
      const int a = order[k];
      const Vehicle& va = scene.vehicles[static_cast<std::size_t>(a)];
      const double reach = (va.length + max_length) / 2;
      for (std::size_t q = k + 1; q < order.size(); ++q) {
        const int b = order[q];
        // gap_y of (a, b) is at least this (|y_b - y_a| = y_b - y_a in this order), so no later
        // vehicle is closer than the best pair or overlaps once it exceeds min_separation >= 0.
        const double lower = (key[static_cast<std::size_t>(b)] - va.y) - reach;
        if (lower > part.min_separation) break;
        consider(scene, a, b, part);
      }
    }
    sort_overlaps(part);
  };
  if (pool == nullptr || pool->threads() == 1) {
    scan(0, order.size(), out);
    return;
  }
  std::mutex parts_mutex;
  std::vector<std::pair<std::size_t, SceneContacts>> parts;
  pool->for_chunks(order.size(), kMinVehiclesPerChunk, [&](std::size_t begin, std::size_t end) {
    SceneContacts part;
    clear(part);
    scan(begin, end, part);
    const std::lock_guard<std::mutex> lock(parts_mutex);
    parts.emplace_back(begin, std::move(part));
  });
  std::sort(parts.begin(), parts.end(), [](const auto& p, const auto& q) { return p.first < q.first; });
  for (auto& [begin, part] : parts) {
    const std::size_t middle = out.overlaps.size();
    out.overlaps.insert(out.overlaps.end(), part.overlaps.begin(), part.overlaps.end());
    std::inplace_merge(out.overlaps.begin(), out.overlaps.begin() + static_cast<std::ptrdiff_t>(middle), out.overlaps.end(),
                       by_pair);
    if (part.min_separation < out.min_separation ||
        (part.min_separation == out.min_separation &&
         std::tie(part.closest_a, part.closest_b) < std::tie(out.closest_a, out.closest_b))) {
      out.min_separation = part.min_separation;
      out.closest_a = part.closest_a, out.closest_b = part.closest_b;
    }
  }
}

SceneContacts footprint_contacts(const TrafficScene& scene) {
  std::vector<int> order;
  SceneContacts out;
  footprint_contacts(scene, order, out);
  return out;
}

SceneContacts footprint_contacts_all_pairs(const TrafficScene& scene) {
  SceneContacts out;
  for (int a = 0; a < scene.size(); ++a)
    for (int b = a + 1; b < scene.size(); ++b) consider(scene, a, b, out);
  sort_overlaps(out);
  return out;
}

bool deeper_than(const FootprintOverlap& o, const FootprintOverlap& d) {
  return d.a < 0 || o.depth > d.depth || (o.depth == d.depth && std::tie(o.a, o.b) < std::tie(d.a, d.b));
}

FootprintOverlap deepest_overlap(const std::vector<FootprintOverlap>& overlaps) {
  FootprintOverlap deepest;
  for (const FootprintOverlap& o : overlaps)
    if (deeper_than(o, deepest)) deepest = o;
  return deepest;
}

void OverlapRecord::add(double t, const SceneContacts& c) {
  add(t, static_cast<long>(c.overlaps.size()), deepest_overlap(c.overlaps), c.min_separation, c.closest_a, c.closest_b);
}

void OverlapRecord::add(double t, long count, const FootprintOverlap& deepest, double separation, int closest_a,
                        int closest_b) {
  ++instants;
  events += count;
  if (count > 0 && std::isnan(first_t)) {
    first_t = t;
    first_a = deepest.a, first_b = deepest.b;
  }
  if (count > 0 && deepest.depth > max_depth) {
    max_depth = deepest.depth;
    max_depth_t = t;
    max_depth_a = deepest.a, max_depth_b = deepest.b;
  }
  if (separation < min_separation) {
    min_separation = separation;
    min_separation_t = t;
    min_separation_a = closest_a, min_separation_b = closest_b;
  }
}

}  // namespace mast::dynamics::traffic
