#include "mast/dynamics/graphs/communication_graph.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include "mast/common/text.hpp"

// Proof of the claim in the header (distributed tree == breadth_first_tree, rounds == depth+1).
// Let d(i) be the graph distance from agent i to the leader (infinite if unreachable) and h_k(i)
// the hop of i after round k (h_0: 0 for the leader, none for the others).
// (a) h_k(i) >= d(i) always: a hop is only ever adopted as h + 1 from a neighbour j holding h,
//     and by induction h >= d(j) >= d(i) - 1.
// (b) By induction on k: h_k(i) = d(i) if d(i) <= k, none otherwise. k = 0 holds. In round k+1
//     agent i hears its neighbours' h_k. If d(i) <= k, i already holds d(i) and by (a) hears
//     nothing below d(i) - 1, so it keeps d(i). If d(i) = k + 1, some neighbour has d = k and
//     holds k, none holds less (by (a), neighbours have d >= k), so i adopts k + 1. If
//     d(i) > k + 1, every neighbour has d > k and holds none, so i stays without a hop.
// (c) Hence an agent at distance d changes exactly once, in round d, and at that moment it hears
//     every neighbour at distance d - 1 (all of them got their hop in round d - 1) and none with
//     less; its parent is the smallest-id one among them, which is breadth_first_tree's rule.
// (d) With depth D = max finite d(i): rounds 1..D each change some agent (one at each distance
//     1..D), round D + 1 changes none, so the run stops after D + 1 rounds (1 if the leader is
//     isolated). Unreachable agents never get a hop.

