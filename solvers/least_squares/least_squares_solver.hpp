#pragma once
// Solves a LeastSquaresProblem with one of three kinds of back-end, all returning one result:
//   "ceres" (= "ceres-lm")  Ceres Solver's Levenberg-Marquardt trust region, dense QR, bounds by
//                           projection; the default for identification
//   "ceres-dogleg"          Ceres's Powell dogleg trust region
//   "ipopt"                 Gauss-Newton steps through the NLP interface (Ipopt with the
//                           J^T J Hessian model)
//   "nlopt-..."             any NLopt method of solvers::solver_names(), on (1/2) sum rho(r^2)
// Ceres problems are independent objects with no global state, so Ceres fits run concurrently
// in threads; Ipopt solves take turns behind the NLP layer's lock (Debian's sequential MUMPS
// keeps global state).
#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

#include "mast/solvers/least_squares/least_squares_problem.hpp"
#include "mast/solvers/nlp/result.hpp"
#include "mast/solvers/nlp/solver.hpp"

namespace mast::solvers {

struct LeastSquaresOptions {
  std::string solver = "ceres";
  double function_tolerance = 1e-10;   ///< relative decrease of the cost (Ceres)
  double gradient_tolerance = 1e-12;   ///< max |projected gradient| in scaled variables (Ceres)
  double parameter_tolerance = 1e-10;  ///< relative step in scaled variables (Ceres)
  int max_iterations = 200;            ///< Ceres iterations; Ipopt max_iter
  double max_time_s = kInf;            ///< wall-clock limit, every back-end
  /// Options of the Ipopt and NLopt back-ends (tolerance, evaluations, seed, ...); their
  /// max_iterations and max_time_s are replaced by the two above.
  SolverOptions nlp;
};

struct LeastSquaresResult {
  Status status = Status::failed;
  int solver_code = 0;           ///< the back-end's own code (Ceres TerminationType, Ipopt, NLopt)
  std::string solver_message;    ///< the back-end's own words
  std::string message;           ///< the interface's explanation, empty if nothing to add
  std::string solver;            ///< the name asked for, e.g. "ceres"
  Eigen::VectorXd x;             ///< final parameters, unscaled (empty if the solve never started)
  double cost = 0.0;             ///< (1/2) sum rho(r^2) at x, re-evaluated by the interface
  int iterations = 0;
  int residual_evaluations = 0;  ///< evaluations of the residuals (with or without Jacobian)
  int jacobian_evaluations = 0;  ///< evaluations that computed the Jacobian
  double wall_time_s = 0.0;

  bool success() const { return status == Status::solved || status == Status::acceptable; }
};

/// Names accepted by solve_least_squares: "ceres", "ceres-lm", "ceres-dogleg", then every
/// solvers::solver_names() entry.
std::vector<std::string> least_squares_solver_names();
/// Throws std::invalid_argument listing the known names for an unknown solver name.
void check_least_squares_solver(std::string_view name);

/// Never throws for a bad problem or a failing back-end: the status says what happened
/// (invalid_problem with the validation message for a bad problem). Throws
/// std::invalid_argument only for an unknown solver name.
LeastSquaresResult solve_least_squares(const LeastSquaresProblem& problem,
                                       const LeastSquaresOptions& options = {});

}  // namespace mast::solvers
