#pragma once
// Intelligent Driver Model (IDM) calibration as a least-squares problem: the longitudinal
// baseline of traffic identification, calibrated "the same way" as mast's k_theta and lane-less
// identifications (templated residuals, exact Jacobians, one least-squares layer and one
// uncertainty module, solvers/least_squares/).
//
// Model (Treiber, Hennecke and Helbing 2000; Treiber and Kesting, Traffic Flow Dynamics, 2013):
//   dv/dt = a [1 - (v/v0)^delta - (s*(v, dv)/s)^2],   delta = 4 (fixed),
//   s*(v, dv) = s0 + max(0, v T + v dv / (2 sqrt(a b))),   dv = v - v_leader (approach rate),
//   s = leader_y - y - (length + leader_length) / 2   (bumper-to-bumper gap, centres given).
// The max is kept exact (not smoothed): it is a kink in the residuals only on the measure-zero
// set where v T + v dv / (2 sqrt(ab)) = 0, which the solvers tolerate. Without a leader only the
// free term a [1 - (v/v0)^4] acts.
//
// Collision guard: the gap entering the interaction term is floored at gap_floor (default
// 0.1 m): s_eff = max(s, gap_floor). A simulated overlap then gives a large but finite
// deceleration (and zero derivative of s_eff with respect to the position), so the residuals and
// their AD derivatives stay finite for every parameter the solver tries.
//
// Simulation: the follower starts from its observed state (y, vy at the first sample) and is
// integrated with Treiber's ballistic update (the scheme of his calibration and simulation
// tools), acceleration held over a step:
//   v+ = v + a h,  y+ = y + v h + a h^2 / 2,  or, if v + a h < 0, the vehicle stops within the
//   step: y+ = y - v^2 / (2 a), v+ = 0  (speed floored at 0; vehicles never reverse).
// Each sampling interval is split into ceil(dt / max_step) equal steps (max_step 0.1 s by
// default). The leader is replayed: its centre position and speed are interpolated linearly
// between samples; an interval whose two ends do not both have a leader is free road.
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "mast/solvers/least_squares/least_squares_problem.hpp"
#include "mast/solvers/nlp/autodiff.hpp"

namespace mast::problems {

/// One observed follower (a window of a trajectory) with its leader replayed at the same times.
struct FollowerCase {
  std::string name;              // for messages ("veh24", "vehicle 7 window 3", ...)
  std::vector<double> t;         // s, strictly increasing (uniform or not)
  std::vector<double> y, vy;     // m, m/s: the follower's centre position along the road and
                                 // speed (vy is used for the initial state only)
  std::vector<double> leader_y, leader_vy;  // m, m/s: the leader's centre and speed at each t;
                                            // NaN (both) where the follower has no leader
  double length = 4.5, leader_length = 4.5;  // m