namespace mast::dynamics {

namespace {

constexpr int kNone = std::numeric_limits<int>::max();

void check_radius(const char* where, double r) {
  if (!(r > 0.0) || !std::isfinite(r))
    throw std::invalid_argument(std::string(where) + ": communication radius r = " + common::shortest(r) +
                                " must be positive and finite");
}

void check_graph(const char* where, const CommunicationGraph& g) {
  const int n = g.size();
  for (int i = 0; i < n; ++i) {
    for (int j : g.neighbours[i]) {
      if (j < 0 || j >= n)
        throw std::invalid_argument(std::string(where) + ": agent " + std::to_string(i) +
                                    " lists neighbour " + std::to_string(j) +
                                    ", outside [0, " + std::to_string(n) + ")");
      if (j == i)
        throw std::invalid_argument(std::string(where) + ": agent " + std::to_string(i) +
                                    " lists itself as a neighbour");
      if (!g.adjacent(j, i))
        throw std::invalid_argument(std::string(where) + ": agent " + std::to_string(i) +
                                    " lists neighbour " + std::to_string(j) + " but agent " +
                                    std::to_string(j) + " does not list " + std::to_string(i) +
                                    " (the graph must be undirected)");
    }
    if (!std::is_sorted(g.neighbours[i].begin(), g.neighbours[i].end()))
      throw std::invalid_argument(std::string(where) + ": neighbours of agent " +
                                  std::to_string(i) + " are not sorted ascending");
  }
}

void check_leader(const char* where, int leader, int n) {
  if (leader < 0 || leader >= n)
    throw std::invalid_argument(std::string(where) + ": leader " + std::to_string(leader) +
                                " is outside [0, " + std::to_string(n) + ")");
}

SpanningTree finish(std::vector<int> parent, const std::vector<int>& hop_inner, int rounds) {
  SpanningTree t;
  t.parent = std::move(parent);
  t.hop.resize(hop_inner.size());
  for (std::size_t i = 0; i < hop_inner.size(); ++i) {
    t.hop[i] = hop_inner[i] == kNone ? -1 : hop_inner[i];
    if (hop_inner[i] == kNone) t.unreached.push_back(static_cast<int>(i));
  }
  t.rounds = rounds;
  return t;
}

// Shared by the validate_tree overloads. link_problem(i, p) returns "" when the link i -> p is
// within communication range, otherwise a description of the violation.
void validate_core(const std::vector<int>& parents, int leader, int n,
                   const std::function<std::string(int, int)>& link_problem) {
  const char* where = "validate_tree";
  if (static_cast<int>(parents.size()) != n)
    throw std::invalid_argument(std::string(where) + ": " + std::to_string(parents.size()) +
                                " parents given for " + std::to_string(n) + " agents");
  check_leader(where, leader, n);
  if (parents[leader] != -1)
    throw std::invalid_argument(std::string(where) + ": leader " + std::to_string(leader) +
                                " has parent " + std::to_string(parents[leader]) +
                                "; the tree must be rooted at the leader (parent -1)");
  for (int i = 0; i < n; ++i) {
    if (i == leader) continue;
    const int p = parents[i];
    if (p == -1)
      throw std::invalid_argument(std::string(where) + ": agent " + std::to_string(i) +
                                  " has no parent, so its chain does not reach leader " +
                                  std::to_string(leader));
    if (p < 0 || p >= n)
      throw std::invalid_argument(std::string(where) + ": agent " + std::to_string(i) +
                                  " has parent index " + std::to_string(p) + ", outside [0, " +
                                  std::to_string(n) + ")");
    if (p == i)
      throw std::invalid_argument(std::string(where) + ": agent " + std::to_string(i) +
                                  " is its own parent (a cycle), so its chain does not reach "
                                  "leader " + std::to_string(leader));
  }
  // Cycles: walk each chain; 0 = unvisited, 1 = on the current walk, 2 = reaches the leader.
  std::vector<char> state(n, 0);
  state[leader] = 2;
  std::vector<int> walk;
  for (int start = 0; start < n; ++start) {
    walk.clear();
    int a = start;
    while (state[a] == 0) {
      state[a] = 1;
      walk.push_back(a);
      a = parents[a];
    }
    if (state[a] == 1) {
      const auto first = std::find(walk.begin(), walk.end(), a);
      std::string msg = std::string(where) + ": agents ";
      for (auto it = first; it != walk.end(); ++it) msg += std::to_string(*it) + " -> ";
      msg += std::to_string(a) + " form a cycle, so their chains do not reach leader " +
             std::to_string(leader);
      if (first != walk.begin())
        msg += " (agent " + std::to_string(start) + "'s chain runs into it)";
      throw std::invalid_argument(msg);
    }
    for (int w : walk) state[w] = 2;
  }
  for (int i = 0; i < n; ++i) {
    if (i == leader) continue;
    const std::string problem = link_problem(i, parents[i]);
    if (!problem.empty())
      throw std::invalid_argument(std::string(where) + ": agent " + std::to_string(i) +
                                  " and its parent " + std::to_string(parents[i]) + " " +
                                  problem);
  }
}

}  // namespace

bool CommunicationGraph::adjacent(int i, int j) const {
  if (i < 0 || i >= size()) return false;
  const auto& nb = neighbours[i];
  return std::binary_search(nb.begin(), nb.end(), j);
}

CommunicationGraph communication_graph(const std::vector<double>& positions, double r) {
  check_radius("communication_graph", r);
  const int n = static_cast<int>(positions.size());
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(positions[i]))
      throw std::invalid_argument("communication_graph: position of agent " + std::to_string(i) +
                                  " is " + common::shortest(positions[i]) + " (must be finite)");
  CommunicationGraph g;
  g.neighbours.resize(n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (j != i && std::abs(positions[i] - positions[j]) <= r) g.neighbours[i].push_back(j);
  return g;
}

CommunicationGraph communication_graph(const std::vector<Eigen::Vector2d>& positions, double r) {
  check_radius("communication_graph", r);
  const int n = static_cast<int>(positions.size());
  for (int i = 0; i < n; ++i)
    if (!positions[i].allFinite())
      throw std::invalid_argument("communication_graph: position of agent " + std::to_string(i) +
                                  " is (" + common::shortest(positions[i].x()) + ", " + common::shortest(positions[i].y()) +
                                  ") (must be finite)");
  CommunicationGraph g;
  g.neighbours.resize(n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (j != i && (positions[i] - positions[j]).norm() <= r) g.neighbours[i].push_back(j);
  return g;
}

CommunicationGraph graph_from_edges(int n, const std::vector<std::pair<int, int>>& edges) {
  if (n < 0)
    throw std::invalid_argument("graph_from_edges: agent count " + std::to_string(n) +
                                " is negative");
  CommunicationGraph g;
  g.neighbours.resize(n);
  for (const auto& [a, b] : edges) {
    std::ostringstream edge_text;  // (stream, not operator+: avoids a GCC 12 -Wrestrict false positive)
    edge_text << '(' << a << ", " << b << ')';
    const std::string edge = edge_text.str();
    if (a < 0 || a >= n || b < 0 || b >= n)
      throw std::invalid_argument("graph_from_edges: edge " + edge + " has an agent outside [0, " +
                                  std::to_string(n) + ")");
    if (a == b) throw std::invalid_argument("graph_from_edges: edge " + edge + " is a self-loop");
    g.neighbours[a].push_back(b);
    g.neighbours[b].push_back(a);
  }
  for (auto& nb : g.neighbours) {
    std::sort(nb.begin(), nb.end());
    nb.erase(std::unique(nb.begin(), nb.end()), nb.end());
  }
  return g;
}

SpanningTree distributed_spanning_tree(const CommunicationGraph& graph, int leader) {
  const int n = graph.size();
  check_leader("distributed_spanning_tree", leader, n);
  check_graph("distributed_spanning_tree", graph);
  std::vector<int> hop(n, kNone), parent(n, -1);
  hop[leader] = 0;
  std::vector<int> sent(n);  // messages of the current round: each agent's hop
  int rounds = 0;
  bool changed = true;
  while (changed) {
    ++rounds;
    sent = hop;  // every agent broadcasts its state from the previous round
    changed = false;
    for (int i = 0; i < n; ++i) {
      int best = kNone, best_id = -1;
      for (int j : graph.neighbours[i])  // ascending ids: first strict minimum wins ties
        if (sent[j] < best) {
          best = sent[j];
          best_id = j;
        }
      if (best != kNone && best + 1 < hop[i]) {
        hop[i] = best + 1;
        parent[i] = best_id;
        changed = true;
      }
    }
  }
  return finish(std::move(parent), hop, rounds);
}

SpanningTree breadth_first_tree(const CommunicationGraph& graph, int leader) {
  const int n = graph.size();
  check_leader("breadth_first_tree", leader, n);
  check_graph("breadth_first_tree", graph);
  std::vector<int> dist(n, kNone), parent(n, -1), queue;
  queue.reserve(n);
  dist[leader] = 0;
  queue.push_back(leader);
  for (std::size_t q = 0; q < queue.size(); ++q) {
    const int a = queue[q];
    for (int b : graph.neighbours[a])
      if (dist[b] == kNone) {
        dist[b] = dist[a] + 1;
        queue.push_back(b);
      }
  }
  for (int i = 0; i < n; ++i) {
    if (i == leader || dist[i] == kNone) continue;
    for (int j : graph.neighbours[i])  // ascending: smallest id at the previous level
      if (dist[j] == dist[i] - 1) {
        parent[i] = j;
        break;
      }
  }
  return finish(std::move(parent), dist, 0);
}

int tree_depth(const SpanningTree& tree) {
  int d = 0;
  for (int h : tree.hop) d = std::max(d, h);
  return d;
}

void validate_tree(const std::vector<int>& parents, int leader,
                   const std::vector<double>& positions, double r) {
  check_radius("validate_tree", r);
  for (std::size_t i = 0; i < positions.size(); ++i)
    if (!std::isfinite(positions[i]))
      throw std::invalid_argument("validate_tree: position of agent " + std::to_string(i) +
                                  " is " + common::shortest(positions[i]) + " (must be finite)");
  validate_core(parents, leader, static_cast<int>(positions.size()),
                [&](int i, int p) -> std::string {
                  const double d = std::abs(positions[i] - positions[p]);
                  if (d <= r) return {};
                  return "are " + common::shortest(d) + " m apart, outside communication radius r = " +
                         common::shortest(r) + " m";
                });
}

void validate_tree(const std::vector<int>& parents, int leader,
                   const std::vector<Eigen::Vector2d>& positions, double r) {
  check_radius("validate_tree", r);
  for (std::size_t i = 0; i < positions.size(); ++i)
    if (!positions[i].allFinite())
      throw std::invalid_argument("validate_tree: position of agent " + std::to_string(i) +
                                  " is (" + common::shortest(positions[i].x()) + ", " + common::shortest(positions[i].y()) +
                                  ") (must be finite)");
  validate_core(parents, leader, static_cast<int>(positions.size()),
                [&](int i, int p) -> std::string {
                  const double d = (positions[i] - positions[p]).norm();
                  if (d <= r) return {};
                  return "are " + common::shortest(d) + " m apart, outside communication radius r = " +
                         common::shortest(r) + " m";
                });
}

void validate_tree(const std::vector<int>& parents, int leader, const CommunicationGraph& graph) {
  check_graph("validate_tree", graph);
  validate_core(parents, leader, graph.size(), [&](int i, int p) -> std::string {
    if (graph.adjacent(i, p)) return {};
    return "are not adjacent in the communication graph (out of range)";
  });
}

}  // namespace mast::dynamics
