#pragma once
// The Ceres back-end of solve_least_squares (private to the solvers library: no public header
// includes Ceres, so consumers of mast need neither Ceres nor glog).
#include <Eigen/Core>

#include "mast/solvers/least_squares/least_squares_solver.hpp"

namespace mast::solvers::detail {

/// Levenberg-Marquardt (or Powell's dogleg) in the scaled variables z = x / scale; fills
/// status, solver_code, solver_message, message, iterations and x (unscaled).
LeastSquaresResult ceres_solve(const LeastSquaresProblem& problem, const Eigen::VectorXd& scale,
                               const LeastSquaresOptions& options, bool dogleg);

}  // namespace mast::solvers::detail