  std::size_t size() const { return t.size(); }
  bool has_leader(std::size_t i) const { return std::isfinite(leader_y[i]); }
  /// Observed bumper-to-bumper gap at row i (NaN without a leader).
  double observed_gap(std::size_t i) const {
    return leader_y[i] - y[i] - 0.5 * (length + leader_length);
  }
};

/// Throws std::invalid_argument "follower case 'NAME': row R: ..." (naming the quantity and the
/// value) for: fewer than 2 samples, size mismatches, non-finite t, y or vy, negative vy,
/// time that does not increase, leader_y and leader_vy not both NaN or both finite, infinite
/// leader values, non-positive lengths.
void validate(const FollowerCase& c);
void validate(const std::vector<FollowerCase>& cases);

/// Splits a case into consecutive windows of `window_s` seconds (the last one may be shorter;
/// every window has at least 2 samples). Window k spans rows
/// [r_k, r_{k+1}] with r_{k+1} the first row at or after t_0 + (k+1) window_s, so consecutive
/// windows share their boundary sample (which is each window's initial state). Each window is
/// named "NAME[t_first, t_last]". Throws std::invalid_argument for a bad case or window_s <= 0.
std::vector<FollowerCase> split_into_windows(const FollowerCase& c, double window_s);

/// Parameter order of every IDM parameter vector in mast.
enum IdmParameter {
  desired_speed = 0,         // v0, m/s
  time_gap = 1,              // T, s
  minimum_gap = 2,           // s0, m
  max_acceleration = 3,      // a, m/s^2
  comfortable_deceleration = 4,  // b, m/s^2
};
inline constexpr int kIdmParameters = 5;
/// "v0", "T", "s0", "a", "b".
const char* idm_parameter_name(int j);
/// With units, e.g. "v0 [m/s]".
std::string idm_parameter_label(int j);

struct IdmParameters {
  double v0 = 20.0, T = 1.5, s0 = 2.0, a = 1.0, b = 1.5;
  Eigen::VectorXd vector() const;
  static IdmParameters from_vector(const Eigen::VectorXd& p);
};

template <class S>
using IdmVec = Eigen::Matrix<S, Eigen::Dynamic, 1>;

/// Free-road term a [1 - (v/v0)^4].
template <class S>
S idm_free_acceleration(const IdmVec<S>& p, const S& v) {
  const S r = v / p(desired_speed);
  const S r2 = r * r;
  return p(max_acceleration) * (1.0 - r2 * r2);
}

/// Desired gap s*(v, dv) = s0 + max(0, v T + v dv / (2 sqrt(a b))).
template <class S>
S idm_desired_gap(const IdmVec<S>& p, const S& v, const S& dv) {
  using std::sqrt;
  S dynamic = v * p(time_gap) + v * dv / (2.0 * sqrt(p(max_acceleration) * p(comfortable_deceleration)));
  if (dynamic < 0.0) dynamic = 0.0 * dynamic;  // keeps the derivative vector sized
  return p(minimum_gap) + dynamic;
}

/// IDM acceleration behind a leader at gap s with approach rate dv = v - v_leader; the gap is
/// floored at gap_floor (see the collision guard above).
template <class S>
S idm_acceleration(const IdmVec<S>& p, const S& v, const S& s, const S& dv, double gap_floor = 0.1) {
  S s_eff = s;
  if (s_eff < gap_floor) s_eff = 0.0 * s + gap_floor;
  const S q = idm_desired_gap<S>(p, v, dv) / s_eff;
  return idm_free_acceleration<S>(p, v) - p(max_acceleration) * q * q;
}

/// Equilibrium gap s_e(v) = (s0 + v T) / sqrt(1 - (v/v0)^4) for 0 <= v < v0 (infinite at v0).
double idm_equilibrium_gap(const IdmParameters& p, double v);

struct IdmSimulationOptions {
  double max_step = 0.1;   // s, longest ballistic step
  double gap_floor = 0.1;  // m, collision guard
};

template <class S>
struct IdmTrajectory {
  IdmVec<S> y, v;  // simulated centre position (m) and speed (m/s) at every t of the case
};

/// Simulates the follower over the case's times from its observed initial state with the leader
/// replayed (see above). The case must be valid (not re-checked here, for speed).
template <class S>
IdmTrajectory<S> simulate_idm_follower(const FollowerCase& c, const IdmVec<S>& p,
                                       const IdmSimulationOptions& o = {}) {
  const std::size_t n = c.t.size();
  const double half = 0.5 * (c.length + c.leader_length);
  IdmTrajectory<S> out;
  out.y.resize(static_cast<Eigen::Index>(n));
  out.v.resize(static_cast<Eigen::Index>(n));
  const S zero = 0.0 * p(0);  // a zero carrying sized derivatives
  S y = zero + c.y[0], v = zero + c.vy[0];
  out.y(0) = y;
  out.v(0) = v;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double dt = c.t[i + 1] - c.t[i];
    const int steps = std::max(1, static_cast<int>(std::ceil(dt / o.max_step - 1e-9)));
    const double h = dt / steps;
    const bool leader = c.has_leader(i) && c.has_leader(i + 1);
    for (int k = 0; k < steps; ++k) {
      S acc;
      if (leader) {
        const double w = static_cast<double>(k) / steps;
        const double ly = (1 - w) * c.leader_y[i] + w * c.leader_y[i + 1];
        const double lv = (1 - w) * c.leader_vy[i] + w * c.leader_vy[i + 1];
        acc = idm_acceleration<S>(p, v, (ly - half) - y, v - lv, o.gap_floor);
      } else {
        acc = idm_free_acceleration<S>(p, v);
      }
      const S v_next = v + acc * h;
      if (v_next >= 0.0) {
        y = y + v * h + (0.5 * h * h) * acc;
        v = v_next;
      } else {  // stops within the step (acc < 0 since v >= 0)
        y = y - v * v / (2.0 * acc);
        v = 0.0 * v;
      }
    }
    out.y(static_cast<Eigen::Index>(i + 1)) = y;
    out.v(static_cast<Eigen::Index>(i + 1)) = v;
  }
  return out;
}

