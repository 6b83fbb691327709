#pragma once
// Exact (event-driven) simulation of a pursuit tree under the continuous-time law (5.5)-(5.6),
// one axis, for a piecewise-constant leader input. No time step: between events every input is
// constant, so every state is a quadratic in time and events are roots of quadratics.
//
// Each follower's link is in one of three modes (b = beta_i - beta_p):
//   bang(sigma)    u_i = sigma beta_i, with sigma = -sign(s_i) off the switching curve;
//   sliding        on the curve, where the law chatters; its Filippov solution slides along the
//                  curve with z'' = -b sign(zdot), i.e. the equivalent input
//                  u_i = u_p - b sign(zdot), admissible because |u_p| <= beta_p; it reaches the
//                  origin after exactly |zdot| / b whatever the parent does. (A bang arc can
//                  meet either branch of the curve: a parent that helps, |z''| > b, can bring it
//                  to the branch it is already moving along.)
//   captured       z = zdot = 0 and u_i = u_p (admissible since beta_p < beta_i): a captured
//                  link stays captured, so the capture time is final.
// A link goes bang -> sliding -> captured (or starts further along). Inputs are computed top-
// down because a sliding or captured follower's input is its parent's plus a constant.
//
// The capture time of a link therefore depends on the parent's input only during the bang arc;
// tests/problems/test_exact_tree_simulation.cpp checks it against the closed form.
#include <string>
#include <vector>

#include "mast/dynamics/piecewise_constant_input.hpp"
#include "mast/problems/consensus_tracking/pursuit_tree.hpp"

namespace mast::problems {

enum class LinkMode { bang, sliding, captured };

struct ExactTreeOptions {
  double horizon_s = 1e4;           // stop here if not every link is captured
  std::vector<double> sample_times; // s, ascending: states are recorded at these instants
  int max_events = 10'000'000;      // guards against a pathological input
};

struct LinkOutcome {
  int follower = -1, parent = -1;
  int first_sign = 0;           // sign of the first bang input (0: started sliding or captured)
  double curve_time = 0;        // s, when the link reached its switching curve
  double capture_time = -1;     // s, when z = zdot = 0 for good; -1 if not by the horizon
  double max_abs_separation = 0;       // max |z_i(t)| = max |x_i - x_p|, m
  double max_abs_separation_time = 0;  // s
};

struct TreeSample {
  double time = 0;
  std::vector<AxisState> states;  // absolute, per agent
  std::vector<double> inputs;     // m/s^2, per agent (equivalent inputs while sliding)
};

struct ExactTreeRun {
  std::vector<LinkOutcome> links;  // one per follower, in top_down_order
  double consensus_time = -1;      // max capture time, s; -1 when not all captured
  bool all_captured = false;
  long events = 0;
  std::vector<TreeSample> samples;
  std::string message;  // why the run stopped early, empty otherwise
};

/// Validates the tree, the states (absolute, per agent) and |u_0| <= beta_0 (std::invalid_argument).
ExactTreeRun simulate_tree_exact(const PursuitTree& tree, const std::vector<AxisState>& states,
                                 const dynamics::PiecewiseConstantInput& leader_input,
                                 const ExactTreeOptions& options = {});

/// The leader input that forces a certified link (tree_time_bound) to take its worst-case time:
/// u_0 = sigma beta_0 on [0, tau_{k_1}) for the first link k_1 of the path to the follower, then
/// -sigma beta_0 (for a child of the leader that tail is the mirror strategy u_0 = beta_0
/// sign(u_i), the saddle input). Throws std::invalid_argument if the link is not certified.
dynamics::PiecewiseConstantInput forcing_leader_input(const PursuitTree& tree,
                                                      const TreeTimeBound& bound, int follower);

}  // namespace mast::problems
