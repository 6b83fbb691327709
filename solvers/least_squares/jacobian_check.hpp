#pragma once
// Compares the Jacobian of every residual block with central finite differences, entry by
// entry (the NLP checker of solvers/nlp/derivative_check.hpp sees only the gradient of the sum
// of squares, in which a wrong entry can hide behind a small residual).
#include <Eigen/Core>

#include "mast/solvers/least_squares/least_squares_problem.hpp"
#include "mast/solvers/nlp/derivative_check.hpp"

namespace mast::solvers {

/// Mismatches name the residual block (function), the parameter block, the residual row within
/// the block and the entry within the parameter block. Fixed entries are checked too. Throws
/// std::invalid_argument if the problem does not validate or x has the wrong size.
DerivativeReport check_jacobians(const LeastSquaresProblem& problem, const Eigen::VectorXd& x,
                                 const DerivativeCheckOptions& options = {});

}  // namespace mast::solvers
