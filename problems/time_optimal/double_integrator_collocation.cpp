#include "mast/problems/time_optimal/double_integrator_collocation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "mast/dynamics/double_integrator.hpp"
#include "mast/problems/time_optimal/collocation_layout.hpp"

namespace mast::problems {

namespace {

/// One local solve from the cubic guess over duration T.
CollocationTransfer solve_from(double x0, double v0, double xf, double vf, double accel_max,
                               const CollocationGrid& grid, double T, const solvers::Solver& solver) {
  using Model = dynamics::DoubleIntegrator1D;
  const MinTimeSpec spec = box_transfer_spec(Eigen::Vector2d(x0, v0), Eigen::Vector2d(xf, vf), accel_max, T, grid);

  solvers::Problem problem = min_time_problem<Model>(spec);
  // A dynamically consistent guess: the cubic through both end states over the guessed
  // duration (its input may exceed the bound; the solver projects it).
  CollocationTrajectory guess = cubic_guess(grid, T, Eigen::VectorXd::Constant(1, x0), Eigen::VectorXd::Constant(1, v0),
                                            Eigen::VectorXd::Constant(1, xf), Eigen::VectorXd::Constant(1, vf));
  guess.inputs = guess.inputs.cwiseMax(-accel_max).cwiseMin(accel_max);
  set_initial_trajectory(problem, guess);
  CollocationTransfer out;
  out.result = solver.solve(problem);
  if (out.result.x.size() != problem.num_variables()) return out;

  const CollocationTrajectory solved = read_trajectory(problem, out.result.x, {}, Model::state_size, Model::input_size);
  out.duration = solved.duration;
  out.x = solved.states.col(0);
  out.v = solved.states.col(1);
  out.u = solved.inputs.col(0);
  const int points = grid.points();
  out.t.resize(points);
  for (int p = 0; p < points; ++p) out.t(p) = grid.fraction(p) * out.duration;
  // The bang-bang input sits on its bounds except near the switch; take the sign of the first
  // point that is clearly off zero, then the first crossing of zero after it.
  const double threshold = 0.5 * accel_max;
  int first = 0;
  while (first < points && std::abs(out.u(first)) < threshold) ++first;
  out.switch_time = out.duration;
  if (first == points) return out;
  out.u_first = out.u(first) > 0 ? 1 : -1;
  for (int p = first + 1; p < points; ++p) {
    if (out.u(p) * out.u_first <= 0) {
      const double u0 = out.u(p - 1), u1 = out.u(p);
      const double s = u0 / (u0 - u1);
      out.switch_time = out.t(p - 1) + s * (out.t(p) - out.t(p - 1));
      break;
    }
  }
  return out;
}

}  // namespace

CollocationTransfer min_time_by_collocation(double x0, double v0, double xf, double vf,
                                            double accel_max, const CollocationGrid& grid,
                                            const std::string& solver_name,
                                            const solvers::SolverOptions& options,
                                            const std::vector<double>& guess_scales) {
  if (!(accel_max > 0) || !std::isfinite(accel_max)) {
    throw std::invalid_argument("accel_max = " + std::to_string(accel_max) +
                                " must be finite and > 0 (m/s^2)");
  }
  if (guess_scales.empty()) throw std::invalid_argument("guess_scales must not be empty");
  const auto solver = solvers::make_solver(solver_name, options);
  // A duration of the right order that knows nothing of the closed form: time to cancel the
  // velocity difference plus time to cover the distance from rest.
  const double base =
      std::abs(v0 - vf) / accel_max + 2.0 * std::sqrt(std::abs(xf - x0) / accel_max) + 0.1;
  // Local solves: when the target moves, the durations that reach it can form disjoint
  // intervals, and a local method started in a gap stops at the start of a later interval.
  // Several starts, keeping the shortest successful one, avoid that.
  CollocationTransfer best;
  int successes = 0;
  for (std::size_t k = 0; k < guess_scales.size(); ++k) {
    CollocationTransfer run = solve_from(x0, v0, xf, vf, accel_max, grid, base * guess_scales[k], *solver);
    const bool ok = run.result.success();
    successes += ok;
    const bool better = ok && (successes == 1 || run.duration < best.duration);
    if (k == 0 || better) best = std::move(run);
  }
  best.starts = static_cast<int>(guess_scales.size());
  best.successful_starts = successes;
  return best;
}

}  // namespace mast::problems
