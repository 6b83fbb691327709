// The only translation unit that includes CGAL (slow to compile): cones, Kd-tree, predicates.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Fuzzy_iso_box.h>
#include <CGAL/Kd_tree.h>
#include <CGAL/Search_traits_2.h>
#include <CGAL/Search_traits_adapter.h>
#include <CGAL/property_map.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <iterator>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "mast/common/assert.hpp"
#include "mast/common/chunk_pool.hpp"
#include "mast/dynamics/traffic/vehicle_chunks.hpp"
#include "mast/dynamics/traffic/sorted_order.hpp"
#include "mast/dynamics/traffic/visibility_cones.hpp"

namespace mast::dynamics::traffic {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_2;
using Triangle = Kernel::Triangle_2;
using Rectangle = Kernel::Iso_rectangle_2;
using PointAndId = std::tuple<Point, int>;
using TreeTraits =
    CGAL::Search_traits_adapter<PointAndId, CGAL::Nth_of_tuple_property_map<0, PointAndId>,
                                CGAL::Search_traits_2<Kernel>>;
using Tree = CGAL::Kd_tree<TreeTraits>;
using Box = CGAL::Fuzzy_iso_box<TreeTraits>;

Rectangle footprint(const Vehicle& v) {
  return Rectangle(Point(v.left(), v.rear()), Point(v.right(), v.front()));
}

Triangle to_cgal(const ConeTriangle& c) {
  return Triangle(Point(c.x[0], c.y[0]), Point(c.x[1], c.y[1]), Point(c.x[2], c.y[2]));
}

/// The cone lists' order: along the road, by (centre y, id).
auto along_road_less(const TrafficScene& scene) {
  return [&scene](int a, int b) {
    const double ya = scene.vehicles[static_cast<std::size_t>(a)].y, yb = scene.vehicles[static_cast<std::size_t>(b)].y;
    return ya < yb || (ya == yb && a < b);
  };
}

double farthest_front(const TrafficScene& scene, const ConeOptions& o) {
  double f = -std::numeric_limits<double>::infinity();
  for (const Vehicle& v : scene.vehicles) f = std::max(f, v.front());
  if (std::isnan(o.cut_front)) return f;
  if (o.cut_front < f) {  // it would shorten the cones of the vehicles beyond it to 1 m
    std::ostringstream msg;
    msg << "visibility cones: cut_front = " << o.cut_front << " m is behind the scene's largest front, " << f << " m";
    throw std::invalid_argument(msg.str());
  }
  return o.cut_front;
}

/// A cone prepared for the floating-point separating-axis test: its bounding box and its edges'
/// outward normals (1-norm scaled) with their offsets.
struct PreparedCone {
  ConeTriangle c;
  double xmin, xmax, ymin, ymax;
  double nx[3], ny[3], offset[3];
  int normals = 0;  // edges that are not axis-aligned (those are covered by the bounding box)
  double eps;
  bool degenerate = false;

  PreparedCone(const ConeTriangle& t, double eps_) : c(t), eps(eps_) {
    xmin = std::min({c.x[0], c.x[1], c.x[2]}), xmax = std::max({c.x[0], c.x[1], c.x[2]});
    ymin = std::min({c.y[0], c.y[1], c.y[2]}), ymax = std::max({c.y[0], c.y[1], c.y[2]});
    for (int e = 0; e < 3; ++e) {
      const int f = (e + 1) % 3, g = (e + 2) % 3;
      double x = c.y[f] - c.y[e], y = c.x[e] - c.x[f];  // a normal of edge e -> f
      if (x * (c.x[g] - c.x[e]) + y * (c.y[g] - c.y[e]) > 0) x = -x, y = -y;  // away from g
      const double norm = std::abs(x) + std::abs(y);
      if (norm == 0) {
        degenerate = true;
        norm_zero();
        return;
      }
      if (x == 0 || y == 0) continue;  // axis-aligned: the bounding-box test is this axis
      nx[normals] = x / norm, ny[normals] = y / norm;
      offset[normals] = nx[normals] * c.x[e] + ny[normals] * c.y[e];
      ++normals;
    }
  }
  void norm_zero() { for (int e = 0; e < 3; ++e) nx[e] = ny[e] = offset[e] = 0; }