/// What the calibration fits.
enum class IdmObjective {
  position,  // y_sim - y_obs at every row after the first (as mast's lane-less identification)
  gap,       // s_sim - s_obs at rows with a leader (Treiber's calibTraj, absolute gaps)
  log_gap,   // log(s_sim / s_obs) at rows with a leader (calibTraj's log-gap variant);
             // s_sim floored at gap_floor; every observed gap used must be > 0
};
const char* to_string(IdmObjective objective);

/// Number of residuals of the objective over the cases (the first row of each case is the
/// initial state, identically matched, and never counts).
int idm_residual_count(const std::vector<FollowerCase>& cases, IdmObjective objective);

/// Number of residuals of the objective for one case.
int idm_case_residual_count(const FollowerCase& c, IdmObjective objective);

/// Residuals of the objective for one case, for full parameters p (5).
template <class S>
IdmVec<S> idm_case_residuals(const FollowerCase& c, const IdmVec<S>& p, IdmObjective objective,
                             const IdmSimulationOptions& o = {}) {
  using std::log;
  IdmVec<S> r(idm_case_residual_count(c, objective));
  Eigen::Index m = 0;
  const IdmTrajectory<S> sim = simulate_idm_follower<S>(c, p, o);
  const double half = 0.5 * (c.length + c.leader_length);
  for (std::size_t i = 1; i < c.size(); ++i) {
    const auto ii = static_cast<Eigen::Index>(i);
    if (objective == IdmObjective::position) {
      r(m++) = sim.y(ii) - c.y[i];
    } else if (c.has_leader(i)) {
      const S s_sim = (c.leader_y[i] - half) - sim.y(ii);
      if (objective == IdmObjective::gap) {
        r(m++) = s_sim - c.observed_gap(i);
      } else {
        const S s_eff = s_sim < o.gap_floor ? S(0.0 * s_sim + o.gap_floor) : s_sim;
        r(m++) = log(s_eff / c.observed_gap(i));
      }
    }
  }
  return r;
}

struct IdmBounds {
  IdmParameters lower{1.0, 0.1, 0.0, 0.1, 0.1};
  IdmParameters upper{70.0, 5.0, 15.0, 6.0, 10.0};
};

struct IdmProblemOptions {
  std::array<bool, kIdmParameters> free{true, true, true, true, true};  // which are estimated
  IdmParameters start;       // start of the free ones, value of the fixed ones
  IdmBounds bounds;
  IdmObjective objective = IdmObjective::position;
  IdmSimulationOptions simulation;
};

/// The least-squares problem: one parameter block "idm_parameters" (all 5, in IdmParameter
/// order, within the bounds; a parameter that is not free is held at its start with lower =
/// upper), one residual block per case with residuals ("case K: NAME"; a case without residuals
/// of the objective, e.g. free road for the gap objective, adds none). Jacobians by forward-mode
/// automatic differentiation of idm_case_residuals; the layer scales the parameters by their
/// Jacobian column norms at the start.
struct IdmProblem {
  solvers::LeastSquaresProblem problem;
  std::vector<int> free;  // indices of the free parameters, ascending
  IdmObjective objective = IdmObjective::position;
  IdmSimulationOptions simulation;

  static constexpr const char* kBlock = "idm_parameters";
};

/// Throws std::invalid_argument for bad cases (validate), no free parameter, bounds with
/// lower > upper or outside (0, inf) where the model needs positivity (v0, T, a, b > 0,
/// s0 >= 0), a start outside its bounds (naming the parameter), more free parameters than
/// residuals, or (log_gap) an observed gap <= 0 (naming case and row).
IdmProblem idm_problem(const std::vector<FollowerCase>& cases, const IdmProblemOptions& options = {});

}  // namespace mast::problems
