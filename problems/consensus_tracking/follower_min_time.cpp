// GCC 12 -O3 reports a false "iteration 2^63 invokes undefined behavior" inside Eigen's
// assignment loop when it instantiates interval_defects<DoubleIntegrator1D, double> in this
// unit (the loop runs over a fixed-size 2-vector); nothing here indexes out of range.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Waggressive-loop-optimizations"
#endif

#include "mast/problems/consensus_tracking/follower_min_time.hpp"

#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "mast/dynamics/double_integrator.hpp"
#include "mast/problems/time_optimal/min_time_problem.hpp"
#include "mast/problems/time_optimal/collocation_layout.hpp"
#include "mast/solvers/nlp/linear.hpp"
#include "mast/common/text.hpp"

namespace mast::problems {

namespace {

using Model = dynamics::DoubleIntegrator1D;
constexpr double kDurationMin = 1e-6;  // s, keeps the step of the end phase positive
constexpr int kMaxIterationsPerStart = 400;

/// CollocationDefects names itself "defects"; each phase needs its own name.
class PhaseDefects final : public solvers::ConstraintBlock {
 public:
  PhaseDefects(int k, const CollocationGrid& grid)
      : PhaseDefects(std::make_shared<CollocationDefects<Model>>(
                         grid, CollocationBlocks::phase(k).duration, CollocationBlocks::phase(k).states,
                         CollocationBlocks::phase(k).inputs),
                     k) {}
  int expected_size(int k) const override { return inner_->expected_size(k); }
  void evaluate(solvers::Blocks x, Eigen::Ref<Eigen::VectorXd> g) const override {
    inner_->evaluate(x, g);
  }
  std::vector<solvers::Nonzero> sparsity(int k) const override { return inner_->sparsity(k); }
  void jacobian(solvers::Blocks x, int k, Eigen::Ref<Eigen::VectorXd> values) const override {
    inner_->jacobian(x, k, values);
  }

 private:
  PhaseDefects(std::shared_ptr<const CollocationDefects<Model>> inner, int k)
      : solvers::ConstraintBlock(phase_block("defects", k), inner->touched(), inner->lower(),
                             inner->upper()),
        inner_(std::move(inner)) {}
  std::shared_ptr<const CollocationDefects<Model>> inner_;
};


/// (z, z') at the last point of phase k minus at the first point of phase k + 1.
std::shared_ptr<solvers::LinearConstraint> continuity(int k, int points) {
  std::vector<Eigen::SparseMatrix<double>> a(2, Eigen::SparseMatrix<double>(2, 2 * points));
  for (int r = 0; r < 2; ++r) {
    a[0].insert(r, 2 * (points - 1) + r) = 1.0;
    a[1].insert(r, r) = -1.0;
  }
  for (auto& m : a) m.makeCompressed();
  return std::make_shared<solvers::LinearConstraint>(
      phase_block("continuity", k), std::vector<std::string>{CollocationBlocks::phase(k).states, CollocationBlocks::phase(k + 1).states},
      std::move(a), Eigen::VectorXd::Zero(2), Eigen::VectorXd::Zero(2));
}

struct Setup {
  double z0, zdot0, beta;
  const dynamics::PiecewiseConstantInput* leader;
  CollocationGrid grid;

