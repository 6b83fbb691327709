#include "mast/fitting/k_theta/fit_k_theta.hpp"

#include <cmath>

namespace mast::fitting {

KThetaEstimate fit_k_theta(const problems::KThetaAxisData& data, const std::string& solver,
                           const solvers::LeastSquaresOptions& options) {
  solvers::check_least_squares_solver(solver);
  const problems::KThetaProblem kp = problems::k_theta_problem(data);
  KThetaEstimate e;
  e.rows = static_cast<int>(data.t.size());
  solvers::LeastSquaresOptions opts = options;
  opts.solver = solver;
  e.solve = solvers::solve_least_squares(kp.problem, opts);
  e.parameters = e.solve.x.size() == problems::kKThetaParameters ? e.solve.x : kp.problem.initial_point();
  e.k_theta = e.parameters(problems::k_theta);
  e.lag = e.parameters(problems::lag);
  const Eigen::VectorXd r = problems::k_theta_residuals<double>(data, e.parameters);
  e.rmse = std::sqrt(r.squaredNorm() / static_cast<double>(r.size()));
  e.stderrs = Eigen::VectorXd::Zero(problems::kKThetaParameters);
  e.correlation = Eigen::MatrixXd::Identity(problems::kKThetaParameters, problems::kKThetaParameters);
  if (!e.solve.success()) return e;
  // Relative errors mean something for the gain and the lag, not for the initial state.
  e.uncertainty = solvers::gauss_newton_uncertainty(kp.problem, e.parameters, {true, true, false, false});
  e.stderrs = e.uncertainty.stderrs;
  e.correlation = e.uncertainty.correlation;
  e.k_theta_stderr = e.stderrs(problems::k_theta);
  e.lag_stderr = e.stderrs(problems::lag);
  return e;
}

}  // namespace mast::fitting
