// GCC 12 -O3 reports a false "iteration 2^63 invokes undefined behavior" inside Eigen's
// assignment loop when it instantiates interval_defects<..., double> in this unit (the loop
// runs over a fixed-size vector); nothing here indexes out of range.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Waggressive-loop-optimizations"
#endif

#include "mast/problems/consensus_tracking/euclidean_min_max.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "mast/dynamics/double_integrator.hpp"
#include "mast/problems/time_optimal/collocation_layout.hpp"
#include "mast/problems/time_optimal/min_time_problem.hpp"
#include "mast/solvers/closed_form/min_max_pursuit.hpp"
#include "mast/solvers/closed_form/time_optimal_transfer.hpp"
#include "mast/common/text.hpp"

namespace mast::problems {

namespace {

using Model = dynamics::DoubleIntegrator2D;

[[noreturn]] void fail(const std::string& what) {
  throw std::invalid_argument("euclidean min-max: " + what);
}

void validate_states(const Eigen::Vector2d& z0, const Eigen::Vector2d& zdot0) {
  if (!z0.allFinite()) fail("z0 = (" + common::shortest(z0.x()) + ", " + common::shortest(z0.y()) + ") m must be finite");
  if (!zdot0.allFinite())
    fail("zdot0 = (" + common::shortest(zdot0.x()) + ", " + common::shortest(zdot0.y()) + ") m/s must be finite");
}

void validate_leader(double beta0) {
  if (!std::isfinite(beta0) || beta0 < 0)
    fail("leader acceleration bound beta_0 = " + common::shortest(beta0) +
         " m/s^2 is invalid; it must be finite and >= 0");
}

/// Half-width of W's bounding box, m/s^2: the extreme of w_x is where the farther corners'
/// discs meet the axis, (w_x + beta_0)^2 + beta_0^2 = beta^2.
double residual_half_width(double beta, double beta0, FollowerInputSet set) {
  return set == FollowerInputSet::box ? beta - beta0
                                      : std::sqrt(beta * beta - beta0 * beta0) - beta0;
}

/// Radius of a disc about the origin inside W, m/s^2: guesses are pulled into it.
double residual_inner_radius(double beta, double beta0, FollowerInputSet set) {
  return set == FollowerInputSet::box ? beta - beta0 : beta - std::sqrt(2.0) * beta0;
}

/// A feasible point for the Disc set from the closed form: each axis runs its own bang-bang
/// transfer with bound beta/sqrt(2) - beta_0 (that box lies in W) and rests at the origin once
/// it arrives; the duration is the slower axis's T_box(beta/sqrt(2)).
void set_inner_box_guess(solvers::Problem& problem, const Eigen::Vector2d& z0,
                         const Eigen::Vector2d& zdot0, double a, const CollocationGrid& grid) {
  solvers::TransferProfile axis[2];
  double T = 0;
  for (int i = 0; i < 2; ++i) {
    axis[i] = solvers::time_optimal_transfer(z0[i], zdot0[i], 0, 0, a);
    T = std::max(T, axis[i].duration);
  }
  const int points = grid.points();
  CollocationTrajectory guess;
  guess.duration = std::max(T, 1e-3);
  guess.states.resize(points, 4);
  guess.inputs.resize(points, 2);
  for (int p = 0; p < points; ++p) {
    const double t = grid.fraction(p) * T;
    for (int i = 0; i < 2; ++i) {
      const solvers::TransferProfile& f = axis[i];
      const double u1 = f.first_input(a), t1 = std::min(t, f.first_arc);
      dynamics::AxisMotion<double> m = dynamics::exact_step(z0[i], zdot0[i], u1, t1);
      double u = u1;
      if (t > f.first_arc) {
        m = dynamics::exact_step(m.position, m.velocity, -u1, std::min(t, f.duration) - f.first_arc);
        u = t < f.duration ? -u1 : 0.0;
      }
      guess.states(p, i) = m.position;
      guess.states(p, 2 + i) = m.velocity;
      guess.inputs(p, i) = u;
    }
  }
  set_initial_trajectory(problem, guess);
}

}  // namespace

double per_axis_min_max_time(const Eigen::Vector2d& z0, const Eigen::Vector2d& zdot0, double beta,
                             double beta0) {
  validate_states(z0, zdot0);
  validate_leader(beta0);
  if (!std::isfinite(beta) || !(beta > beta0))
    fail("per-axis follower bound beta = " + common::shortest(beta) +
         " m/s^2 must be finite and > beta_0 = " + common::shortest(beta0) + " m/s^2");
  double t = 0;
  for (int axis = 0; axis < 2; ++axis) {
    // worst_case_capture needs a moving parent; a resting one leaves the plain transfer.
    const double ta =
        beta0 > 0 ? solvers::worst_case_capture({1, 0, beta, beta0}, z0[axis], zdot0[axis]).duration
                  : solvers::time_optimal_transfer(z0[axis], zdot0[axis], 0, 0, beta).duration;
    t = std::max(t, ta);
  }
  return t;
}

DiscDifferenceConstraint::DiscDifferenceConstraint(std::string inputs, int points, double beta,
                                                   double beta0)
    : solvers::ConstraintBlock("residual_in_difference", {std::move(inputs)},
                           Eigen::VectorXd::Constant(4 * points, -solvers::kInf),
                           Eigen::VectorXd::Constant(4 * points, beta * beta)),
      points_(points) {
  corners_ << beta0, beta0, -beta0, -beta0,  //
      beta0, -beta0, beta0, -beta0;
}

void DiscDifferenceConstraint::evaluate(solvers::Blocks x, Eigen::Ref<Eigen::VectorXd> g) const {
  for (int p = 0; p < points_; ++p) {
    const Eigen::Vector2d w = x[0].segment<2>(2 * p);
    for (int j = 0; j < 4; ++j) g(4 * p + j) = (w - corners_.col(j)).squaredNorm();
  }
}

std::vector<solvers::Nonzero> DiscDifferenceConstraint::sparsity(int) const {
  std::vector<solvers::Nonzero> nz;
  nz.reserve(8 * static_cast<std::size_t>(points_));
  for (int p = 0; p < points_; ++p)
    for (int j = 0; j < 4; ++j)
      for (int c = 0; c < 2; ++c) nz.push_back({4 * p + j, 2 * p + c});
  return nz;
}

void DiscDifferenceConstraint::jacobian(solvers::Blocks x, int,
                                        Eigen::Ref<Eigen::VectorXd> values) const {
  Eigen::Index v = 0;
  for (int p = 0; p < points_; ++p)
    for (int j = 0; j < 4; ++j)
      for (int c = 0; c < 2; ++c) values(v++) = 2.0 * (x[0](2 * p + c) - corners_(c, j));
}

void validate_euclidean_min_max(const Eigen::Vector2d& z0, const Eigen::Vector2d& zdot0,
                                double beta, double beta0, FollowerInputSet set,
                                const CollocationGrid& grid) {
  validate_states(z0, zdot0);
  validate_leader(beta0);
  const bool disc = set == FollowerInputSet::disc;
  const double limit = disc ? std::sqrt(2.0) * beta0 : beta0;
  if (!std::isfinite(beta) || !(beta > limit))
    fail("follower acceleration bound beta = " + common::shortest(beta) + " m/s^2 must be finite and > " +
         (disc ? "sqrt(2) beta_0 = " : "beta_0 = ") + common::shortest(limit) + " m/s^2 (beta_0 = " +
         common::shortest(beta0) + " m/s^2): otherwise the residual set W = D(beta) - Q has no interior");
  if (grid.nodes < 3) fail("grid.nodes = " + std::to_string(grid.nodes) + " must be >= 3");
}

solvers::Problem euclidean_min_max_problem(const Eigen::Vector2d& z0, const Eigen::Vector2d& zdot0,
                                       double beta, double beta0, FollowerInputSet set,
                                       const CollocationGrid& grid, double duration_guess) {
  validate_euclidean_min_max(z0, zdot0, beta, beta0, set, grid);
  if (!std::isfinite(duration_guess) || !(duration_guess > 0))
    fail("duration_guess = " + common::shortest(duration_guess) + " s must be finite and > 0");
  const double half = residual_half_width(beta, beta0, set);
  const double inner = residual_inner_radius(beta, beta0, set);
  const double T = duration_guess;
  Eigen::VectorXd x0(4);
  x0 << z0, zdot0;
  const MinTimeSpec spec = box_transfer_spec(x0, Eigen::VectorXd::Zero(4), half, T, grid);
  solvers::Problem problem = min_time_problem<Model>(spec);

  // The cubic through (z0, zdot0) and the origin, per axis; its acceleration scaled into the
  // inner disc so the guess is admissible.
  const int points = grid.points();
  CollocationTrajectory guess = cubic_guess(grid, T, z0, zdot0, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero());
  for (int p = 0; p < points; ++p) {
    Eigen::Vector2d a = guess.inputs.row(p).transpose();
    if (set == FollowerInputSet::box) {
      a = a.cwiseMax(-inner).cwiseMin(inner);
    } else if (a.norm() > inner) {
      a *= inner / a.norm();
    }
    guess.inputs.row(p) = a.transpose();
  }
  set_initial_trajectory(problem, guess);
  if (set == FollowerInputSet::disc) {
    problem.add_constraint(
        std::make_shared<DiscDifferenceConstraint>(CollocationBlocks{}.inputs, points, beta, beta0));
  }
  return problem;
}

EuclideanMinMax euclidean_min_max_time(const Eigen::Vector2d& z0, const Eigen::Vector2d& zdot0,
                                       double beta, double beta0, const CollocationGrid& grid,
                                       FollowerInputSet set, const std::string& solver_name,
                                       const solvers::SolverOptions& options,
                                       const std::vector<double>& guess_scales) {
  validate_euclidean_min_max(z0, zdot0, beta, beta0, set, grid);
  if (guess_scales.empty()) fail("guess_scales must not be empty");
  const auto solver = solvers::make_solver(solver_name, options);
  // A duration of the right order that knows nothing of the answer, with the bound of the
  // disc inside W.
  const double a = residual_inner_radius(beta, beta0, set);
  const double base = zdot0.norm() / a + 2.0 * std::sqrt(z0.norm() / a) + 0.1;
  // For the Disc set, the first start is the feasible inner-box point; then one start per
  // guess scale from the cubic guess. The Box set uses the cubic guesses only (its inner box
  // is W itself, whose closed form is the answer the tests compare with).
  const bool disc = set == FollowerInputSet::disc;
  const double inner_box = beta / std::sqrt(2.0) - beta0;
  const int first = disc && inner_box > 0 ? -1 : 0;
  EuclideanMinMax best;
  int successes = 0;
  for (int k = first; k < static_cast<int>(guess_scales.size()); ++k) {
    const double guess = base * (k < 0 ? 1.0 : guess_scales[k]);
    solvers::Problem problem = euclidean_min_max_problem(z0, zdot0, beta, beta0, set, grid, guess);
    if (k < 0) set_inner_box_guess(problem, z0, zdot0, inner_box, grid);
    EuclideanMinMax run;
    run.result = solver->solve(problem);
    const bool ok = run.result.success() && run.result.x.size() == problem.num_variables();
    if (ok) {
      const CollocationTrajectory solved = read_trajectory(problem, run.result.x, {}, 4, 2);
      run.duration = solved.duration;
      run.z = solved.states.leftCols<2>();
      run.zdot = solved.states.rightCols<2>();
      run.w = solved.inputs;
      run.t.resize(grid.points());
      for (int p = 0; p < grid.points(); ++p) run.t(p) = grid.fraction(p) * run.duration;
    }
    const bool better = ok && (successes == 0 || run.duration < best.duration);
    successes += ok;
    if (k == first || better) best = std::move(run);
  }
  best.starts = static_cast<int>(guess_scales.size()) - first;
  best.successful_starts = successes;
  return best;
}

}  // namespace mast::problems