  /// Separating-axis test in floating point with a margin: +1 when the footprint certainly
  /// meets the triangle, -1 when it certainly misses it, 0 when some axis is within eps of
  /// touching (then CGAL's exact predicate decides). Two convex polygons are disjoint exactly
  /// when one of their edge normals separates them; each margin below is a short sum of
  /// products whose rounding error is far below eps (eps is relative to the coordinates'
  /// size), so a +-1 answer is the exact one.
  int quick(const Vehicle& v) const { return quick(v.left(), v.right(), v.rear(), v.front()); }
  /// The same for the footprint [rx0, rx1] x [ry0, ry1].
  int quick(double rx0, double rx1, double ry0, double ry1) const {
    if (degenerate) return 0;
    double margin = std::min({xmax - rx0, rx1 - xmin, ymax - ry0, ry1 - ymin});
    if (margin < -eps) return -1;
    const double cx = (rx0 + rx1) / 2, cy = (ry0 + ry1) / 2, hx = (rx1 - rx0) / 2, hy = (ry1 - ry0) / 2;
    for (int e = 0; e < normals; ++e) {
      // Overlap along the normal: the triangle reaches offset, the footprint's nearest point
      // is n.centre - (|nx| hx + |ny| hy).
      const double m = offset[e] - (nx[e] * cx + ny[e] * cy - (std::abs(nx[e]) * hx + std::abs(ny[e]) * hy));
      if (m < -eps) return -1;
      margin = std::min(margin, m);
    }
    return margin > eps ? 1 : 0;
  }
};

// Out of line: CGAL's predicate needs a large stack frame that the quick path should not pay.
[[gnu::noinline]] bool exact_meets(const ConeTriangle& c, const Vehicle& v) {
  return CGAL::do_intersect(to_cgal(c), footprint(v));
}

inline bool meets(const PreparedCone& p, const Vehicle& v) {
  const int quick = p.quick(v);
  return quick != 0 ? quick > 0 : exact_meets(p.c, v);
}

/// The same for a footprint of the sorted index (v: the vehicle, read only for the exact test).
inline bool meets(const PreparedCone& p, const SortedCentres::Footprint& f, const Vehicle& v) {
  const int quick = p.quick(f.left, f.right, f.rear, f.front);
  return quick != 0 ? quick > 0 : exact_meets(p.c, v);
}

constexpr ConeSide kSides[3] = {ConeSide::ahead, ConeSide::left, ConeSide::right};

std::vector<int>& list_of(ConeGraphs& g, ConeSide side, int i) {
  auto& lists = side == ConeSide::ahead ? g.ahead : side == ConeSide::left ? g.left : g.right;
  return lists[static_cast<std::size_t>(i)];
}

/// n empty lists per cone, keeping the lists' capacity when g is reused.
void reset(ConeGraphs& g, int n) {
  for (auto* lists : {&g.ahead, &g.left, &g.right}) {
    lists->resize(static_cast<std::size_t>(n));
    for (auto& l : *lists) l.clear();
  }
}

ConeGraphs empty_graphs(int n) {
  ConeGraphs g;
  reset(g, n);
  return g;
}

void check_angle(const char* key, double value) {
  if (!(std::isfinite(value) && value > 0 && value < M_PI)) {
    std::ostringstream msg;
    msg << "visibility cones: " << key << " = " << value * 180 / M_PI
        << " degrees must be in (0, 180): a cone of 180 degrees or more sees behind the driver";
    throw std::invalid_argument(msg.str());
  }
}

void check_range(const char* key, double value) {
  if (!(value > 0)) {  // +inf allowed: unbounded
    std::ostringstream msg;
    msg << "visibility cones: " << key << " = " << value << " m must be > 0 (or unbounded)";
    throw std::invalid_argument(msg.str());
  }
}

}  // namespace

