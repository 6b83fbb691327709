#include "problems/quadrotor/k_theta_identification.hpp"

#include <algorithm>
#include <Eigen/QR>
#include <limits>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "solvers/nlp/autodiff.hpp"
#include <unsupported/Eigen/AutoDiff>

namespace mast::problems {
namespace {

struct SquaredError {
  std::shared_ptr<const KThetaAxisData> data;  // the problem owns a copy of the log
  Eigen::VectorXd scale;                       // parameters = scale .* variables
  template <class T>
  T operator()(const std::vector<nlp::Vec<T>>& x) const {
    nlp::Vec<T> p(x[0].size());
    for (Eigen::Index j = 0; j < p.size(); ++j) p(j) = scale(j) * x[0](j);
    const auto r = k_theta_residuals<T>(*data, p);
    return 0.5 * r.squaredNorm();
  }
};

}  // namespace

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
  if (d.measured_rows() < 6)
    throw std::invalid_argument(what + ": " + std::to_string(d.measured_rows()) +
                                " rows with a position; identifying 5 parameters needs at least 6");
}

Eigen::VectorXd k_theta_initial_guess(const KThetaAxisData& data, const KThetaBounds& b) {
  validate(data);
  // For a fixed lag the model is linear in (x0, v0, k, k theta0):
  //   x(t) = x0 + v0 (t - t_0) + k A(t; tau) + k theta0 B(t; tau),
  // with A the unit-gain response to the commands from theta(t_0) = 0 and B the response to
  // theta(t_0) = 1 without commands. Solve that least-squares problem on a log grid of lags
  // and keep the best (variable projection); the NLP then refines all five together.
  const int m = data.measured_rows();
  Eigen::VectorXd y(m), best(kKThetaParameters);
  Eigen::Index row = 0;
  for (double x : data.position)
    if (!std::isnan(x)) y(row++) = x;
  double best_ssr = std::numeric_limits<double>::infinity();
  KThetaAxisData zero = data;
  std::fill(zero.position.begin(), zero.position.end(), 0.0);
  for (std::size_t i = 0; i < zero.position.size(); ++i)
    if (std::isnan(data.position[i])) zero.position[i] = std::nan("");
  KThetaAxisData still = zero;
  std::fill(still.command.begin(), still.command.end(), 0.0);
  const int grid = 41;
  for (int g = 0; g < grid; ++g) {
    const double tau = b.lag_min * std::pow(b.lag_max / b.lag_min, g / (grid - 1.0));
    Eigen::VectorXd pa(kKThetaParameters), pb(kKThetaParameters);
    pa << 1, tau, 0, 0, 0;
    pb << 1, tau, 0, 0, 1;
    Eigen::MatrixXd X(m, 4);
    X.col(0).setOnes();
    row = 0;
    for (std::size_t i = 0; i < data.t.size(); ++i)
      if (!std::isnan(data.position[i])) X(row++, 1) = data.t[i] - data.t[0];
    X.col(2) = k_theta_residuals<double>(zero, pa);
    X.col(3) = k_theta_residuals<double>(still, pb);
    const Eigen::VectorXd c = X.colPivHouseholderQr().solve(y);
    const double ssr = (X * c - y).squaredNorm();
    if (ssr < best_ssr && c(2) > 0) {
      best_ssr = ssr;
      best << c(2), tau, c(0), c(1), c(3) / c(2);
    }
  }
  if (!std::isfinite(best_ssr)) best << 1.0, 0.05, y(0), 0.0, data.command[0];
  return best;
}

KThetaProblem k_theta_problem(const KThetaAxisData& data, const KThetaBounds& b) {
  validate(data);
  const Eigen::VectorXd guess = k_theta_initial_guess(data, b);
  Eigen::VectorXd lo(kKThetaParameters), hi(kKThetaParameters);
  lo << b.k_theta_min, b.lag_min, -nlp::kInf, -nlp::kInf, -b.angle_max;
  hi << b.k_theta_max, b.lag_max, nlp::kInf, nlp::kInf, b.angle_max;
  const Eigen::VectorXd start = guess.cwiseMax(lo).cwiseMin(hi);
  // Scale each parameter by the norm of its residual-Jacobian column at the start, so that the
  // quasi-Newton method sees a problem of unit sensitivities (the raw columns differ by orders
  // of magnitude: a metre of x0 against a radian of theta0).
  using AD = Eigen::AutoDiffScalar<Eigen::VectorXd>;
  Eigen::Matrix<AD, Eigen::Dynamic, 1> p(kKThetaParameters);
  for (int j = 0; j < kKThetaParameters; ++j) p(j) = AD(start(j), kKThetaParameters, j);
  const auto r = k_theta_residuals<AD>(data, p);
  KThetaProblem out;
  out.scale = Eigen::VectorXd::Ones(kKThetaParameters);
  for (int j = 0; j < kKThetaParameters; ++j) {
    double norm2 = 0;
    for (Eigen::Index i = 0; i < r.size(); ++i) norm2 += r(i).derivatives()(j) * r(i).derivatives()(j);
    if (norm2 > 0 && std::isfinite(norm2)) out.scale(j) = 1 / std::sqrt(norm2);
  }
  const Eigen::VectorXd inv = out.scale.cwiseInverse();
  out.problem.add_variables({"scaled_parameters", lo.cwiseProduct(inv), hi.cwiseProduct(inv),
                             start.cwiseProduct(inv)});
  out.problem.add_cost(nlp::autodiff_cost(
      "squared_position_error", {{"scaled_parameters", kKThetaParameters}},
      SquaredError{std::make_shared<const KThetaAxisData>(data), out.scale}));
  return out;
}

}  // namespace mast::problems