  int phase_count() const { return static_cast<int>(leader->values.size()); }
  double start(int k) const { return k == 0 ? 0.0 : leader->switch_times[k - 1]; }
  /// Fixed length of phase k (s); infinite for the last phase.
  double length(int k) const { return k + 1 < phase_count() ? start(k + 1) - start(k) : solvers::kInf; }
  double w_lower(int k) const { return -beta - leader->values[k]; }
  double w_upper(int k) const { return beta - leader->values[k]; }
};

/// Phases 0..end; phase `end` has duration bounds [lo, hi] and ends at the origin.
solvers::Problem build(const Setup& s, int end, double lo, double hi) {
  const int points = s.grid.points();
  solvers::Problem problem;
  for (int k = 0; k <= end; ++k) {
    const double d = k < end ? s.length(k) : hi;
    problem.add_variables({CollocationBlocks::phase(k).duration, Eigen::VectorXd::Constant(1, k < end ? d : lo),
                           Eigen::VectorXd::Constant(1, d), Eigen::VectorXd::Constant(1, d)});
    problem.add_variables(solvers::variables(CollocationBlocks::phase(k).states, Eigen::VectorXd::Zero(2 * points)));
    problem.add_variables(
        {CollocationBlocks::phase(k).inputs, Eigen::VectorXd::Constant(points, s.w_lower(k)),
         Eigen::VectorXd::Constant(points, s.w_upper(k)),
         Eigen::VectorXd::Constant(points, std::clamp(0.0, s.w_lower(k), s.w_upper(k)))});
    problem.add_constraint(std::make_shared<PhaseDefects>(k, s.grid));
    if (k > 0) problem.add_constraint(continuity(k - 1, points));
  }
  problem.add_constraint(std::make_shared<PointStateConstraint>("initial_state", CollocationBlocks::phase(0).states,
                                                                0, Eigen::Vector2d(s.z0, s.zdot0)));
  problem.add_constraint(std::make_shared<PointStateConstraint>(
      "final_state", CollocationBlocks::phase(end).states, points - 1, Eigen::Vector2d::Zero()));
  problem.add_cost(std::make_shared<DurationCost>(CollocationBlocks::phase(end).duration));
  return problem;
}

/// The cubic through (z0, zdot0) at t = 0 and the origin at t = total, sampled at every phase's
/// points, with its acceleration clamped to each phase's bounds. Knows nothing of the answer.
void set_cubic_guess(solvers::Problem& problem, const Setup& s, int end, double end_duration) {
  const double total = s.start(end) + end_duration;
  const int points = s.grid.points();
  for (int k = 0; k <= end; ++k) {
    const double d = k < end ? s.length(k) : end_duration;
    CollocationTrajectory guess;
    guess.duration = d;
    guess.states.resize(points, 2);
    guess.inputs.resize(points, 1);
    const Eigen::VectorXd z0 = Eigen::VectorXd::Constant(1, s.z0), zdot0 = Eigen::VectorXd::Constant(1, s.zdot0);
    const Eigen::VectorXd origin = Eigen::VectorXd::Zero(1);
    for (int p = 0; p < points; ++p) {
      const double t = s.start(k) + s.grid.fraction(p) * d;
      const CubicPoint c = cubic_between(z0, zdot0, origin, origin, total, t / total);
      guess.states.row(p) << c.position(0), c.velocity(0);
      guess.inputs(p, 0) = std::clamp(c.acceleration(0), s.w_lower(k), s.w_upper(k));
    }
    set_initial_trajectory(problem, guess, CollocationBlocks::phase(k));
  }
}

/// Every block's initial value taken from a solution of a problem with the same layout.
void set_guess_from(solvers::Problem& problem, const solvers::Problem& solved, const Eigen::VectorXd& x) {
  for (const solvers::VariableBlock& b : solved.variable_blocks()) {
    Eigen::VectorXd v = solved.block_value(b.name, x);
    const int i = problem.variable_offset(b.name);
    v = v.cwiseMax(problem.variable_lower().segment(i, v.size()))
            .cwiseMin(problem.variable_upper().segment(i, v.size()));
    problem.set_initial(b.name, v);
  }
}

void fill_solution(FollowerMinTime& out, const solvers::Problem& problem, const Setup& s, int end) {
  const int points = s.grid.points(), n = points * (end + 1);
  out.t.resize(n);
  out.z.resize(n);
  out.zdot.resize(n);
  out.w.resize(n);
  out.u_follower.resize(n);
  out.phase.resize(n);
  for (int k = 0; k <= end; ++k) {
    const CollocationTrajectory phase =
        read_trajectory(problem, out.result.x, CollocationBlocks::phase(k), Model::state_size, Model::input_size);
    for (int p = 0; p < points; ++p) {
      const int i = k * points + p;
      out.t(i) = s.start(k) + s.grid.fraction(p) * phase.duration;
      out.z(i) = phase.states(p, 0);
      out.zdot(i) = phase.states(p, 1);
      out.w(i) = phase.inputs(p, 0);
      out.u_follower(i) = phase.inputs(p, 0) + s.leader->values[k];
      out.phase(i) = k;
    }
  }
  out.duration = out.t(n - 1);
}

}  // namespace

FollowerMinTime follower_min_time_against(double z0, double zdot0, double accel_bound_follower,
                                          const dynamics::PiecewiseConstantInput& leader_input,
                                          const CollocationGrid& grid,
                                          const std::string& solver_name,
                                          const solvers::SolverOptions& options,
                                          const std::vector<double>& guess_scales) {
  const std::string where = "follower_min_time_against: ";
  if (!std::isfinite(z0) || !std::isfinite(zdot0))
    throw std::invalid_argument(where + "initial difference state (z0 = " + common::shortest(z0) +
                                " m, zdot0 = " + common::shortest(zdot0) + " m/s) must be finite");
  if (!std::isfinite(accel_bound_follower) || !(accel_bound_follower > 0))
    throw std::invalid_argument(
        where + "follower acceleration bound beta_i = " + common::shortest(accel_bound_follower) +
        " m/s^2 is invalid; it must be finite and > 0");
  // |u_0| <= beta_i: beyond it the follower could not stay captured (see the header).
  leader_input.validate(where + "leader input (m/s^2, bound beta_i)", accel_bound_follower);
  if (grid.nodes < 3)
    throw std::invalid_argument(where + "grid_per_phase.nodes = " + std::to_string(grid.nodes) +
                                " must be >= 3");
  if (guess_scales.empty()) throw std::invalid_argument(where + "guess_scales must not be empty");

  const Setup s{z0, zdot0, accel_bound_follower, &leader_input, grid};
  // A start that stalls (barrier parameter at its floor while the switch crawls node by node)
  // rarely recovers; capping its iterations hands over to the next guess.
  solvers::SolverOptions capped = options;
  capped.max_iterations = std::min(options.max_iterations, kMaxIterationsPerStart);
  const auto solver = solvers::make_solver(solver_name, capped);
  // A capture time of the right order that knows nothing of the answer: cancel the velocity
  // and cover the distance with the bound left after the largest leader input.
  double max_leader = 0;
  for (const double c : leader_input.values) max_leader = std::max(max_leader, std::abs(c));
  const double a = accel_bound_follower - max_leader > 0.1 * accel_bound_follower
                       ? accel_bound_follower - max_leader
                       : accel_bound_follower;
  const double base = std::abs(zdot0) / a + 2.0 * std::sqrt(std::abs(z0) / a) + 0.1;

  FollowerMinTime out;
  for (int end = 0; end < s.phase_count(); ++end) {
    const bool last = end + 1 == s.phase_count();
    // A feasible point captured by the end of this phase (every duration fixed: linear
    // constraints only). The last phase has no end: its length is doubled from the estimate
    // until capture is feasible.
    const double end_max = last ? 100.0 * std::max(base, s.start(end)) + 10.0 : s.length(end);
    const double end_base = last ? std::max(base - s.start(end), 0.1 * base) : s.length(end);
    solvers::Result feasible;
    std::unique_ptr<solvers::Problem> fixed;
    for (double length = end_base; length <= end_max; length *= 2) {
      fixed = std::make_unique<solvers::Problem>(build(s, end, length, length));
      set_cubic_guess(*fixed, s, end, length);
      feasible = solver->solve(*fixed);
      if (feasible.status != solvers::Status::infeasible || !last) break;
    }
    if (!feasible.success()) {
      // Only a verdict of infeasibility moves on to the next phase; any other failure of the
      // feasibility solve leaves the answer unknown and is reported.
      out.result = feasible;
      if (!last && feasible.status == solvers::Status::infeasible) continue;
      return out;
    }
    solvers::Problem problem = build(s, end, kDurationMin, end_max);
    // First from the feasible point; the cubic guesses are fallbacks only (see the header).
    FollowerMinTime best;
    int successes = 0, tried = 0;
    for (int i = -1; i < static_cast<int>(guess_scales.size()) && successes == 0; ++i) {
      if (i < 0) {
        set_guess_from(problem, *fixed, feasible.x);
      } else {
        set_cubic_guess(problem, s, end,
                        std::clamp(guess_scales[i] * end_base, 10 * kDurationMin, end_max));
      }
      FollowerMinTime run;
      run.result = solver->solve(problem);
      ++tried;
      const bool ok = run.result.success() && run.result.x.size() == problem.num_variables();
      if (ok) fill_solution(run, problem, s, end);
      successes += ok;
      if (i < 0 || ok) best = std::move(run);
    }
    best.starts = tried;
    best.successful_starts = successes;
    // Capture by the end of this phase is feasible, so the minimum lies in it (header): a
    // later phase would only give an upper bound. A failure here is reported as such.
    best.end_phase = successes > 0 ? end : -1;
    best.phases = successes > 0 ? end + 1 : 0;
    return best;
  }
  return out;
}

}  // namespace mast::problems
