#pragma once
// Solves an LmiProblem with CSDP (Borchers' primal-dual interior-point SDP code). CSDP's headers
// stay in lmi_solve.cpp; nothing is printed and no parameter file is read.
#include <Eigen/Core>
#include <string>

#include "mast/solvers/nlp/result.hpp"
#include "mast/solvers/sdp/lmi_problem.hpp"

namespace mast::solvers {

/// CSDP's return code in the status convention of every mast solver (solvers/nlp/result.hpp):
///   0 solved; 3 acceptable (solved, not to full accuracy); 2 ("dual infeasible") infeasible:
///   no y satisfies the LMIs; 1 ("primal infeasible") diverging: c'y is unbounded below;
///   4 max_iterations; 5-9 (stuck at the edge of feasibility, lack of progress, singular X, Z
///   or Schur complement, NaN or Inf) numerical_error; 10 (a signal) interrupted.
Status lmi_status(int csdp_code);

struct LmiOptions {
  int max_iterations = 100;
  double feasibility_tolerance = 1e-8;  // CSDP axtol and atytol (relative)
  double gap_tolerance = 1e-8;          // CSDP objtol (relative duality gap)
  // CSDP's perturbobj (its default on) shifts C by about 1e-6 ||C|| / sqrt(n) during the
  // iterations, which caps the accuracy of the optimum near 1e-6 relative; off by default here.
  bool perturb_objective = false;
};

/// The result of an LMI solve, named as the NLP result is: status, solver_code and
/// solver_message, iterations, wall_time_s.
struct LmiResult {
  Status status = Status::failed;
  int solver_code = -1;        // CSDP's own return code
  std::string solver_message;  // what CSDP's code means
  Eigen::VectorXd y;           // the LMI variables (CSDP's dual y)
  double objective = 0;        // c'y
  double lower_bound = 0;      // CSDP's primal objective: a lower bound on min c'y at optimality
  double min_eigenvalue = 0;   // min over blocks of lambda_min(F_b(y)), measured by mast
  int iterations = 0;          // interior-point iterations
  double wall_time_s = 0;

  /// solved or acceptable: y is a usable (near-)optimal point.
  bool success() const { return status == Status::solved || status == Status::acceptable; }
};

/// Throws std::invalid_argument for an ill-posed problem (see LmiProblem::require_well_posed).
/// Call from one thread at a time: CSDP keeps global timing counters.
LmiResult solve_lmi(const LmiProblem& problem, const LmiOptions& options = {});

/// The value of a symmetric variable in a result, as a dense matrix.
inline Eigen::MatrixXd symmetric_value(const LmiProblem& problem, SymmetricVariable p, const LmiResult& r) {
  return problem.value(p, r.y);
}

}  // namespace mast::solvers
