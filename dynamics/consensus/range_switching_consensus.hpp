#pragma once
// Consensus (6.1) in 2-D over a graph that switches with the agents' positions (thesis 6.1,
// Experiment 3 of 6.3, Fig. 6.12-6.13). Agents i and j are linked when
// ||p_i - p_j|| <= range (the thesis: 50 m). Both axes use the same graph:
//   p_i' = v_i,   v_i' = u_i - gamma v_i,   u_i = -(L^sigma(t) p)_i,
// with L of the chosen interaction form (the experiments use the centroid form).
//
// Speed limit. Experiment 5 "fixes the speed of the quadrotors to 5 m/s"; the units fly the
// consensus output through the waypoint loop (3.15), f = K_f (K_p (p* - p) - v), whose velocity
// set point is what a speed limit caps. (6.1) has that shape with K_f = gamma and set point
// c_i = u_i / gamma, so the limit saturates the COMMANDED velocity:
//   v_i' = gamma (sat(c_i) - v_i),   sat(c) = c min(1, max_speed / ||c||).
// Without saturation this is (6.1) exactly. The velocity itself is a state of the vehicle and
// cannot be clipped; but v' points into the ball ||v|| <= max_speed whenever ||v|| >= max_speed,
// so a start inside the ball stays inside: a far agent cruises at up to max_speed and slows
// down as it arrives, as the virtual units did.
//
// Hysteresis h >= 0: an absent link is made when the distance falls to range; a present link is
// broken when it exceeds range (1 + h). The graph at t = 0 holds the pairs within range.
//
// Integration: fixed-step RK4 restarted at every switch. Inside a step from (t, x) the solution
// is taken to be x(t + s) = rk4_step(t, x, s), so a switching instant is the root s of
// ||p_i(t + s) - p_j(t + s)|| - threshold, found by Brent's method (the event locator of
// dynamics/integrators) to event_time_tolerance; the same extension gives the output samples.
// A pair whose distance crosses its threshold and comes back within one step is not seen, so
// the step bounds how brief a contact can be and still count. Crossings closer in time than
// simultaneity_tolerance are one switch.
//
// Records: the switching times with the links made and broken and the positions there; one
// interval per graph with its dwell time and, from the state at its start, the limit Theorem 4
// (errata 6, docs/errata.md) predicts for every agent if that graph were kept: the consensus point
// of the agent's connected component. With a fixed graph and no saturation the prediction stays
// constant along the interval (w^T L = 0 makes w.(p + v / gamma) invariant), so its jumps at the
// switches are the "kink in the consensus point" of Fig. 6.13 (under an active speed limit it
// is what the unsaturated law would reach from there). The distinct graphs visited are
// listed with their interaction matrices, for dwell-time certificates (Theorem 5) over them.
#include <Eigen/Core>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "mast/dynamics/consensus/consensus_network.hpp"
#include "mast/dynamics/graphs/communication_graph.hpp"

namespace mast::dynamics {

/// n x 2 per quantity: row i is agent i's (x, y).
struct SwarmState {
  Eigen::MatrixX2d position;  // m
  Eigen::MatrixX2d velocity;  // m/s
};

struct RangeSwitchingOptions {
  double range = 50;      // m: a link is made at ||p_i - p_j|| <= range
  double hysteresis = 0;  // >= 0: a link is broken at ||p_i - p_j|| > range (1 + hysteresis)
  double damping = 1;     // gamma, 1/s, > 0 (the thesis's beta in (6.1); errata 3)
  InteractionForm form = InteractionForm::centroid;
  double max_speed = std::numeric_limits<double>::infinity();  // m/s, > 0; inf: no limit
  double step = 1e-2;                                          // s, RK4 step
  double output_interval = 0.1;  // s, trajectory samples at k * output_interval and at the end
  double event_time_tolerance = 1e-12;    // s, Brent bracket for a switching instant
  double simultaneity_tolerance = 1e-10;  // s
  int max_switches = 100000;  // stop (completed = false) after this many, e.g. chattering
};

struct GraphSwitch {
  double t = 0;                                   // s
  std::vector<std::pair<int, int>> made, broken;  // ascending
  Eigen::MatrixX2d position;                      // m, at t
};

struct GraphInterval {
  double start = 0, end = 0;  // s
  int graph = 0;              // index into RangeSwitchingTrace::graphs
  // Theorem 4 per connected component from the state at `start` (row i: agent i's limit, m).
  Eigen::MatrixX2d predicted_limit;
  double dwell() const { return end - start; }
};

struct VisitedGraph {
  std::vector<std::pair<int, int>> edges;  // ascending
  CommunicationGraph graph;
  Eigen::MatrixXd interaction;  // L of the form (n x n)
  bool connected = false;
};

struct RangeSwitchingTrace {
  std::vector<double> t;                 // s, output sample times
  std::vector<SwarmState> samples;       // state at each sample time
  std::vector<GraphSwitch> switches;     // in time order
  std::vector<GraphInterval> intervals;  // switches.size() + 1 of them, covering [0, t_final]
  std::vector<VisitedGraph> graphs;      // distinct graphs in order of first visit
  double t_final = 0;                    // s: the horizon unless stopped early
  SwarmState final_state;
  bool completed = true;
  std::string message;  // why it stopped early

  std::vector<double> switching_times() const;
  std::vector<double> dwell_times() const;
};

/// The graph from positions and range: communication_graph of dynamics/graphs in 2-D.
CommunicationGraph range_graph(const Eigen::MatrixX2d& positions, double range);

/// The hysteresis rule from the previous graph: a pair linked in `previous` stays linked while
/// within range (1 + hysteresis); an unlinked pair becomes linked within range.
CommunicationGraph range_graph(const Eigen::MatrixX2d& positions, double range, double hysteresis,
                               const CommunicationGraph& previous);

/// Sorted edge list (i < j) of a graph.
std::vector<std::pair<int, int>> edge_list(const CommunicationGraph& graph);

/// Theorem 4 (errata 6) per connected component of L's graph: row i is the limit of agent i.
Eigen::MatrixX2d predicted_limits(const Eigen::MatrixXd& L, const SwarmState& state,
                                  double damping);

/// Simulates from `initial` over [0, horizon]. Throws std::invalid_argument naming the argument
/// and its value for: range, damping, step, output_interval or tolerances not finite and > 0;
/// hysteresis < 0 or not finite; max_speed not > 0 (NaN); horizon < 0 or not finite;
/// max_switches < 1; no agents; position and velocity row counts that differ; a non-finite
/// initial position or velocity (naming the agent).
RangeSwitchingTrace simulate_range_switching_consensus(const SwarmState& initial, double horizon,
                                                       const RangeSwitchingOptions& options = {});

}  // namespace mast::dynamics
