#pragma once
// One result type for every back-end. Feasibility (max_violation, worst_constraint) is measured
// by the interface at the returned x, never taken from the solver's own report.
#include <Eigen/Core>
#include <string>
#include <string_view>

namespace mast::solvers {

enum class Status {
  solved,      ///< converged to the requested tolerances at a feasible point
  acceptable,  ///< feasible point without a full convergence certificate: Ipopt's
               ///< "acceptable level", NLopt's round-off stop, or a global method that used
               ///< its whole evaluation/time budget (its normal way to stop)
  infeasible,  ///< the solver reports (local) infeasibility, or it stopped "successfully"
               ///< at a point whose violation exceeds the constraint tolerance
  max_iterations,
  max_evaluations,
  max_time,
  diverging,       ///< iterates or objective unbounded
  numerical_error,  ///< NaN/Inf met, step computation or restoration failed
  invalid_problem,  ///< validation failed or the method cannot take this problem
  interrupted,     ///< stopped on request (user callback, forced stop)
  failed,          ///< anything else, including an exception thrown by a problem callback
};

std::string_view to_string(Status status);

struct Result {
  Status status = Status::failed;
  int solver_code = 0;           ///< the back-end's own return code
  std::string solver_message;    ///< the back-end's own description of that code
  std::string message;           ///< the interface's explanation (validation, capability,
                                 ///< feasibility check, exception text); empty if nothing to add
  std::string solver;            ///< factory name of the back-end, e.g. "ipopt"
  Eigen::VectorXd x;             ///< final point (empty if the solve never started)
  double f = 0.0;                ///< objective at x, re-evaluated by the interface
  double max_violation = 0.0;    ///< largest bound violation of variables and constraints at x
  std::string worst_constraint;  ///< "block[row]" of that violation, empty if none
  int iterations = 0;   ///< solver iterations (NLopt has none: it counts objective evaluations)
  int evaluations = 0;  ///< objective evaluations
  double wall_time_s = 0.0;

  bool success() const { return status == Status::solved || status == Status::acceptable; }
};

}  // namespace mast::solvers
