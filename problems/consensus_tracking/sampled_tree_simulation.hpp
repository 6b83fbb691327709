#pragma once
// Sampled-data min-max consensus tracking on one axis: thesis (5.3) with the implementation of
// 5.6.2 (safe distance and PID hand-off) and the constants of the thesis's code (errata 12,
// docs/errata.md). 2-D runs use two independent simulations, one per axis, as the thesis does.
//
// Model. Agent a_0 (the leader) plays a PiecewiseConstantInput u_0 with |u_0| <= beta_0. Every
// follower a_i samples at t_k = k T_s its error to the formation point behind its parent,
//     e_i = x_i - x_p(i) - offset_i,   e_i' = v_i - v_p(i),
// and holds its input until t_{k+1}:
//   * pursuit mode: u_i = pursuit_acceleration(link_i, e_i, e_i'), the law (5.5)-(5.6) with
//     errata 1, until |e_i| <= handoff_radius at a sample;
//   * then, latched, PID mode: u_i = sat_{beta_i}(-(kp e_i + kd e_i' + ki I_i)), I_i the sum of
//     e_i T_s over earlier PID samples, frozen while the output saturates (anti-windup).
// All followers sample synchronously: every input is computed from the states at t_k, then all
// states advance. Across a step the plant is the exact double integrator with constant input,
// x += v h + u h^2 / 2, v += u h (the leader's step is split at its own switch times), so the
// only approximation is the sampling itself.
//
// Default PID: a triple closed-loop pole at -w with w = 2 rad/s on e'' = u (e, e' measured),
//     (s + w)^3 = s^3 + kd s^2 + kp s + ki  =>  kd = 3w, kp = 3w^2, ki = w^3,
// i.e. kd = 6 1/s, kp = 12 1/s^2, ki = 8 1/s^3: critically damped (no PID overshoot for a
// stationary parent), the integral removes the steady error behind a parent that keeps
// accelerating, and w T_s = 0.02 at the thesis's 100 Hz. At hand-off (|e| = 0.1 m, |e'| about
// sqrt(2 b 0.1) ~ 0.4 m/s on the switching curve) the output saturates in the direction the law
// was braking, so the hand-off does not kick the agent.
//
// Measured per follower (at the samples t_k, k = 0..steps):
//   hand-off time      first t_k with |e_i| <= handoff_radius (NaN when never);
//   consensus time     the first t_k such that |e_i| <= consensus_position_tolerance and
//                      |e_i'| <= consensus_velocity_tolerance at every sample from t_k to the end
//                      of the run (NaN when the last sample violates it). A finite run can only
//                      certify "for the rest of the run";
//   capture time       the first t_k at which both tolerances hold (first entry; it may leave
//                      again): the quantity to compare with closed-form capture times, since
//                      the sampled law without hand-off chatters around e = 0 for ever;
//   distance covered   the exact path length int |v_i| dt (a step where v changes sign counts
//                      both parts);
//   overshoot          the largest excursion of e_i past zero against the approach direction:
//                      max_k max(0, -sigma e_i(t_k)), in m, with sigma = sign(e_i(0)) when
//                      |e_i(0)| exceeds the consensus position tolerance, else -sign(e_i'(0))
//                      when |e_i'(0)| exceeds the velocity tolerance, else 0 (a link that starts
//                      in consensus has no approach direction and reports 0);
//   formation overshoot the same for E_i = x_i - x_0 - (sum of the offsets on the path to the
//                      leader): the overshoot of the agent's final point in the formation;
//   max separation     max_k |x_i - x_p(i)|, m (communication preservation; thesis 5.3).
#include <cstdint>
#include <limits>
#include <vector>

#include "mast/dynamics/piecewise_constant_input.hpp"
#include "mast/problems/consensus_tracking/pursuit_tree.hpp"

namespace mast::problems {

/// PID gains on the error e (m) and its rate e' (m/s); the output is an acceleration.
struct PidGains {
  double kp = 12;  // 1/s^2
  double ki = 8;   // 1/s^3
  double kd = 6;   // 1/s

  /// The triple-pole design of the header comment: kp = 3w^2, ki = w^3, kd = 3w (w in rad/s).
  static PidGains triple_pole(double w) { return {3 * w * w, w * w * w, 3 * w}; }
};

struct SampledTreeOptions {
  double sample_period = 0.01;  // T_s, s (100 Hz outer loop of the thesis's code)
  double duration = 10;         // s; the run has round(duration / T_s) steps
  bool handoff = true;          // false: the min-max law for the whole run
  double handoff_radius = 0.1;  // m
  PidGains pid;
  double consensus_position_tolerance = 0.05;  // m
  double consensus_velocity_tolerance = 0.05;  // m/s
  int record_every = 1;                        // store every n-th sample; 0 stores nothing
  // When finite, the initial tree is validated against this radius (m) as well.
  double communication_radius = std::numeric_limits<double>::infinity();
};

/// One axis of a run: the tree, the initial states and offsets per agent id, the leader input.
struct SampledTreeSetup {
  PursuitTree tree;
  std::vector<AxisState> initial;  // per agent id
  std::vector<double> offset;      // per agent id, m; the leader's entry is ignored
  dynamics::PiecewiseConstantInput leader_input;  // m/s^2, |u_0| <= beta_0
};

struct AgentOutcome {
  int agent = -1, parent = -1;
  int depth = 0;                  // hops to the leader
  double handoff_time = std::numeric_limits<double>::quiet_NaN();    // s
  double consensus_time = std::numeric_limits<double>::quiet_NaN();  // s
  double capture_time = std::numeric_limits<double>::quiet_NaN();    // s
  double distance = 0;            // m
  double overshoot = 0;           // m
  double formation_overshoot = 0; // m
  double max_separation = 0;      // m
  double final_position = 0, final_velocity = 0;  // m, m/s
  double final_error = 0, final_error_rate = 0;   // e_i, e_i' at the end, m, m/s

