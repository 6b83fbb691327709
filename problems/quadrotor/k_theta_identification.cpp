#include "mast/problems/quadrotor/k_theta_identification.hpp"

#include <algorithm>
#include <Eigen/QR>
#include <limits>
#include <cmath>
#include <memory>
#include <mutex>
#include <stdexcept>

#include "mast/solvers/nlp/autodiff.hpp"
#include <unsupported/Eigen/AutoDiff>

namespace mast::problems {
namespace {

using FixedAD = Eigen::AutoDiffScalar<Eigen::Matrix<double, kKThetaParameters, 1>>;
using SecondAD = Eigen::AutoDiffScalar<Eigen::Matrix<FixedAD, kKThetaParameters, 1>>;

// The exact Hessian of (1/2) |r(p)|^2 by forward over forward automatic differentiation.
Eigen::MatrixXd exact_hessian(const KThetaAxisData& data, const Eigen::VectorXd& p) {
  constexpr int n = kKThetaParameters;
  Eigen::Matrix<SecondAD, Eigen::Dynamic, 1> q(n);
  for (int j = 0; j < n; ++j) {
    const FixedAD inner(p(j), n, j);
    Eigen::Matrix<FixedAD, n, 1> outer;
    for (int k = 0; k < n; ++k) outer(k) = FixedAD(k == j ? 1.0 : 0.0, Eigen::Matrix<double, n, 1>::Zero());
    q(j) = SecondAD(inner, outer);
  }
  const auto r = k_theta_residuals<SecondAD>(data, q);
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index i = 0; i < r.size(); ++i) {
    // d2(r^2/2) = dr dr^T + r d2r.
    const double ri = r(i).value().value();
    Eigen::Matrix<double, n, 1> g;
    for (int a = 0; a < n; ++a) g(a) = r(i).derivatives()(a).value();
    h += g * g.transpose();
    for (int a = 0; a < n; ++a) h.row(a) += ri * r(i).derivatives()(a).derivatives().transpose();
  }
  return 0.5 * (h + h.transpose());
}

// 1/2 |r|^2 over the scaled parameters, with the gradient J^T r from one forward-mode pass
// (derivative vectors of fixed size, on the stack) and the exact Hessian (forward over
// forward): Ipopt then takes Newton steps instead of building a limited-memory approximation.
class SquaredError final : public solvers::CostTerm {
 public:
  SquaredError(std::shared_ptr<const KThetaAxisData> data, Eigen::VectorXd scale)
      : solvers::CostTerm("squared_position_error", {"scaled_parameters"}), data_(std::move(data)),
        scale_(std::move(scale)) {}

  int expected_size(int) const override { return kKThetaParameters; }

  double evaluate(solvers::Blocks x) const override {
    const Eigen::VectorXd p = scale_.cwiseProduct(x[0]);
    return 0.5 * k_theta_residuals<double>(*data_, p).squaredNorm();
  }

  void gradient(solvers::Blocks x, int, Eigen::Ref<Eigen::VectorXd> grad) const override {
    std::lock_guard<std::mutex> lock(mutex_);
    update(x);
    grad = scale_.cwiseProduct(J_.transpose() * r_);
  }

  bool has_hessian() const override { return true; }
  void hessian(solvers::Blocks x, Eigen::Ref<Eigen::MatrixXd> h) const override {
    std::lock_guard<std::mutex> lock(mutex_);
    update(x);
    h = scale_.asDiagonal() * exact_hessian(*data_, scale_.cwiseProduct(x[0])) * scale_.asDiagonal();
  }

 private:
  void update(solvers::Blocks x) const {
    const Eigen::VectorXd p = scale_.cwiseProduct(x[0]);
    if (has_cache_ && p == p_) return;
    J_ = k_theta_jacobian(*data_, p, &r_);
    p_ = p;
    has_cache_ = true;
  }

  mutable std::mutex mutex_;
  mutable bool has_cache_ = false;
  mutable Eigen::VectorXd p_, r_;
  mutable Eigen::MatrixXd J_;
  std::shared_ptr<const KThetaAxisData> data_;
  Eigen::VectorXd scale_;
};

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
  const Eigen::VectorXd start = guess.cwiseMax(lo).cwiseMin(hi);
  // Scale each parameter by the norm of its residual-Jacobian column at the start, so that the
  // quasi-Newton method sees a problem of unit sensitivities (the raw columns differ by orders
  // of magnitude: a metre of x0 against a radian of theta0).
  const Eigen::MatrixXd J = k_theta_jacobian(data, start);
  KThetaProblem out;
  out.scale = Eigen::VectorXd::Ones(kKThetaParameters);
  for (int j = 0; j < kKThetaParameters; ++j) {
    const double norm2 = J.col(j).squaredNorm();
    if (norm2 > 0 && std::isfinite(norm2)) out.scale(j) = 1 / std::sqrt(norm2);
  }
  const Eigen::VectorXd inv = out.scale.cwiseInverse();
  out.problem.add_variables({"scaled_parameters", lo.cwiseProduct(inv), hi.cwiseProduct(inv),
                             start.cwiseProduct(inv)});
  out.problem.add_cost(std::make_unique<SquaredError>(std::make_shared<const KThetaAxisData>(data), out.scale));
  return out;
}

}  // namespace mast::problems
