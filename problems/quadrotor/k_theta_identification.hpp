#pragma once
// k_theta identification as an NLP (thesis 3.3.3: "an estimate of k_theta can be obtained by
// applying maximum input and observing the acceleration"; here from any flight log instead).
//
// Model per axis, the double integrator of (3.17) behind a first-order attitude response:
//   theta' = (theta_cmd(t) - theta) / tau,   x'' = k_theta theta,
// with theta_cmd held between log rows (zero-order hold, as an outer loop issues it). Unknowns
// p = (k_theta [m/s^2 per rad], tau [s], x(t_0) [m], v(t_0) [m/s], theta(t_0) [rad]). Each
// interval is integrated exactly (constant command: exponentials and polynomials), templated on
// the scalar, so the residuals r_i = x_model(t_i) - x_measured_i and their exact Jacobian come
// from the same code. The NLP minimises (1/2) sum r_i^2 with Ipopt.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "solvers/nlp/problem.hpp"

namespace mast::problems {

struct KThetaAxisData {
  std::vector<double> t;          // s, strictly increasing
  std::vector<double> position;   // m, measured; NaN where the row has no fix (e.g. GPS rows
                                  // between fixes when commands are logged faster)
  std::vector<double> command;    // rad, the attitude command in force from t_i to t_{i+1}

  int measured_rows() const;
};

/// Throws std::invalid_argument (naming the row) for size mismatches, fewer than 6 measured
/// rows, non-finite times or commands, infinite positions, or time that does not increase.
void validate(const KThetaAxisData& data, const std::string& what = "flight log axis");

enum KThetaParameter { k_theta = 0, lag = 1, initial_position = 2, initial_velocity = 3, initial_angle = 4 };
inline constexpr int kKThetaParameters = 5;

/// Residuals x_model(t_i) - position_i over the measured rows, for parameters p (any scalar).
template <class T>
Eigen::Matrix<T, Eigen::Dynamic, 1> k_theta_residuals(const KThetaAxisData& d,
                                                      const Eigen::Matrix<T, Eigen::Dynamic, 1>& p) {
  using std::exp;
  const std::size_t n = d.t.size();
  Eigen::Matrix<T, Eigen::Dynamic, 1> r(d.measured_rows());
  Eigen::Index m = 0;
  const T& k = p(0);
  const T& tau = p(1);
  T x = p(2), v = p(3), theta = p(4);
  if (!std::isnan(d.position[0])) r(m++) = x - d.position[0];
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double h = d.t[i + 1] - d.t[i], c = d.command[i];
    const T e = exp(-h / tau);
    const T gap = theta - c;  // decays as gap e^{-s/tau}
    // Integrals over [0, h] of theta(s) and of (h - s) theta(s), for x and v.
    const T int_theta = c * h + gap * tau * (1.0 - e);
    const T int_theta_h = c * h * h / 2.0 + gap * tau * (h - tau * (1.0 - e));
    x = x + v * h + k * int_theta_h;
    v = v + k * int_theta;
    theta = c + gap * e;
    if (!std::isnan(d.position[i + 1])) r(m++) = x - d.position[i + 1];
  }
  return r;
}

struct KThetaBounds {
  double k_theta_min = 1e-3, k_theta_max = 1e3;  // m/s^2 per rad
  double lag_min = 1e-3, lag_max = 1.0;          // s
  double angle_max = 0.8;                        // rad, |theta(t_0)|
};

/// A starting point from the data alone: for each lag on a log grid the model is linear in
/// (x0, v0, k, k theta0), solved by linear least squares; the best lag wins.
Eigen::VectorXd k_theta_initial_guess(const KThetaAxisData& data, const KThetaBounds& bounds = {});

/// The NLP: variable block "scaled_parameters" (5; parameters = scale .* variables, scale from
/// the residual Jacobian's column norms at the start), cost "squared_position_error", started
/// from k_theta_initial_guess clamped into the bounds.
struct KThetaProblem {
  nlp::Problem problem;
  Eigen::VectorXd scale;
  Eigen::VectorXd parameters(const Eigen::VectorXd& x) const { return scale.cwiseProduct(x); }
};
KThetaProblem k_theta_problem(const KThetaAxisData& data, const KThetaBounds& bounds = {});

}  // namespace mast::problems
