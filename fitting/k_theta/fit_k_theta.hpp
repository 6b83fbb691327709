#pragma once
// Fits k_theta (and the attitude lag, initial position and velocity) to one axis of a
// flight log with the NLP of problems/quadrotor/k_theta_identification.hpp, then reports the
// estimate with Gauss-Newton standard errors: with J the exact residual Jacobian at the optimum
// (forward-mode automatic differentiation) and s^2 = sum r^2 / (n - 4), Cov = s^2 (J^T J)^{-1}. They assume a true
// model and independent, equal-variance position errors; model error (e.g. large-angle flight,
// docs/quadrotor.md) or correlated errors (e.g. GPS drift) make them optimistic.
#include <Eigen/Core>
#include <string>

#include "mast/problems/quadrotor/k_theta_identification.hpp"
#include "mast/solvers/nlp/result.hpp"
#include "mast/solvers/nlp/solver.hpp"

namespace mast::fitting {

struct KThetaEstimate {
  double k_theta = 0, k_theta_stderr = 0;  // m/s^2 per rad
  double lag = 0, lag_stderr = 0;          // s, tau of the first-order attitude response
  double rmse = 0;                         // m, root-mean-square position residual
  int rows = 0;
  Eigen::VectorXd parameters, stderrs;     // all four, in KThetaParameter order
  Eigen::MatrixXd correlation;             // 4 x 4
  solvers::Result solve;
  bool success() const { return solve.success(); }
};

/// Throws std::invalid_argument for bad data (see problems::validate); a failed solve is
/// reported in .solve (status and message), with the standard errors left at 0.
KThetaEstimate fit_k_theta(const problems::KThetaAxisData& data, const std::string& solver = "ipopt",
                           const solvers::SolverOptions& options = {});

}  // namespace mast::fitting
