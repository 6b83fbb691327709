// The only translation unit that includes CGAL (slow to compile): cones, Kd-tree, predicates.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Fuzzy_iso_box.h>
#include <CGAL/Kd_tree.h>
#include <CGAL/Search_traits_2.h>
#include <CGAL/Search_traits_adapter.h>
#include <CGAL/property_map.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "dynamics/traffic/visibility_cones.hpp"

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

double farthest_front(const TrafficScene& scene) {
  double f = -std::numeric_limits<double>::infinity();
  for (const Vehicle& v : scene.vehicles) f = std::max(f, v.front());
  return f;
}

constexpr ConeSide kSides[3] = {ConeSide::ahead, ConeSide::left, ConeSide::right};

std::vector<int>& list_of(ConeGraphs& g, ConeSide side, int i) {
  auto& lists = side == ConeSide::ahead ? g.ahead : side == ConeSide::left ? g.left : g.right;
  return lists[static_cast<std::size_t>(i)];
}

ConeGraphs empty_graphs(int n) {
  ConeGraphs g;
  g.ahead.resize(static_cast<std::size_t>(n));
  g.left.resize(static_cast<std::size_t>(n));
  g.right.resize(static_cast<std::size_t>(n));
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
}

ConeTriangle cone_triangle(const TrafficScene& scene, int i, ConeSide side,
                           const ConeOptions& o, double farthest) {
  const Vehicle& v = scene.vehicles[static_cast<std::size_t>(i)];
  ConeTriangle c{};
  if (side == ConeSide::ahead) {
    const double depth = std::min(o.range_y, std::max(farthest - v.front(), 0.0) + 1.0);
    const double half = depth * std::tan(o.aov_y / 2);
    c.x[0] = v.x, c.y[0] = v.front();
    c.x[1] = v.x - half, c.y[1] = v.front() + depth;
    c.x[2] = v.x + half, c.y[2] = v.front() + depth;
  } else {
    const bool left = side == ConeSide::left;
    const double apex_x = left ? v.left() : v.right();
    const double to_edge = left ? apex_x : scene.road.width - apex_x;
    const double depth = std::min(o.range_x, std::max(to_edge, 0.0) + 1.0);
    const double half = depth * std::tan(o.aov_x / 2);
    const double far_x = left ? apex_x - depth : apex_x + depth;
    c.x[0] = apex_x, c.y[0] = v.y;
    // Counter-clockwise for both sides is not needed: CGAL's triangle predicates accept either.
    c.x[1] = far_x, c.y[1] = v.y - half;
    c.x[2] = far_x, c.y[2] = v.y + half;
  }
  return c;
}

ConeGraphs cone_graphs_brute_force(const TrafficScene& scene, const ConeOptions& o) {
  validate_scene(scene);
  validate_cone_options(o);
  const int n = scene.size();
  ConeGraphs g = empty_graphs(n);
  if (n == 0) return g;
  const double farthest = farthest_front(scene);
  std::vector<Rectangle> rects;
  rects.reserve(static_cast<std::size_t>(n));
  for (const Vehicle& v : scene.vehicles) rects.push_back(footprint(v));
  for (int i = 0; i < n; ++i) {
    if (!scene.vehicles[static_cast<std::size_t>(i)].modelled) continue;
    for (ConeSide side : kSides) {
      const Triangle t = to_cgal(cone_triangle(scene, i, side, o, farthest));
      std::vector<int>& out = list_of(g, side, i);
      for (int j = 0; j < n; ++j)
        if (j != i && CGAL::do_intersect(t, rects[static_cast<std::size_t>(j)])) out.push_back(j);
    }
  }
  return g;
}

ConeGraphs cone_graphs(const TrafficScene& scene, const ConeOptions& o) {
  validate_scene(scene);
  validate_cone_options(o);
  const int n = scene.size();
  ConeGraphs g = empty_graphs(n);
  if (n == 0) return g;
  const double farthest = farthest_front(scene);
  std::vector<Rectangle> rects;
  std::vector<PointAndId> centres;
  rects.reserve(static_cast<std::size_t>(n));
  centres.reserve(static_cast<std::size_t>(n));
  double half_length = 0, half_width = 0, extent = scene.road.width;
  for (int j = 0; j < n; ++j) {
    const Vehicle& v = scene.vehicles[static_cast<std::size_t>(j)];
    rects.push_back(footprint(v));
    centres.emplace_back(Point(v.x, v.y), j);
    half_length = std::max(half_length, v.length / 2);
    half_width = std::max(half_width, v.width / 2);
    extent = std::max(extent, std::abs(v.y) + v.length);
  }
  Tree tree(centres.begin(), centres.end());
  tree.build();
  // A footprint touching the triangle has its centre within the triangle's bounding box grown
  // by its half sizes; the margin covers the rounding of x +- w/2 and of the growth itself.
  const double margin = 1e-6 + 1e-12 * extent;
  std::vector<PointAndId> found;
  for (int i = 0; i < n; ++i) {
    if (!scene.vehicles[static_cast<std::size_t>(i)].modelled) continue;
    for (ConeSide side : kSides) {
      const ConeTriangle c = cone_triangle(scene, i, side, o, farthest);
      const double x0 = std::min({c.x[0], c.x[1], c.x[2]}) - half_width - margin;
      const double x1 = std::max({c.x[0], c.x[1], c.x[2]}) + half_width + margin;
      const double y0 = std::min({c.y[0], c.y[1], c.y[2]}) - half_length - margin;
      const double y1 = std::max({c.y[0], c.y[1], c.y[2]}) + half_length + margin;
      found.clear();
      tree.search(std::back_inserter(found), Box(Point(x0, y0), Point(x1, y1)));
      const Triangle t = to_cgal(c);
      std::vector<int>& out = list_of(g, side, i);
      for (const PointAndId& p : found) {
        const int j = std::get<1>(p);
        if (j != i && CGAL::do_intersect(t, rects[static_cast<std::size_t>(j)])) out.push_back(j);
      }
      std::sort(out.begin(), out.end());
    }
  }
  return g;
}

}  // namespace mast::dynamics::traffic