void validate_cone_options(const ConeOptions& o) {
  check_angle("aov_y", o.aov_y);
  check_angle("aov_x", o.aov_x);
  check_range("range_y", o.range_y);
  check_range("range_x", o.range_x);
  if (std::isinf(o.cut_front)) {
    std::ostringstream msg;
    msg << "visibility cones: cut_front = " << o.cut_front << " m must be finite (or NaN: the scene's own)";
    throw std::invalid_argument(msg.str());
  }
}

namespace {

ConeTriangle triangle_of(const TrafficScene& scene, int i, ConeSide side, const ConeOptions& o,
                         double farthest, double tan_y, double tan_x) {
  const Vehicle& v = scene.vehicles[static_cast<std::size_t>(i)];
  ConeTriangle c{};
  if (side == ConeSide::ahead) {
    const double depth = std::min(o.range_y, std::max(farthest - v.front(), 0.0) + 1.0);
    const double half = depth * tan_y;
    c.x[0] = v.x, c.y[0] = v.front();
    c.x[1] = v.x - half, c.y[1] = v.front() + depth;
    c.x[2] = v.x + half, c.y[2] = v.front() + depth;
  } else {
    const bool left = side == ConeSide::left;
    const double apex_x = left ? v.left() : v.right();
    const double to_edge = left ? apex_x : scene.road.width - apex_x;
    const double depth = std::min(o.range_x, std::max(to_edge, 0.0) + 1.0);
    const double half = depth * tan_x;
    const double far_x = left ? apex_x - depth : apex_x + depth;
    c.x[0] = apex_x, c.y[0] = v.y;
    // Counter-clockwise for both sides is not needed: CGAL's triangle predicates accept either.
    c.x[1] = far_x, c.y[1] = v.y - half;
    c.x[2] = far_x, c.y[2] = v.y + half;
  }
  return c;
}

}  // namespace

ConeTriangle cone_triangle(const TrafficScene& scene, int i, ConeSide side, const ConeOptions& o,
                           double farthest) {
  return triangle_of(scene, i, side, o, farthest, std::tan(o.aov_y / 2), std::tan(o.aov_x / 2));
}

ConeGraphs cone_graphs_brute_force(const TrafficScene& scene, const ConeOptions& o) {
  validate_scene(scene, false);
  validate_cone_options(o);
  const int n = scene.size();
  ConeGraphs g = empty_graphs(n);
  if (n == 0) return g;
  const double farthest = farthest_front(scene, o);
  std::vector<Rectangle> rects;
  rects.reserve(static_cast<std::size_t>(n));
  for (const Vehicle& v : scene.vehicles) rects.push_back(footprint(v));
  const double tan_y = std::tan(o.aov_y / 2), tan_x = std::tan(o.aov_x / 2);
  for (int i = 0; i < n; ++i) {
    for (ConeSide side : kSides) {
      const Triangle t = to_cgal(triangle_of(scene, i, side, o, farthest, tan_y, tan_x));
      std::vector<int>& out = list_of(g, side, i);
      for (int j = 0; j < n; ++j)
        if (j != i && CGAL::do_intersect(t, rects[static_cast<std::size_t>(j)])) out.push_back(j);
      std::sort(out.begin(), out.end(), along_road_less(scene));  // the lists' order
    }
  }
  return g;
}

namespace {

void for_drivers(common::ChunkPool* pool, int n, const std::function<void(std::size_t, std::size_t)>& body) {
  if (pool != nullptr) {
    pool->for_chunks(static_cast<std::size_t>(n), kMinVehiclesPerChunk, body);
  } else {
    body(0, static_cast<std::size_t>(n));
  }
}

/// What every driver's queries share: the cones' reach, the largest half sizes, and the margin
/// that covers the rounding of x +- w/2 and of the growth of the boxes.
struct ConeSetup {
  double farthest, tan_y, tan_x, half_length = 0, half_width = 0, extent, margin;

  ConeSetup(const TrafficScene& scene, const ConeOptions& o)
      : farthest(farthest_front(scene, o)), tan_y(std::tan(o.aov_y / 2)), tan_x(std::tan(o.aov_x / 2)),
        extent(scene.road.width) {
    for (const Vehicle& v : scene.vehicles) {
      half_length = std::max(half_length, v.length / 2);
      half_width = std::max(half_width, v.width / 2);
      extent = std::max(extent, std::abs(v.y) + v.length);
    }
    margin = 1e-6 + 1e-12 * extent;
  }
};

/// One cone of a driver with its candidate box: every vehicle whose centre lies in the
/// triangle's bounding box grown by the largest half sizes (a footprint touching the triangle
/// has its centre there).
struct Query {
  PreparedCone cone;
  double x0, x1, y0, y1;

