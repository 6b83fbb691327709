#include "mast/dynamics/traffic/influence_graphs.hpp"
#include "mast/dynamics/traffic/sorted_order.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>
#include "mast/common/assert.hpp"
#include "mast/common/chunk_pool.hpp"
#include "mast/dynamics/traffic/vehicle_chunks.hpp"

namespace mast::dynamics::traffic {

namespace {

using Lists = std::vector<std::vector<int>>;

struct Layering {
  std::vector<int> layer;  // per vehicle
  std::vector<int> order;  // every vehicle, in a topological order (sources first)
};

/// Vehicle i's name in messages: names[i], or i without names.
int name_of(const std::vector<int>* names, int i) {
  return names != nullptr && i >= 0 ? (*names)[static_cast<std::size_t>(i)] : i;
}

[[noreturn]] void cycle_error(const TrafficScene& scene, const Lists& in, const std::vector<int>& layer,
                              const char* graph, const std::vector<int>* names) {
  for (int i = 0; i < scene.size(); ++i) {
    if (layer[static_cast<std::size_t>(i)] >= 0) continue;
    int j = -1;
    for (int c : in[static_cast<std::size_t>(i)])
      if (layer[static_cast<std::size_t>(c)] < 0) j = c;
    const Vehicle& a = scene.vehicles[static_cast<std::size_t>(i)];
    std::ostringstream msg;
    msg << "influence graph " << graph << ": vehicles " << name_of(names, i) << " (x = " << a.x << " m, y = " << a.y
        << " m) and " << name_of(names, j) << " lie on a cycle of cone edges: their footprints overlap";
    throw std::invalid_argument(msg.str());
  }
  MAST_UNREACHABLE("cycle_error: no vehicle left unlayered");
}

/// Longest-path layers of every vehicle over `in` (in[i]: the vehicles i sees), the
/// pseudo-vehicle being layer 0, so a vehicle that sees only it, or nothing, is layer 1. A cone only reaches footprints whose edge facing the driver
/// is at or beyond the driver's own (front for Y, left side for the left cones, right side for
/// the right ones), so sorting by that edge (`key`, ascending) is a topological order unless two
/// edges tie; then, and to report a cycle, Kahn's algorithm decides.
/// With `given` (-1 or a layer per vehicle), a given vehicle keeps its layer and its own cone
/// is not followed.
template <class Key>
Layering longest_path_layers(const TrafficScene& scene, const Lists& in, Key key, const char* graph,
                             std::vector<int>& cached_order, const std::vector<int>* names,
                             const std::vector<int>* given = nullptr) {
  const int n = scene.size();
  auto given_layer = [&](int i) { return given != nullptr ? (*given)[static_cast<std::size_t>(i)] : -1; };
  Layering out;
  out.layer.assign(static_cast<std::size_t>(n), -1);
  std::vector<double> keys(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) keys[static_cast<std::size_t>(i)] = key(scene.vehicles[static_cast<std::size_t>(i)]);
  sort_by_key(cached_order, keys);
  out.order = cached_order;
  bool sorted_ok = true;
  for (int i : out.order) {
    if (given_layer(i) >= 0) {
      out.layer[static_cast<std::size_t>(i)] = given_layer(i);
      continue;
    }
    int best = 0;
    for (int j : in[static_cast<std::size_t>(i)]) {
      const int lj = out.layer[static_cast<std::size_t>(j)];
      if (lj < 0) {
        sorted_ok = false;
        break;
      }
      best = std::max(best, lj);
    }
    if (!sorted_ok) break;
    out.layer[static_cast<std::size_t>(i)] = best + 1;
  }
  if (sorted_ok) return out;

  // Kahn's algorithm.
  out.layer.assign(static_cast<std::size_t>(n), -1);
  out.order.clear();
  std::vector<int> pending(static_cast<std::size_t>(n), 0), best(static_cast<std::size_t>(n), 0);
  Lists next(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    if (given_layer(i) < 0) {
      for (int j : in[static_cast<std::size_t>(i)]) {
        next[static_cast<std::size_t>(j)].push_back(i);
        ++pending[static_cast<std::size_t>(i)];
      }
    }
    if (pending[static_cast<std::size_t>(i)] == 0) out.order.push_back(i);
  }
  for (std::size_t done = 0; done < out.order.size(); ++done) {
    const int i = out.order[done];
    out.layer[static_cast<std::size_t>(i)] = given_layer(i) >= 0 ? given_layer(i) : best[static_cast<std::size_t>(i)] + 1;
    for (int k : next[static_cast<std::size_t>(i)]) {
      best[static_cast<std::size_t>(k)] = std::max(best[static_cast<std::size_t>(k)], out.layer[static_cast<std::size_t>(i)]);
      if (--pending[static_cast<std::size_t>(k)] == 0) out.order.push_back(k);
    }
  }
  for (int i = 0; i < n; ++i)
    if (out.layer[static_cast<std::size_t>(i)] < 0) cycle_error(scene, in, out.layer, graph, names);
  return out;
}

/// Sorts a neighbour list by `from`. Lists hold a handful of entries: insertion sort.
void by_source(std::vector<Influence>& list) {
  for (std::size_t i = 1; i < list.size(); ++i) {
    const Influence e = list[i];
    std::size_t j = i;
    for (; j > 0 && e.from < list[j - 1].from; --j) list[j] = list[j - 1];
    list[j] = e;
  }
}

/// Longest-path layers by a depth-first search with memory, without a topological order: the
/// same layers as longest_path_layers (they are unique), for the lateral graphs, whose sorting
/// key (a position across the road) reorders at every step, so the sort would cost
/// O(n log n) each time. A path across the road has a bounded number of vehicles, so the
/// explicit stack stays short. False on a cycle (the caller then lets longest_path_layers
/// report it).
/// With `given` (-1 or a layer per vehicle), the given layers are taken as they are and the
/// search stops there.
bool layers_by_search(const Lists& in, std::vector<int>& layer, std::vector<std::pair<int, std::size_t>>& stack,
                      const std::vector<int>* given = nullptr) {
  const int n = static_cast<int>(in.size());
  constexpr int kOpen = -2;  // on the stack
  if (given != nullptr) {
    layer = *given;
  } else {
    layer.assign(static_cast<std::size_t>(n), -1);
  }
  for (int root = 0; root < n; ++root) {
    if (layer[static_cast<std::size_t>(root)] >= 0) continue;
    stack.clear();
    stack.emplace_back(root, 0);
    layer[static_cast<std::size_t>(root)] = kOpen;
    while (!stack.empty()) {
      auto& [i, next] = stack.back();
      const auto& seen = in[static_cast<std::size_t>(i)];
      if (next < seen.size()) {
        const int j = seen[next++];
        const int lj = layer[static_cast<std::size_t>(j)];
        if (lj == kOpen) return false;
        if (lj < 0) {
          layer[static_cast<std::size_t>(j)] = kOpen;
          stack.emplace_back(j, 0);
        }
        continue;
      }
      int best = 0;
      for (int j : seen) best = std::max(best, layer[static_cast<std::size_t>(j)]);
      layer[static_cast<std::size_t>(i)] = best + 1;
      stack.pop_back();
    }
  }
  return true;
}

/// One lateral side: layers from the road edge and the tight edges (weights set later).
void lateral_side(const TrafficScene& scene, const Lists& cone, int edge, std::vector<int>& layer,
                  std::vector<std::vector<Influence>>& out, std::vector<int>& cached_order,
                  const std::vector<int>* given, const std::vector<int>* names) {
  const int n = scene.size();
  std::vector<std::pair<int, std::size_t>> stack;
  if (!layers_by_search(cone, layer, stack, given)) {  // a cycle: reported with its vehicles
    layer = edge == kLeftEdge
                ? longest_path_layers(scene, cone, [](const Vehicle& v) { return v.left(); }, "X (left cones)", cached_order, names).layer
                : longest_path_layers(scene, cone, [](const Vehicle& v) { return -v.right(); }, "X (right cones)", cached_order, names).layer;
  }
  out.resize(static_cast<std::size_t>(n));
  for (auto& l : out) l.clear();
  for (int i = 0; i < n; ++i) {
    if (!scene.vehicles[static_cast<std::size_t>(i)].modelled) continue;
    const int want = layer[static_cast<std::size_t>(i)] - 1;
    auto& side = out[static_cast<std::size_t>(i)];
    for (int j : cone[static_cast<std::size_t>(i)]) {
      if (layer[static_cast<std::size_t>(j)] == want) side.push_back({j, 1});
    }
    if (want == 0) side.push_back({edge, 1});
    by_source(side);
  }
}

}  // namespace

int InfluenceGraphs::layers_y() const {
  int m = 0;
  for (int l : layer_y) m = std::max(m, l);
  return m;
}

bool InfluenceGraphs::same_neighbours(const InfluenceGraphs& other, int i) const {
  auto same = [](const std::vector<Influence>& a, const std::vector<Influence>& b) {
    return std::equal(a.begin(), a.end(), b.begin(), b.end(),
                      [](const Influence& p, const Influence& q) { return p.from == q.from; });
  };
  const auto k = static_cast<std::size_t>(i);
  return same(y[k], other.y[k]) && same(left[k], other.left[k]) && same(right[k], other.right[k]);
}

std::vector<int> modelled_ids(const TrafficScene& scene) {
  std::vector<int> ids;
  for (int i = 0; i < scene.size(); ++i)
    if (scene.vehicles[static_cast<std::size_t>(i)].modelled) ids.push_back(i);
  return ids;
}

InfluenceGraphs influence_graphs(const TrafficScene& scene, const ConeGraphs& cones,
                                 const ConeOptions& cone_options, const InfluenceOptions& o) {
  InfluenceGraphs g;
  influence_graphs(scene, cones, cone_options, o, g);
  return g;
}

void influence_graphs(const TrafficScene& scene, const ConeGraphs& cones,
                      const ConeOptions& cone_options, const InfluenceOptions& o, InfluenceGraphs& g,
                      common::ChunkPool* pool) {
  const int n = scene.size();
  if (static_cast<int>(cones.ahead.size()) != n || static_cast<int>(cones.left.size()) != n ||
      static_cast<int>(cones.right.size()) != n)
    throw std::invalid_argument("influence graphs: cone graphs do not match the scene's size");
  if (!std::isfinite(o.leader_y))
    throw std::invalid_argument("influence graphs: leader_y must be finite");
  if (!(o.min_distance > 0))
    throw std::invalid_argument("influence graphs: min_distance must be > 0");
  if (o.given != nullptr) {
    const auto size = static_cast<std::size_t>(n);
    if (o.given->y.size() != size || o.given->left.size() != size || o.given->right.size() != size)
      throw std::invalid_argument("influence graphs: given layers do not match the scene's size");
    if (o.free_vehicles == FreeVehicles::error)
      throw std::invalid_argument("influence graphs: given layers need free_vehicles = preferred_speed");
  }
  if (o.names != nullptr && o.names->size() != static_cast<std::size_t>(n))
    throw std::invalid_argument("influence graphs: names do not match the scene's size");
  const std::vector<int>* given_left = o.given != nullptr ? &o.given->left : nullptr;
  const std::vector<int>* given_right = o.given != nullptr ? &o.given->right : nullptr;
  // The three layerings are independent: Y on the calling thread, both lateral sides on
  // another when there is a pool (for_chunks gives task 0 a chunk of its own and tasks 1-2
  // the next). Each writes only its own members, so the graphs do not depend on the threads;
  // an error of Y comes first, as it would in sequence.
  auto longitudinal = [&] {
    g.y.resize(static_cast<std::size_t>(n));
    for (auto& l : g.y) l.clear();
    g.free.assign(static_cast<std::size_t>(n), 0);

    // Y: drop unmodelled vehicles ahead of the pseudo-leader (copying the lists only if there
    // are any); a_0^y visible within range.
    bool drop = false;
    for (const Vehicle& b : scene.vehicles) drop = drop || (!b.modelled && b.y > o.leader_y);
    Lists filtered;
    if (drop) {
      filtered.resize(static_cast<std::size_t>(n));
      for (int i = 0; i < n; ++i)
        for (int j : cones.ahead[static_cast<std::size_t>(i)]) {
          const Vehicle& b = scene.vehicles[static_cast<std::size_t>(j)];
          if (b.modelled || b.y <= o.leader_y) filtered[static_cast<std::size_t>(i)].push_back(j);
        }
    }
    const Lists& ahead = drop ? filtered : cones.ahead;
    std::vector<char> leader_visible(static_cast<std::size_t>(n), 0);
    for (int i = 0; i < n; ++i) {
      const Vehicle& a = scene.vehicles[static_cast<std::size_t>(i)];
      const double ahead_of_front = o.leader_y - a.front();
      leader_visible[static_cast<std::size_t>(i)] =
          ahead_of_front >= 0 && ahead_of_front <= cone_options.range_y;
    }
    auto by_front = [](const Vehicle& v) { return -v.front(); };
    // In the order along the road (the Y edges point forward, so a sort by front, kept from
    // step to step, is a topological order); reachability is not settled through given layers
    // (FreeVehicles::preferred_speed, checked above).
    Layering y = longest_path_layers(scene, ahead, by_front, "Y", g.order_y, o.names, o.given != nullptr ? &o.given->y : nullptr);
    g.layer_y = std::move(y.layer);
    // Reachability from a_0^y: through a visible leader or a reachable modelled vehicle seen,
    // settled in the topological order of the layering.
    if (o.given == nullptr) {
      std::vector<char> rooted(static_cast<std::size_t>(n), 0);
      for (int i : y.order) {
        bool r = leader_visible[static_cast<std::size_t>(i)] != 0;
        for (int j : ahead[static_cast<std::size_t>(i)])
          r = r || rooted[static_cast<std::size_t>(j)];
        rooted[static_cast<std::size_t>(i)] = r;
        if (!r && o.free_vehicles == FreeVehicles::error && scene.vehicles[static_cast<std::size_t>(i)].modelled) {
          const Vehicle& a = scene.vehicles[static_cast<std::size_t>(i)];
          std::ostringstream msg;
          msg << "influence graph Y: vehicle " << name_of(o.names, i) << " (x = " << a.x << " m, y = " << a.y
              << " m) has no path from the pseudo-leader a_0^y (Algorithm 7.2.1 assumes one): it sees "
              << ahead[static_cast<std::size_t>(i)].size() << " vehicle(s) ahead, none of them led, and the "
              << "pseudo-leader at y = " << o.leader_y << " m is " << o.leader_y - a.front()
              << " m ahead of its front (range_y = " << cone_options.range_y
              << " m); set free_vehicles = \"preferred_speed\" to let such vehicles drive alone";
          throw std::invalid_argument(msg.str());
        }
      }
    }

    for (int i = 0; i < n; ++i) {
      const Vehicle& a = scene.vehicles[static_cast<std::size_t>(i)];
      if (!a.modelled) continue;
      const int want = g.layer_y[static_cast<std::size_t>(i)] - 1;
      auto& list = g.y[static_cast<std::size_t>(i)];
      for (int j : ahead[static_cast<std::size_t>(i)]) {
        if (g.layer_y[static_cast<std::size_t>(j)] == want) list.push_back({j, 1});
      }
      if (want == 0 && leader_visible[static_cast<std::size_t>(i)]) list.push_back({kPseudoLeader, 1});
      g.free[static_cast<std::size_t>(i)] = list.empty();  // only under FreeVehicles::preferred_speed
      by_source(list);
    }
  };
  auto task = [&](std::size_t begin, std::size_t end) {
    for (std::size_t t = begin; t < end; ++t) {
      const GivenLayers* gl = o.given;
      if (t == 0) {
        if (gl == nullptr || gl->redo_y) longitudinal();
      } else if (t == 1) {
        if (gl == nullptr || gl->redo_left) lateral_side(scene, cones.left, kLeftEdge, g.layer_left, g.left, g.order_left, given_left, o.names);
      } else if (gl == nullptr || gl->redo_right) {
        lateral_side(scene, cones.right, kRightEdge, g.layer_right, g.right, g.order_right, given_right, o.names);
      }
    }
  };
  if (pool != nullptr && pool->threads() > 1 && static_cast<std::size_t>(n) >= 2 * kMinVehiclesPerChunk) {
    pool->for_chunks(3, 1, task);
  } else {
    task(0, 3);
  }
  if (o.weights) reweight(g, scene, o.leader_y, o.min_distance, pool);
}

namespace {

/// Weights inversely proportional to the distance (at least `floor`), summing to `total`.
void weigh(std::vector<Influence>& list, const Vehicle& a, const TrafficScene& scene,
           double leader_y, double floor, double total) {
  double sum = 0;
  for (Influence& e : list) {
    const Vehicle* b = e.from >= 0 ? &scene.vehicles[static_cast<std::size_t>(e.from)] : &a;
    e.weight = 1.0 / edge_distance(e.from, a.x, a.y, b->x, b->y, leader_y, scene.road.width, floor);
    sum += e.weight;
  }
  for (Influence& e : list) e.weight *= total / sum;
}

}  // namespace

void reweight(InfluenceGraphs& g, const TrafficScene& scene, double leader_y, double min_distance,
              common::ChunkPool* pool) {
  auto rows = [&](std::size_t begin, std::size_t end) {
    for (std::size_t k = begin; k < end; ++k) {
      const Vehicle& a = scene.vehicles[k];
      weigh(g.y[k], a, scene, leader_y, min_distance, 1.0);
      weigh(g.left[k], a, scene, leader_y, min_distance, 0.5);
      weigh(g.right[k], a, scene, leader_y, min_distance, 0.5);
    }
  };
  if (pool != nullptr) {
    pool->for_chunks(static_cast<std::size_t>(g.size()), kMinVehiclesPerChunk, rows);
  } else {
    rows(0, static_cast<std::size_t>(g.size()));
  }
}

namespace {

/// Node index of `from` in a Laplacian over [source, modelled..., (right edge)].
int node_of(int from, const std::vector<int>& position, int k) {
  if (from == kPseudoLeader || from == kLeftEdge) return 0;
  if (from == kRightEdge) return k + 1;
  return position[static_cast<std::size_t>(from)];  // -1 for unmodelled
}

Eigen::SparseMatrix<double> laplacian(const std::vector<std::vector<Influence>>& lists,
                                      const std::vector<int>& modelled, int size) {
  int n = 0;
  for (int id : modelled) n = std::max(n, id + 1);
  n = std::max<int>(n, static_cast<int>(lists.size()));
  std::vector<int> position(static_cast<std::size_t>(n), -1);
  const int k = static_cast<int>(modelled.size());
  for (int r = 0; r < k; ++r) position[static_cast<std::size_t>(modelled[static_cast<std::size_t>(r)])] = r + 1;
  std::vector<Eigen::Triplet<double>> t;
  for (int r = 0; r < k; ++r) {
    double diagonal = 0;
    for (const Influence& e : lists[static_cast<std::size_t>(modelled[static_cast<std::size_t>(r)])]) {
      const int c = node_of(e.from, position, k);
      if (c < 0) continue;  // unmodelled neighbour: in D-bar, P and Q, not in L
      t.emplace_back(r + 1, c, -e.weight);
      diagonal += e.weight;
    }
    t.emplace_back(r + 1, r + 1, diagonal);
  }
  Eigen::SparseMatrix<double> L(size, size);
  L.setFromTriplets(t.begin(), t.end());
  return L;
}

}  // namespace

Eigen::SparseMatrix<double> longitudinal_laplacian(const InfluenceGraphs& g,
                                                   const std::vector<int>& modelled) {
  return laplacian(g.y, modelled, static_cast<int>(modelled.size()) + 1);
}

Eigen::SparseMatrix<double> lateral_laplacian(const InfluenceGraphs& g,
                                              const std::vector<int>& modelled) {
  std::vector<std::vector<Influence>> both = g.left;
  for (std::size_t i = 0; i < both.size(); ++i)
    both[i].insert(both[i].end(), g.right[i].begin(), g.right[i].end());
  return laplacian(both, modelled, static_cast<int>(modelled.size()) + 2);
}

Eigen::VectorXd unmodelled_weight(const InfluenceGraphs& g, const std::vector<int>& modelled) {
  Eigen::VectorXd d = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(modelled.size()));
  std::vector<char> is_modelled(g.y.size(), 0);
  for (int id : modelled) is_modelled[static_cast<std::size_t>(id)] = 1;
  for (std::size_t r = 0; r < modelled.size(); ++r)
    for (const Influence& e : g.y[static_cast<std::size_t>(modelled[r])])
      if (e.from >= 0 && !is_modelled[static_cast<std::size_t>(e.from)]) d(static_cast<Eigen::Index>(r)) += e.weight;
  return d;
}

}  // namespace mast::dynamics::traffic
