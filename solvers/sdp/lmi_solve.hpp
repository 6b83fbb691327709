#pragma once
// Solves an LmiProblem with CSDP (Borchers' primal-dual interior-point SDP code). CSDP's headers
// stay in lmi_solve.cpp; nothing is printed and no parameter file is read.
#include <Eigen/Core>
#include <string>

#include "mast/solvers/sdp/lmi_problem.hpp"

namespace mast::solvers {

/// What the solve established about the LMI problem min c'y s.t. F(y) ⪰ 0.
enum class LmiStatus {
  optimal,            // CSDP 0: solved to the requested accuracy
  infeasible,         // CSDP 2 ("dual infeasible"): no y satisfies the LMIs (a certificate X exists)
  unbounded,          // CSDP 1 ("primal infeasible"): c'y is unbounded below (or the LMIs are infeasible too)
  reduced_accuracy,   // CSDP 3: solved, but not to full accuracy
  max_iterations,     // CSDP 4
  stuck_primal,       // CSDP 5: stuck at the edge of (CSDP-)primal feasibility
  stuck_dual,         // CSDP 6: stuck at the edge of (CSDP-)dual feasibility, i.e. of the LMIs
  lack_of_progress,   // CSDP 7
  numerical_trouble,  // CSDP 8: X, Z or the Schur complement was singular
  nan_or_inf,         // CSDP 9
  interrupted,        // CSDP 10: a signal stopped it
};
const char* to_string(LmiStatus s);
/// optimal or reduced_accuracy: y is a usable (near-)optimal point.
bool has_solution(LmiStatus s);

struct LmiOptions {
  int max_iterations = 100;
  double feasibility_tolerance = 1e-8;  // CSDP axtol and atytol (relative)
  double gap_tolerance = 1e-8;          // CSDP objtol (relative duality gap)
  // CSDP's perturbobj (its default on) shifts C by about 1e-6 ||C|| / sqrt(n) during the
  // iterations, which caps the accuracy of the optimum near 1e-6 relative; off by default here.
  bool perturb_objective = false;
};

struct LmiResult {
  LmiStatus status = LmiStatus::numerical_trouble;
  int solver_code = -1;        // CSDP's own return code
  std::string message;
  Eigen::VectorXd y;           // the LMI variables (CSDP's dual y)
  double objective = 0;        // c'y
  double lower_bound = 0;      // CSDP's primal objective: a lower bound on min c'y at optimality
  double min_eigenvalue = 0;   // min over blocks of lambda_min(F_b(y)), measured by mast
  int iterations = 0;          // interior-point iterations
  double wall_seconds = 0;
};

/// Throws std::invalid_argument for an ill-posed problem (see LmiProblem::require_well_posed).
/// Call from one thread at a time: CSDP keeps global timing counters.
LmiResult solve_lmi(const LmiProblem& problem, const LmiOptions& options = {});

/// The value of a symmetric variable in a result, as a dense matrix.
inline Eigen::MatrixXd symmetric_value(const LmiProblem& problem, SymmetricVariable p, const LmiResult& r) {
  return problem.value(p, r.y);
}

}  // namespace mast::solvers