  bool holds(double x, double y) const { return y >= y0 && y <= y1 && x >= x0 && x <= x1; }
};

/// Centres sorted along the road: a window of y is a binary search and a scan of the
/// footprints stored in that order.
struct SortedIndex {
  const SortedCentres& w;

  SortedIndex(const TrafficScene& scene, SortedCentres& workspace) : w(workspace) {
    const auto n = static_cast<std::size_t>(scene.size());
    workspace.key.resize(n);
    for (std::size_t j = 0; j < n; ++j) workspace.key[j] = scene.vehicles[j].y;
    sort_by_key(workspace.order, workspace.key);  // from the previous build's order when it is reused
    workspace.y.resize(n);
    workspace.at.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      const Vehicle& v = scene.vehicles[static_cast<std::size_t>(workspace.order[k])];
      workspace.y[k] = v.y;
      workspace.at[k] = {v.x, v.y, v.left(), v.right(), v.rear(), v.front()};
    }
  }
  int id(std::size_t k) const { return w.order[k]; }
  /// f(k) for every position k with y0 <= y[k] <= y1.
  template <class F>
  void scan(double y0, double y1, F f) const {
    auto k = static_cast<std::size_t>(std::lower_bound(w.y.begin(), w.y.end(), y0) - w.y.begin());
    for (; k < w.y.size() && w.y[k] <= y1; ++k) f(k);
  }
};

struct DriverQueries {
  Query q[3];  // ahead, left, right (kSides)

  DriverQueries(const TrafficScene& scene, int i, const ConeOptions& o, const ConeSetup& c)
      : q{query(scene, i, ConeSide::ahead, o, c), query(scene, i, ConeSide::left, o, c),
          query(scene, i, ConeSide::right, o, c)} {}

  static Query query(const TrafficScene& scene, int i, ConeSide side, const ConeOptions& o, const ConeSetup& c) {
    const ConeTriangle t = triangle_of(scene, i, side, o, c.farthest, c.tan_y, c.tan_x);
    double size = c.extent;
    for (int k = 0; k < 3; ++k) size = std::max({size, std::abs(t.x[k]), std::abs(t.y[k])});
    const PreparedCone cone(t, 1e-10 * (1 + size));  // eps: see PreparedCone::quick
    return Query{cone, cone.xmin - c.half_width - c.margin, cone.xmax + c.half_width + c.margin,
                 cone.ymin - c.half_length - c.margin, cone.ymax + c.half_length + c.margin};
  }
  /// The box that covers the three: x0, x1, y0, y1.
  std::array<double, 4> union_box() const {
    return {std::min({q[0].x0, q[1].x0, q[2].x0}), std::max({q[0].x1, q[1].x1, q[2].x1}),
            std::min({q[0].y0, q[1].y0, q[2].y0}), std::max({q[0].y1, q[1].y1, q[2].y1})};
  }
  /// Tests candidate j (centre x, y) against the three cones, appending it to i's lists.
  void test(ConeGraphs& g, int i, int j, const Vehicle& v) const {
    for (int k = 0; k < 3; ++k)
      if (q[k].holds(v.x, v.y) && meets(q[k].cone, v)) list_of(g, kSides[k], i).push_back(j);
  }
  /// The same for position k of the sorted index.
  void test(ConeGraphs& g, int i, const SortedIndex& index, std::size_t k, const TrafficScene& scene) const {
    const SortedCentres::Footprint& f = index.w.at[k];
    for (int c = 0; c < 3; ++c)
      if (q[c].holds(f.x, f.y) && meets(q[c].cone, f, scene.vehicles[static_cast<std::size_t>(index.id(k))]))
        list_of(g, kSides[c], i).push_back(index.id(k));
  }
};

