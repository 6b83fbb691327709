#pragma once
// A follower's open-loop minimum-time capture of a leader whose input is KNOWN in advance
// (thesis 5.5, the saddle-point half of min-max optimality): with z = x_i - x_0 on one axis,
//     z'' = u_i - u_0(t),  |u_i| <= beta_i,  u_0 piecewise constant,
//     minimise T  s.t.  z(T) = 0, z'(T) = 0.
//
// Multi-phase collocation. u_0 jumps at its switch times t_1 < ... < t_m, so the horizon is cut
// there: within phase k (on [t_k, t_{k+1}), t_0 = 0) the leader plays the constant c_k and
// z'' = w with w in [-beta_i - c_k, beta_i - c_k], a DoubleIntegrator<1> with shifted,
// asymmetric bounds whose solution is smooth inside the phase whenever the follower's switches
// sit on the leader's. Phases before the end phase K have their fixed durations t_{k+1} - t_k;
// phase K has a free duration in (0, t_{K+1} - t_K] (unbounded for the last phase); continuity
// of (z, z') links consecutive phases.
//
// Why the first feasible end phase gives the minimum. Once z = z' = 0 the follower can stay
// captured by playing u_i = u_0 (admissible because |u_0| <= beta_i, checked), so the set of
// capture times is an interval [T*, inf). Capture by the end t_{K+1} of phase K is therefore
// feasible exactly for K >= K*, the phase containing T*, and every end in a later phase comes
// at or after t_{K*+1} >= T*. So phases are tried in order with a fixed-duration feasibility
// solve "captured at t_{K+1}?" (every duration fixed, so the constraints are linear and a local
// solver's infeasibility verdict can be trusted; the last phase has no end, so its length is
// doubled from a rough estimate until capture is feasible). At the first feasible K the
// free-duration minimum-time solve starts from that feasible point; the cubic guesses of
// min_time_by_collocation (scaled durations) are fallbacks, tried only if it fails. Within the
// end phase the feasible end times form an interval and, for each fixed duration, the feasible
// trajectories a convex set, so descent from a feasible point is not expected to stop at a
// spurious local minimum in T (an argument, not a certificate: the result is a local solve).
// Each solve is capped at 400 iterations (or options.max_iterations if smaller): a stalled
// interior-point run (barrier parameter at its floor while the switch crawls node by node)
// rarely recovers and is better handed to the next guess.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "mast/dynamics/piecewise_constant_input.hpp"
#include "mast/problems/time_optimal/collocation_defects.hpp"
#include "mast/solvers/nlp/result.hpp"
#include "mast/solvers/nlp/solver.hpp"

namespace mast::problems {

struct FollowerMinTime {
  solvers::Result result;   // of the returned minimum-time solve (or the last failed one)
  double duration = 0;  // s, capture time T from t = 0
  int end_phase = -1;   // phase K (0-based) in which the capture happens; -1 when none found
  int phases = 0;       // leader phases up to and including end_phase (end_phase + 1)
  // Solution at the collocation points of every phase 0..end_phase, phase after phase. Each
  // inner phase boundary appears twice (end of one phase, start of the next): the state agrees
  // there, the inputs are the one-sided values.
  Eigen::VectorXd t;           // s
  Eigen::VectorXd z, zdot;     // m, m/s: difference state
  Eigen::VectorXd w;           // m/s^2: relative acceleration u_i - u_0
  Eigen::VectorXd u_follower;  // m/s^2: u_i = w + u_0
  Eigen::VectorXi phase;       // phase index of each point
  int starts = 0;              // minimum-time solves tried in the end phase (they stop at
                               // the first success)
  int successful_starts = 0;   // 1 on success, else 0
};

/// Minimum capture time of the follower against the known leader input (see the header).
/// grid_per_phase: the collocation grid used in every phase. Throws std::invalid_argument for a
/// non-finite z0 or zdot0, accel_bound_follower not finite or <= 0, a leader input that fails
/// PiecewiseConstantInput::validate with bound accel_bound_follower (|u_0| <= beta_i is what
/// lets the follower stay captured), a grid with fewer than 3 nodes or empty guess_scales.
/// A failed solve is reported in result.status with end_phase = -1; only an "infeasible"
/// verdict of a feasibility solve moves on to the next phase.
FollowerMinTime follower_min_time_against(
    double z0, double zdot0, double accel_bound_follower,
    const dynamics::PiecewiseConstantInput& leader_input, const CollocationGrid& grid_per_phase,
    const std::string& solver = "ipopt", const solvers::SolverOptions& options = {},
    const std::vector<double>& guess_scales = {0.25, 1.0, 4.0});

}  // namespace mast::problems