  bool handed_off() const { return handoff_time == handoff_time; }
  bool reached_consensus() const { return consensus_time == consensus_time; }
  bool captured() const { return capture_time == capture_time; }
};

/// Stored samples, agent-major within a sample: value of agent a at sample j is [j * n + a]
/// (agent ids). u is the input held from that sample on (the leader's value at the sample: it
/// may switch inside the period); e, e_rate the follower's error (0 for the leader).
struct SampledTreeRecord {
  int agents = 0;
  std::vector<double> t;
  std::vector<double> x, v, u, e, e_rate;

  std::size_t samples() const { return t.size(); }
  double at(const std::vector<double>& column, std::size_t sample, int agent) const {
    return column[sample * static_cast<std::size_t>(agents) + static_cast<std::size_t>(agent)];
  }
};

struct SampledTreeResult {
  double end_time = 0;  // s
  long steps = 0;
  std::vector<AgentOutcome> agents;  // per agent id (the leader's entry has depth 0, no times)
  double consensus_time = std::numeric_limits<double>::quiet_NaN();  // max over followers, s
  bool all_handed_off = false, all_consensus = false;
  SampledTreeRecord record;
};

/// The simulation as an object, for runs in pieces and benchmarks: the constructor validates
/// and lays the agents out in top-down order (structure of arrays); advance() allocates nothing
/// beyond the record reserved at construction and makes no virtual calls.
class SampledTreeSimulation {
 public:
  /// Throws std::invalid_argument: the tree (validate_pursuit_tree, naming agents; with the
  /// radius when finite), the leader input against beta_0, sizes, non-finite states or
  /// offsets, and options (naming the option, its value and its limit).
  SampledTreeSimulation(const SampledTreeSetup& setup, const SampledTreeOptions& options);

  /// Back to the initial states and empty statistics (the record keeps its capacity).
  void reset();
  /// Advances by min(steps, remaining) sampling periods.
  void advance(long steps);
  long steps_done() const { return k_; }
  long steps_total() const { return steps_total_; }
  int agents() const { return n_; }
  /// Outcomes up to now (the consensus times refer to the samples so far).
  SampledTreeResult result() const;

 private:
  void sample_record();
  void step_leader(double t0, double h);

  SampledTreeOptions o_;
  dynamics::PiecewiseConstantInput leader_input_;
  int n_ = 0;
  long steps_total_ = 0, k_ = 0;
  double h_ = 0, half_h2_ = 0;
  // Agents in top-down order; slot 0 is the leader, parent_[s] < s.
  std::vector<int> id_, slot_of_, parent_, depth_;
  std::vector<double> beta_, offset_, path_offset_;
  std::vector<double> x0_, v0_;
  std::vector<double> x_, v_, u_, integral_;
  std::vector<std::uint8_t> pid_;
  std::vector<double> sigma_, sigma_formation_;
  std::vector<long> handoff_step_, last_violation_step_, first_entry_step_;
  std::vector<double> distance_, overshoot_, formation_overshoot_, separation_;
  SampledTreeRecord record_;
};

/// Runs setup for options.duration and returns the outcomes (and the record when asked).
SampledTreeResult simulate_sampled_tree(const SampledTreeSetup& setup,
                                        const SampledTreeOptions& options = {});

/// One follower's difference trajectory (t, e, e') sampled on its own grid.
struct DifferenceTrajectory {
  std::vector<double> t, e, e_rate;  // s, m, m/s
};

/// The difference trajectory of `follower` from a record (all stored samples).
DifferenceTrajectory difference_trajectory(const SampledTreeRecord& record, int follower);

struct TrajectoryDeviation {
  double position = 0;  // RMS of e_a - e_b, m
  double velocity = 0;  // RMS of e_a' - e_b', m/s
  double combined = 0;  // sqrt(position^2 + velocity^2): the phase-plane distance, "units"
  int points = 0;
};

/// RMS deviation between two difference trajectories on the common grid t = j * grid_step over
/// [0, min(end_a, end_b)]. Between samples each trajectory is reconstructed exactly for a
/// constant relative acceleration on the interval (a = (e'_{k+1} - e'_k) / h): exact for the
/// sampled law when every sample was stored and the parent's input did not switch inside the
/// interval. Throws std::invalid_argument for sizes, non-increasing times, a start other than
/// t = 0, or grid_step not > 0.
TrajectoryDeviation rms_deviation(const DifferenceTrajectory& a, const DifferenceTrajectory& b,
                                  double grid_step);

}  // namespace mast::problems
