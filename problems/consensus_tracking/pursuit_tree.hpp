#pragma once
// The pursuit tree of min-max time consensus tracking (thesis 5.3-5.5): agent a_0 (the leader)
// and followers, each pursuing its parent a_p(i) with the law (5.5)-(5.6) on one axis. The tree
// carries the structure and the acceleration bounds; states and leader inputs come separately.
//
// Times (docs/min_max_consensus_tracking.md proves these):
//   * per link, T_i = worst_case_capture(link, z_i(0), zdot_i(0)).duration: the capture time of
//     link i under the worst admissible input of its parent;
//   * for the tree, whatever the leader does, consensus is reached by T_bar = max_i T_i (an
//     upper bound: each parent's input stays within its bound, and a captured link stays
//     captured);
//   * the leader can force link i to take exactly T_i when i is a child of the leader, or, more
//     generally, when on the path a_0 -> k_1 -> ... -> k_m = i every link starts off its
//     switching curve with the same first input sign and the first arcs do not grow down the
//     path (tau_{k_1} >= tau_{k_2} >= ... >= tau_i): then u_0 = sigma beta_0 on [0, tau_{k_1})
//     makes every parent on the path play its worst case for its child. Such links are
//     "certified"; the tree's min-max time T* lies in [max over certified T_i, T_bar], and equals
//     T_bar when the critical link is certified. Otherwise T* can be strictly smaller: a
//     follower's input is its own bang-bang law, not a free adversary.
#include <string>
#include <vector>

#include "mast/solvers/closed_form/min_max_pursuit.hpp"

namespace mast::problems {

struct PursuitTree {
  int leader = 0;
  std::vector<int> parent;          // parent[i]; -1 for the leader
  std::vector<double> accel_bound;  // beta_i, m/s^2, per agent; accel_bound[leader] = beta_0

  int size() const { return static_cast<int>(parent.size()); }
};

/// Position and velocity of one agent on one axis (m, m/s).
struct AxisState {
  double position = 0;
  double velocity = 0;
};

/// Throws std::invalid_argument naming the agents when: sizes differ, the tree is not a spanning
/// tree rooted at the leader (a parent out of range, a cycle, the leader with a parent, a
/// follower without one), a bound is not finite or beta_0 < 0, or beta_i <= beta_p(i).
void validate_pursuit_tree(const PursuitTree& tree);

/// validate_pursuit_tree, plus: every parent within communication range r (m) at the given
/// positions (|x_i - x_p| <= r), naming the agents, the distance and r.
void validate_pursuit_tree(const PursuitTree& tree, const std::vector<AxisState>& states, double r);

/// Agents in breadth-first order from the leader (parents before children; ties by id).
std::vector<int> top_down_order(const PursuitTree& tree);

/// The link of follower i against its parent (ids and bounds).
solvers::PursuitLink tree_link(const PursuitTree& tree, int follower);

/// z_i = x_i - x_p(i), zdot_i = v_i - v_p(i).
AxisState link_difference(const PursuitTree& tree, const std::vector<AxisState>& states, int follower);

struct LinkTime {
  int follower = -1, parent = -1;
  double worst_case_time = 0;  // T_i, s
  double first_arc = 0;        // tau_i, s: the bang arc before the switching curve (worst case)
  int first_sign = 0;          // sign of the follower's first input (0 when already captured)
  bool certified = false;      // the leader can force T_i (see the header comment)
};

struct TreeTimeBound {
  std::vector<LinkTime> links;  // one per follower, in top_down_order
  double upper_bound = 0;       // T_bar = max_i T_i, s
  int critical_follower = -1;   // the follower attaining T_bar (smallest id on ties); -1 if none
  double certified_lower_bound = 0;  // max of T_i over certified links, s (0 if none)
  bool exact() const { return certified_lower_bound == upper_bound; }  // then T* = T_bar
};

/// Per-link worst-case times, T_bar and the certificate. Validates the tree and the states.
TreeTimeBound tree_time_bound(const PursuitTree& tree, const std::vector<AxisState>& states);

}  // namespace mast::problems