// The lists' order: along the road, by (centre y, id), which is the order in which the sorted
// index's scan finds them, so that builder needs no sort. The other builders sort into it:
// the Verlet lists' candidates are in the order of their rebuild, nearly this one, where
// insertion sort is O(k) (it gives up for std::sort after 4 k moves).
void sort_along_road(std::vector<int>& l, const TrafficScene& scene) {
  const auto less = along_road_less(scene);
  std::size_t moves = 0;
  const std::size_t cap = 4 * l.size();
  for (std::size_t i = 1; i < l.size() && moves <= cap; ++i) {
    const int v = l[i];
    std::size_t j = i;
    for (; j > 0 && less(v, l[j - 1]); --j) l[j] = l[j - 1];
    l[j] = v;
    moves += i - j;
  }
  if (moves > cap) std::sort(l.begin(), l.end(), less);
}

void sort_lists(ConeGraphs& g, int i, const TrafficScene& scene) {
  for (ConeSide side : kSides) sort_along_road(list_of(g, side, i), scene);
}

}  // namespace

ConeGraphs cone_graphs(const TrafficScene& scene, const ConeOptions& o, ConeSearch search) {
  ConeGraphs g;
  cone_graphs(scene, o, search, g);
  return g;
}

void cone_graphs(const TrafficScene& scene, const ConeOptions& o, ConeSearch search, ConeGraphs& g,
                 common::ChunkPool* pool) {
  validate_scene(scene, false);
  validate_cone_options(o);
  const int n = scene.size();
  reset(g, n);
  if (n == 0) return;
  const ConeSetup setup(scene, o);
  if (search == ConeSearch::sorted_y) {
    const SortedIndex index(scene, g.search);
    for_drivers(pool, n, [&](std::size_t begin, std::size_t end) {
      for (auto i = static_cast<int>(begin); i < static_cast<int>(end); ++i) {
        const DriverQueries dq(scene, i, o, setup);
        const std::array<double, 4> box = dq.union_box();  // one scan covers the three boxes
        index.scan(box[2], box[3], [&](std::size_t k) {
          if (index.id(k) != i) dq.test(g, i, index, k, scene);
        });  // found along the road: already in the lists' order
      }
    });
    return;
  }
  std::vector<PointAndId> centres;
  centres.reserve(static_cast<std::size_t>(n));
  for (int j = 0; j < n; ++j)
    centres.emplace_back(Point(scene.vehicles[static_cast<std::size_t>(j)].x, scene.vehicles[static_cast<std::size_t>(j)].y), j);
  Tree tree(centres.begin(), centres.end());
  tree.build();  // before the threads search it concurrently
  for_drivers(pool, n, [&](std::size_t begin, std::size_t end) {
    std::vector<PointAndId> found;
    for (auto i = static_cast<int>(begin); i < static_cast<int>(end); ++i) {
      const DriverQueries dq(scene, i, o, setup);
      for (int k = 0; k < 3; ++k) {
        const Query& q = dq.q[k];
        found.clear();
        tree.search(std::back_inserter(found), Box(Point(q.x0, q.y0), Point(q.x1, q.y1)));
        for (const PointAndId& p : found) {
          const int j = std::get<1>(p);
          if (j != i && meets(q.cone, scene.vehicles[static_cast<std::size_t>(j)]))
            list_of(g, kSides[k], i).push_back(j);
        }
      }
      sort_lists(g, i, scene);
    }
  });
}

