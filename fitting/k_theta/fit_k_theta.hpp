#pragma once
// Fits k_theta (and the attitude lag, initial position and velocity) to one axis of a flight
// log with the least-squares problem of problems/quadrotor/k_theta_identification.hpp, then
// reports the estimate with the Gauss-Newton uncertainty and flags of
// solvers/least_squares/uncertainty.hpp. The standard errors assume a true model and
// independent, equal-variance position errors; model error (e.g. large-angle flight,
// docs/quadrotor.md) or correlated errors (e.g. GPS drift) make them optimistic.
#include <Eigen/Core>
#include <string>

#include "mast/problems/quadrotor/k_theta_identification.hpp"
#include "mast/solvers/least_squares/least_squares_solver.hpp"
#include "mast/solvers/least_squares/uncertainty.hpp"

namespace mast::fitting {

struct KThetaEstimate {
  double k_theta = 0, k_theta_stderr = 0;  // m/s^2 per rad
  double lag = 0, lag_stderr = 0;          // s, tau of the first-order attitude response
  double rmse = 0;                         // m, root-mean-square position residual
  int rows = 0;
  Eigen::VectorXd parameters, stderrs;     // all four, in KThetaParameter order
  Eigen::MatrixXd correlation;             // 4 x 4
  solvers::Uncertainty uncertainty;        // with the flag of every parameter
  solvers::LeastSquaresResult solve;
  bool success() const { return solve.success(); }
};

/// Throws std::invalid_argument for bad data (see problems::validate) or an unknown solver
/// name (solvers::least_squares_solver_names()); a failed solve is reported in .solve (status
/// and message), with the standard errors left at 0.
KThetaEstimate fit_k_theta(const problems::KThetaAxisData& data, const std::string& solver = "ceres",
                           const solvers::LeastSquaresOptions& options = {});

}  // namespace mast::fitting
