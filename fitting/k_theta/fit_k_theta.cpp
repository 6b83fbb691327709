#include "mast/fitting/k_theta/fit_k_theta.hpp"

#include <algorithm>
#include <cmath>
#include <unsupported/Eigen/AutoDiff>

#include <Eigen/Cholesky>
#include <Eigen/LU>

namespace mast::fitting {

KThetaEstimate fit_k_theta(const problems::KThetaAxisData& data, const std::string& solver,
                           const solvers::SolverOptions& options) {
  const problems::KThetaProblem nlp_problem = problems::k_theta_problem(data);
  const solvers::Problem& problem = nlp_problem.problem;
  KThetaEstimate e;
  e.rows = static_cast<int>(data.t.size());
  solvers::SolverOptions opts = options;
  e.solve = solvers::make_solver(solver, opts)->solve(problem);
  e.parameters = nlp_problem.parameters(
      e.solve.x.size() == problems::kKThetaParameters ? e.solve.x : problem.initial_point());
  e.k_theta = e.parameters(problems::k_theta);
  e.lag = e.parameters(problems::lag);
  const Eigen::VectorXd r = problems::k_theta_residuals<double>(data, e.parameters);
  e.rmse = std::sqrt(r.squaredNorm() / r.size());
  e.stderrs = Eigen::VectorXd::Zero(problems::kKThetaParameters);
  e.correlation = Eigen::MatrixXd::Identity(problems::kKThetaParameters, problems::kKThetaParameters);
  if (!e.solve.success()) return e;
  // Exact Jacobian of the residuals by forward-mode automatic differentiation.
  const Eigen::MatrixXd J = problems::k_theta_jacobian(data, e.parameters);
  const double dof = static_cast<double>(r.size() - problems::kKThetaParameters);
  const double s2 = r.squaredNorm() / dof;
  // Inverted with the columns equilibrated (they differ by orders of magnitude).
  Eigen::VectorXd d(problems::kKThetaParameters);
  for (int j = 0; j < problems::kKThetaParameters; ++j) d(j) = 1 / std::max(1e-300, J.col(j).norm());
  const Eigen::MatrixXd Jd = J * d.asDiagonal();
  const Eigen::MatrixXd cov = s2 * d.asDiagonal() * (Jd.transpose() * Jd).inverse() * d.asDiagonal();
  e.stderrs = cov.diagonal().cwiseSqrt();
  for (int a = 0; a < problems::kKThetaParameters; ++a)
    for (int b = 0; b < problems::kKThetaParameters; ++b)
      e.correlation(a, b) = cov(a, b) / (e.stderrs(a) * e.stderrs(b));
  e.k_theta_stderr = e.stderrs(problems::k_theta);
  e.lag_stderr = e.stderrs(problems::lag);
  return e;
}

}  // namespace mast::fitting
