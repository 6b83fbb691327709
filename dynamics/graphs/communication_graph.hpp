#pragma once
// Communication graphs of a multi-agent system and the extraction of a spanning tree rooted at
// the leader (thesis 5.1-5.3, reference [MC18]).
//
// Agents i and j communicate when they are within the communication radius r (m):
//   1-D (one axis, as in the thesis):  |x_i - x_j| <= r
//   2-D (Euclidean):                   ||p_i - p_j|| <= r
//
// distributed_spanning_tree simulates synchronous message-passing rounds. Before round 1 the
// leader has hop 0 and every other agent has no hop. In each round every agent sends its hop
// (or "none") to its neighbours; then each agent, using only what its neighbours sent in that
// round (i.e. their state after the previous round), adopts h + 1 when the smallest hop h it
// heard gives h + 1 < its own hop, and takes as parent the neighbour with that smallest hop,
// ties broken by the smallest agent id. The run stops after the first round in which no agent
// changes; that round is counted.
//
// Claim (proved in the .cpp, tested in tests/dynamics/test_communication_graph.cpp): after
// round k every agent at graph distance d <= k from the leader has hop d and every agent with
// d > k has none; parents are the smallest-id neighbours at distance d - 1, i.e. the tree equals
// breadth_first_tree, and rounds == depth + 1 where depth is the largest hop reached.
#include <Eigen/Core>
#include <utility>
#include <vector>

namespace mast::dynamics {

/// Undirected graph as adjacency lists: neighbours[i] holds the ids adjacent to agent i,
/// sorted ascending, without i itself.
struct CommunicationGraph {
  std::vector<std::vector<int>> neighbours;

  int size() const { return static_cast<int>(neighbours.size()); }
  /// True when i and j are adjacent (binary search in the sorted list of i).
  bool adjacent(int i, int j) const;
};

/// 1-D positions (m), one per agent: edge when |x_i - x_j| <= r.
/// Throws std::invalid_argument if r is not positive and finite, or a position is not finite
/// (the message names the agent index and its value).
CommunicationGraph communication_graph(const std::vector<double>& positions, double r);

/// 2-D positions (m): edge when ||p_i - p_j|| <= r. Same validation as the 1-D version.
CommunicationGraph communication_graph(const std::vector<Eigen::Vector2d>& positions, double r);

/// Graph from an explicit edge list on agents 0..n-1 (for hand-built graphs).
/// Throws std::invalid_argument on n < 0, an id outside [0, n) or a self-loop (naming the edge).
/// Duplicate edges are merged.
CommunicationGraph graph_from_edges(int n, const std::vector<std::pair<int, int>>& edges);

/// A tree rooted at the leader over the agents it reaches.
struct SpanningTree {
  std::vector<int> parent;    ///< parent per agent; -1 for the leader and for unreached agents
  std::vector<int> hop;       ///< hops to the leader; 0 for the leader, -1 for unreached agents
  int rounds = 0;             ///< message-passing rounds used (0 for the centralised BFS)
  std::vector<int> unreached; ///< agents with no path to the leader, ascending
};

/// Decentralised extraction by synchronous message-passing rounds (see the header comment).
/// Throws std::invalid_argument if leader is outside [0, n) or the graph is malformed
/// (neighbour id out of range, self-loop, or an edge listed in one direction only).
SpanningTree distributed_spanning_tree(const CommunicationGraph& graph, int leader);

/// Centralised breadth-first tree with the same tie rule: the parent of an agent at distance d
/// is its smallest-id neighbour at distance d - 1. rounds is 0. Same validation.
SpanningTree breadth_first_tree(const CommunicationGraph& graph, int leader);

/// Largest hop in the tree (0 when only the leader is reached).
int tree_depth(const SpanningTree& tree);

/// Checks that `parents` (parent per agent, -1 for the leader) is a spanning tree of all agents
/// rooted at `leader` whose every link is within communication range. Throws
/// std::invalid_argument naming the agents when: the size does not match, the leader is out of
/// range or has a parent, a parent index is out of range (or is the agent itself), a non-leader
/// agent has no parent, the parent chains contain a cycle (so they do not reach the leader),
/// or a parent is outside communication range.
void validate_tree(const std::vector<int>& parents, int leader,
                   const std::vector<double>& positions, double r);
void validate_tree(const std::vector<int>& parents, int leader,
                   const std::vector<Eigen::Vector2d>& positions, double r);
/// Same checks, with "within range" meaning "adjacent in the graph".
void validate_tree(const std::vector<int>& parents, int leader, const CommunicationGraph& graph);

}  // namespace mast::dynamics
