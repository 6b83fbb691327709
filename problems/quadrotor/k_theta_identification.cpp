#include "mast/problems/quadrotor/k_theta_identification.hpp"

#include <algorithm>
#include <Eigen/QR>
#include <limits>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "mast/solvers/least_squares/residual_blocks.hpp"
#include <unsupported/Eigen/AutoDiff>

namespace mast::problems {
namespace {

using FixedAD = Eigen::AutoDiffScalar<Eigen::Matrix<double, kKThetaParameters, 1>>;
}  // namespace

Eigen::MatrixXd k_theta_jacobian(const KThetaAxisData& data, const Eigen::VectorXd& p,
                                 Eigen::VectorXd* residuals) {
  if (p.size() != kKThetaParameters)
    throw std::invalid_argument("k_theta_jacobian: " + std::to_string(p.size()) + " parameters, expected " +
                                std::to_string(kKThetaParameters));
  Eigen::Matrix<FixedAD, Eigen::Dynamic, 1> q(kKThetaParameters);
  for (int j = 0; j < kKThetaParameters; ++j) q(j) = FixedAD(p(j), kKThetaParameters, j);
  const auto r = k_theta_residuals<FixedAD>(data, q);
  Eigen::MatrixXd J(r.size(), kKThetaParameters);
  if (residuals) residuals->resize(r.size());
  for (Eigen::Index i = 0; i < r.size(); ++i) {
    J.row(i) = r(i).derivatives().transpose();
    if (residuals) (*residuals)(i) = r(i).value();
  }
  return J;
}

int KThetaAxisData::measured_rows() const {
  int m = 0;
  for (double x : position) m += std::isnan(x) ? 0 : 1;
  return m;
}

void validate(const KThetaAxisData& d, const std::string& what) {
  const std::size_t n = d.t.size();
  if (d.position.size() != n || d.command.size() != n)
    throw std::invalid_argument(what + ": t, position and command have " + std::to_string(n) + ", " +
                                std::to_string(d.position.size()) + " and " +
                                std::to_string(d.command.size()) + " values");
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(d.t[i]) || !std::isfinite(d.command[i]) || std::isinf(d.position[i]))
      throw std::invalid_argument(what + ": row " + std::to_string(i) + " has a non-finite value");
    if (i > 0 && !(d.t[i] > d.t[i - 1]))
      throw std::invalid_argument(what + ": time does not increase at row " + std::to_string(i) +
                                  " (" + std::to_string(d.t[i - 1]) + " s then " +
                                  std::to_string(d.t[i]) + " s)");
  }
  if (d.measured_rows() < kKThetaParameters + 1)
    throw std::invalid_argument(what + ": " + std::to_string(d.measured_rows()) +
                                " rows with a position; identifying " +
                                std::to_string(kKThetaParameters) + " parameters needs at least " +
                                std::to_string(kKThetaParameters + 1));
}

Eigen::VectorXd k_theta_initial_guess(const KThetaAxisData& data, const KThetaBounds& b) {
  validate(data);
  // For a fixed lag the model is linear in (x0, v0, k):
  //   x(t) = x0 + v0 (t - t_0) + k A(t; tau),
  // with A the unit-gain response to the commands (from theta(t_0) = theta_cmd(t_0)). Solve
  // that least-squares problem on a log grid of lags and keep the best (variable projection);
  // the NLP then refines all four together.
  const int m = data.measured_rows();
  Eigen::VectorXd y(m), best(kKThetaParameters);
  Eigen::Index row = 0;
  for (double x : data.position)
    if (!std::isnan(x)) y(row++) = x;
  double best_ssr = std::numeric_limits<double>::infinity();
  KThetaAxisData zero = data;
  for (std::size_t i = 0; i < zero.position.size(); ++i)
    zero.position[i] = std::isnan(data.position[i]) ? std::nan("") : 0.0;
  Eigen::MatrixXd X(m, 3);
  X.col(0).setOnes();
  row = 0;
  for (std::size_t i = 0; i < data.t.size(); ++i)
    if (!std::isnan(data.position[i])) X(row++, 1) = data.t[i] - data.t[0];
  const int grid = 41;
  for (int g = 0; g < grid; ++g) {
    const double tau = b.lag_min * std::pow(b.lag_max / b.lag_min, g / (grid - 1.0));
    Eigen::VectorXd pa(kKThetaParameters);
    pa << 1, tau, 0, 0;
    X.col(2) = k_theta_residuals<double>(zero, pa);
    const Eigen::VectorXd c = X.colPivHouseholderQr().solve(y);
    const double ssr = (X * c - y).squaredNorm();
    if (ssr < best_ssr && c(2) > 0) {
      best_ssr = ssr;
      best << c(2), tau, c(0), c(1);
    }
  }
  if (!std::isfinite(best_ssr)) best << 1.0, 0.05, y(0), 0.0;
  return best;
}

KThetaProblem k_theta_problem(const KThetaAxisData& data, const KThetaBounds& b) {
  validate(data);
  const Eigen::VectorXd guess = k_theta_initial_guess(data, b);
  Eigen::VectorXd lo(kKThetaParameters), hi(kKThetaParameters);
  lo << b.k_theta_min, b.lag_min, -solvers::kInf, -solvers::kInf;
  hi << b.k_theta_max, b.lag_max, solvers::kInf, solvers::kInf;
  KThetaProblem out;
  // Scaled by the layer with the residual-Jacobian column norms at the start (the raw columns
  // differ by orders of magnitude: a metre of x0 against a radian of theta0).
  out.problem.add_parameters({KThetaProblem::kBlock, guess.cwiseMax(lo).cwiseMin(hi), lo, hi, {},
                              {"k_theta", "lag", "initial_position", "initial_velocity"}});
  auto shared = std::make_shared<const KThetaAxisData>(data);
  // One forward-mode pass (fixed-size derivative vectors, on the stack) gives both.
  out.problem.add_residuals(solvers::function_residuals(
      "position_errors", {KThetaProblem::kBlock}, data.measured_rows(),
      [shared](solvers::Blocks x, Eigen::Ref<Eigen::VectorXd> r, std::vector<Eigen::MatrixXd>* jac) {
        const Eigen::VectorXd p = x[0];
        if (jac == nullptr) {
          r = k_theta_residuals<double>(*shared, p);
          return;
        }
        Eigen::VectorXd res;
        (*jac)[0] = k_theta_jacobian(*shared, p, &res);
        r = res;
      }));
  return out;
}

}  // namespace mast::problems
