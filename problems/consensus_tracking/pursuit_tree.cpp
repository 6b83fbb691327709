#include "mast/problems/consensus_tracking/pursuit_tree.hpp"

#include <algorithm>
#include <cmath>
#include <queue>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "mast/dynamics/graphs/communication_graph.hpp"
#include "mast/common/text.hpp"

namespace mast::problems {
namespace {

std::string agent(int i) { return "agent " + std::to_string(i); }

}  // namespace

void validate_pursuit_tree(const PursuitTree& tree) {
  const int n = tree.size();
  if (n < 1) throw std::invalid_argument("pursuit tree: no agents");
  if (static_cast<int>(tree.accel_bound.size()) != n)
    throw std::invalid_argument("pursuit tree: " + std::to_string(tree.accel_bound.size()) +
                                " acceleration bounds for " + std::to_string(n) + " agents");
  // Structure: the tree's own edges form the graph, so only the shape is checked here.
  std::vector<std::pair<int, int>> edges;
  for (int i = 0; i < n; ++i)
    if (tree.parent[i] >= 0 && tree.parent[i] < n && tree.parent[i] != i)
      edges.emplace_back(i, tree.parent[i]);
  if (tree.leader >= 0 && tree.leader < n && tree.parent[tree.leader] >= 0)
    throw std::invalid_argument("pursuit tree: the tree is not rooted at the leader: leader " +
                                agent(tree.leader) + " has parent " +
                                agent(tree.parent[tree.leader]));
  dynamics::validate_tree(tree.parent, tree.leader, dynamics::graph_from_edges(n, edges));
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(tree.accel_bound[i]) || tree.accel_bound[i] < 0)
      throw std::invalid_argument("pursuit tree: " + agent(i) + " has acceleration bound " +
                                  common::shortest(tree.accel_bound[i]) + " m/s^2 (must be finite and >= 0)");
  for (int i = 0; i < n; ++i) {
    if (i == tree.leader) continue;
    const int p = tree.parent[i];
    if (!(tree.accel_bound[i] > tree.accel_bound[p]))
      throw std::invalid_argument(
          "pursuit tree: follower " + agent(i) + " has bound beta_i = " +
          common::shortest(tree.accel_bound[i]) + " m/s^2, not greater than its parent " + agent(p) +
          "'s beta_p = " + common::shortest(tree.accel_bound[p]) +
          " m/s^2: the law (5.5)-(5.6) needs beta_i > beta_p");
  }
}

void validate_pursuit_tree(const PursuitTree& tree, const std::vector<AxisState>& states,
                           double r) {
  validate_pursuit_tree(tree);
  if (static_cast<int>(states.size()) != tree.size())
    throw std::invalid_argument("pursuit tree: " + std::to_string(states.size()) + " states for " +
                                std::to_string(tree.size()) + " agents");
  if (!std::isfinite(r) || r <= 0)
    throw std::invalid_argument("pursuit tree: communication radius r = " + common::shortest(r) +
                                " m must be finite and > 0");
  for (int i = 0; i < tree.size(); ++i) {
    if (!std::isfinite(states[i].position) || !std::isfinite(states[i].velocity))
      throw std::invalid_argument("pursuit tree: " + agent(i) + " has a non-finite state");
    if (i == tree.leader) continue;
    const int p = tree.parent[i];
    const double d = std::abs(states[i].position - states[p].position);
    if (d > r)
      throw std::invalid_argument("pursuit tree: parent " + agent(p) + " of " + agent(i) +
                                  " is outside communication range: |x_i - x_p| = " + common::shortest(d) +
                                  " m > r = " + common::shortest(r) + " m");
  }
}

std::vector<int> top_down_order(const PursuitTree& tree) {
  std::vector<std::vector<int>> children(tree.size());
  for (int i = 0; i < tree.size(); ++i)
    if (tree.parent[i] >= 0) children[tree.parent[i]].push_back(i);  // ascending ids
  std::vector<int> order{tree.leader};
  for (std::size_t k = 0; k < order.size(); ++k)
    for (int c : children[order[k]]) order.push_back(c);
  return order;
}

solvers::PursuitLink tree_link(const PursuitTree& tree, int follower) {
  const int p = tree.parent.at(follower);
  return {follower, p, tree.accel_bound.at(follower), tree.accel_bound.at(p)};
}

AxisState link_difference(const PursuitTree& tree, const std::vector<AxisState>& states,
                          int follower) {
  const AxisState& a = states.at(follower);
  const AxisState& p = states.at(tree.parent.at(follower));
  return {a.position - p.position, a.velocity - p.velocity};
}

TreeTimeBound tree_time_bound(const PursuitTree& tree, const std::vector<AxisState>& states) {
  validate_pursuit_tree(tree);
  if (static_cast<int>(states.size()) != tree.size())
    throw std::invalid_argument("tree_time_bound: " + std::to_string(states.size()) +
                                " states for " + std::to_string(tree.size()) + " agents");
  TreeTimeBound out;
  std::vector<int> index(tree.size(), -1);  // agent -> entry in out.links
  for (int i : top_down_order(tree)) {
    if (i == tree.leader) continue;
    const AxisState z = link_difference(tree, states, i);
    const auto profile = solvers::worst_case_capture(tree_link(tree, i), z.position, z.velocity);
    LinkTime link{i, tree.parent[i], profile.duration, profile.first_arc, profile.first_sign};
    const int p = tree.parent[i];
    if (p == tree.leader || profile.first_sign == 0) {
      link.certified = true;  // the leader is a free adversary; a captured link takes 0
    } else {
      // The parent plays sigma beta_p on its whole first arc when it is itself certified and its
      // worst case is being forced; that covers the child's first arc if the signs agree and the
      // parent's arc is at least as long. A child starting on its curve (tau_i = 0) slides for
      // |zdot|/b whatever the parent does, so it is certified too.
      const LinkTime& up = out.links[index[p]];
      link.certified = profile.first_arc == 0 ||
                       (up.certified && up.first_sign == profile.first_sign &&
                        up.first_arc >= profile.first_arc && up.first_arc > 0);
    }
    index[i] = static_cast<int>(out.links.size());
    out.links.push_back(link);
    const bool later_tie = link.worst_case_time == out.upper_bound && out.critical_follower >= 0 &&
                           i > out.critical_follower;
    if (link.worst_case_time >= out.upper_bound && !later_tie) {
      out.upper_bound = link.worst_case_time;
      out.critical_follower = i;
    }
    if (link.certified)
      out.certified_lower_bound = std::max(out.certified_lower_bound, link.worst_case_time);
  }
  return out;
}

}  // namespace mast::problems