void cone_graphs(const TrafficScene& scene, const ConeOptions& o, ConeCandidates& lists, ConeGraphs& g,
                 common::ChunkPool* pool) {
  validate_scene(scene, false);
  validate_cone_options(o);
  if (!(std::isfinite(lists.skin) && lists.skin > 0)) {
    std::ostringstream msg;
    msg << "visibility cones: Verlet skin = " << lists.skin << " m must be > 0 and finite";
    throw std::invalid_argument(msg.str());
  }
  const int n = scene.size();
  reset(g, n);
  if (n == 0) return;
  const ConeSetup setup(scene, o);
  const double s = lists.skin;
  // Rounding of the displacements and of the shifted boxes, far below the skin.
  const double tol = 1e-9 * (1 + setup.extent);
  auto test_candidates = [&](std::size_t i, const DriverQueries& dq) {
    for (int j : lists.candidates[i]) dq.test(g, static_cast<int>(i), j, scene.vehicles[static_cast<std::size_t>(j)]);
    sort_lists(g, static_cast<int>(i), scene);
  };

  // (i) of the rule, relative to the mean motion along the road since the rebuild.
  bool valid = lists.n == n && lists.options.aov_y == o.aov_y && lists.options.aov_x == o.aov_x &&
               lists.options.range_y == o.range_y && lists.options.range_x == o.range_x;
  double shift = 0;
  if (valid) {
    for (int j = 0; j < n; ++j) shift += scene.vehicles[static_cast<std::size_t>(j)].y - lists.y[static_cast<std::size_t>(j)];
    shift /= n;
    const double reach2 = s * s / 4;
    for (int j = 0; j < n && valid; ++j) {
      const Vehicle& v = scene.vehicles[static_cast<std::size_t>(j)];
      const double dx = v.x - lists.x[static_cast<std::size_t>(j)];
      const double dy = v.y - shift - lists.y[static_cast<std::size_t>(j)];
      valid = dx * dx + dy * dy <= reach2;
    }
  }
  // (ii) per driver, testing its candidates when it holds; a driver that breaks it makes the
  // whole step rebuild.
  if (valid) {
    lists.invalid.assign(static_cast<std::size_t>(n), 0);
    for_drivers(pool, n, [&](std::size_t begin, std::size_t end) {
      const double grow = s / 2 + tol;
      for (std::size_t i = begin; i < end; ++i) {
        const DriverQueries dq(scene, static_cast<int>(i), o, setup);
        const std::array<double, 4> b = dq.union_box();
        const double* w = &lists.window[4 * i];
        if (b[0] - grow >= w[0] && b[1] + grow <= w[1] && b[2] - shift - grow >= w[2] && b[3] - shift + grow <= w[3]) {
          test_candidates(i, dq);
        } else {
          lists.invalid[i] = 1;
        }
      }
    });
    valid = std::none_of(lists.invalid.begin(), lists.invalid.end(), [](char c) { return c != 0; });
  }
  if (valid) {
    ++lists.reuses;
  } else {
    ++lists.rebuilds;
    reset(g, n);
    lists.n = n;
    lists.options = o;
    lists.x.resize(static_cast<std::size_t>(n));
    lists.y.resize(static_cast<std::size_t>(n));
    for (int j = 0; j < n; ++j) {
      lists.x[static_cast<std::size_t>(j)] = scene.vehicles[static_cast<std::size_t>(j)].x;
      lists.y[static_cast<std::size_t>(j)] = scene.vehicles[static_cast<std::size_t>(j)].y;
    }
    lists.window.resize(4 * static_cast<std::size_t>(n));
    lists.candidates.resize(static_cast<std::size_t>(n));
    const SortedIndex index(scene, lists.search);
    for_drivers(pool, n, [&](std::size_t begin, std::size_t end) {
      for (std::size_t i = begin; i < end; ++i) {
        const DriverQueries dq(scene, static_cast<int>(i), o, setup);
        const std::array<double, 4> b = dq.union_box();
        double* w = &lists.window[4 * i];
        w[0] = b[0] - s, w[1] = b[1] + s, w[2] = b[2] - s, w[3] = b[3] + s;
        std::vector<int>& c = lists.candidates[i];
        c.clear();
        index.scan(w[2], w[3], [&](std::size_t k) {
          const int j = index.id(k);
          const double x = index.w.at[k].x;
          if (j != static_cast<int>(i) && x >= w[0] && x <= w[1]) c.push_back(j);
        });
        test_candidates(i, dq);
      }
    });
  }
#ifndef NDEBUG
  ConeGraphs scratch;
  cone_graphs(scene, o, ConeSearch::sorted_y, scratch);
  MAST_ASSERT(scratch.ahead == g.ahead && scratch.left == g.left && scratch.right == g.right,
              "the cone graphs from the Verlet lists differ from those built from scratch");
#endif
}

}  // namespace mast::dynamics::traffic
