#include "fitting/k_theta/fit_k_theta.hpp"

#include <cmath>
#include <unsupported/Eigen/AutoDiff>

#include <Eigen/Cholesky>
#include <Eigen/LU>

namespace mast::fitting {

KThetaEstimate fit_k_theta(const problems::KThetaAxisData& data, const std::string& solver,
                           const nlp::SolverOptions& options) {
  const problems::KThetaProblem nlp_problem = problems::k_theta_problem(data);
  const nlp::Problem& problem = nlp_problem.problem;
  KThetaEstimate e;
  e.rows = static_cast<int>(data.t.size());
  nlp::SolverOptions opts = options;
  e.solve = nlp::make_solver(solver, opts)->solve(problem);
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
  using AD = Eigen::AutoDiffScalar<Eigen::VectorXd>;
  Eigen::Matrix<AD, Eigen::Dynamic, 1> p(problems::kKThetaParameters);
  for (int j = 0; j < problems::kKThetaParameters; ++j)
    p(j) = AD(e.parameters(j), problems::kKThetaParameters, j);
  const auto rad = problems::k_theta_residuals<AD>(data, p);
  Eigen::MatrixXd J(rad.size(), problems::kKThetaParameters);
  for (Eigen::Index i = 0; i < rad.size(); ++i) J.row(i) = rad(i).derivatives().transpose();
  const double dof = static_cast<double>(r.size() - problems::kKThetaParameters);
  const double s2 = r.squaredNorm() / dof;
  const Eigen::MatrixXd cov = s2 * (J.transpose() * J).inverse();
  e.stderrs = cov.diagonal().cwiseSqrt();
  for (int a = 0; a < problems::kKThetaParameters; ++a)
    for (int b = 0; b < problems::kKThetaParameters; ++b)
      e.correlation(a, b) = cov(a, b) / (e.stderrs(a) * e.stderrs(b));
  e.k_theta_stderr = e.stderrs(problems::k_theta);
  e.lag_stderr = e.stderrs(problems::lag);
  return e;
}

}  // namespace mast::fitting
