#pragma once
// k_theta identification as an NLP (thesis 3.3.3: "an estimate of k_theta can be obtained by
// applying maximum input and observing the acceleration"; here from any flight log instead).
//
// Model per axis, the double integrator of (3.17) behind a first-order attitude response:
//   theta' = (theta_cmd(t) - theta) / tau,   x'' = k_theta theta,
// with theta_cmd held between log rows (zero-order hold, as an outer loop issues it). Unknowns
// p = (k_theta [m/s^2 per rad], tau [s], x(t_0) [m], v(t_0) [m/s]); the attitude starts at the
// first command, theta(t_0) = theta_cmd(t_0). (A different initial angle changes the positions,
// after a transient of a few tau, only by a constant velocity k (theta_0 - theta_cmd) tau, which
// v(t_0) absorbs; as a fifth unknown it was nearly collinear with v(t_0), the Hessian nearly
// singular, and Ipopt crawled along that direction for 40-80 iterations instead of 10.) Each
// interval is integrated exactly (constant command: exponentials and polynomials), templated on
// the scalar, so the residuals r_i = x_model(t_i) - x_measured_i and their exact Jacobian
// come from the same code (forward-mode automatic differentiation), and the least-squares layer
// minimises (1/2) sum r_i^2 (Ceres's Levenberg-Marquardt by default).
//
// k_theta is the gain of the linearisation about hover (for the quadrotor model F_hover / m = g;
// docs/quadrotor.md derives it and measures the model error). The model is an identification
// model for small attitude: it omits the second-order character of the attitude loop (measured:
// its effect on position is far below millimetre noise, and its extra parameter is not
// identifiable from positions), and it does not describe large-angle flight (tan(theta), the
// thrust-tilt coupling through the altitude loop, torque saturation), which biases k_theta by
// 0.4 % on average and up to 2.4 % at 7 degrees; identification logs keep the attitude small.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "mast/solvers/least_squares/least_squares_problem.hpp"

namespace mast::problems {

struct KThetaAxisData {
  std::vector<double> t;          // s, strictly increasing
  std::vector<double> position;   // m, measured; NaN where the row has no fix (e.g. GPS rows
                                  // between fixes when commands are logged faster)
  std::vector<double> command;    // rad, the attitude command in force from t_i to t_{i+1}

  int measured_rows() const;
};

enum KThetaParameter { k_theta = 0, lag = 1, initial_position = 2, initial_velocity = 3 };
inline constexpr int kKThetaParameters = 4;

/// Throws std::invalid_argument (naming the row) for size mismatches, fewer than
/// kKThetaParameters + 1 measured rows, non-finite times or commands, infinite positions, or
/// time that does not increase.
void validate(const KThetaAxisData& data, const std::string& what = "flight log axis");

/// Residuals x_model(t_i) - position_i over the measured rows, for parameters p (any scalar,
/// including nested AutoDiff: only scalar-scalar operations).
template <class T>
Eigen::Matrix<T, Eigen::Dynamic, 1> k_theta_residuals(const KThetaAxisData& d,
                                                      const Eigen::Matrix<T, Eigen::Dynamic, 1>& p) {
  using std::exp;
  const std::size_t n = d.t.size();
  Eigen::Matrix<T, Eigen::Dynamic, 1> r(d.measured_rows());
  Eigen::Index m = 0;
  const T& k = p(k_theta);
  const T& tau = p(lag);
  T x = p(initial_position), v = p(initial_velocity), theta = T(d.command.empty() ? 0.0 : d.command[0]);
  if (!std::isnan(d.position[0])) r(m++) = x - T(d.position[0]);
  const T one(1.0);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double h = d.t[i + 1] - d.t[i], c = d.command[i];
    const T e = exp(T(-h) / tau);
    const T gap = theta - T(c);  // decays as gap e^{-s/tau}
    // Integrals over [0, h] of theta(s) and of (h - s) theta(s), for x and v.
    const T int_theta = T(c * h) + gap * tau * (one - e);
    const T int_theta_h = T(c * h * h / 2.0) + gap * tau * (T(h) - tau * (one - e));
    x = x + v * T(h) + k * int_theta_h;
    v = v + k * int_theta;
    theta = T(c) + gap * e;
    if (!std::isnan(d.position[i + 1])) r(m++) = x - T(d.position[i + 1]);
  }
  return r;
}

/// The exact Jacobian dr/dp (one row per measured row) by forward-mode automatic differentiation
/// of k_theta_residuals (fixed-size derivative vectors); the residuals too when asked.
Eigen::MatrixXd k_theta_jacobian(const KThetaAxisData& data, const Eigen::VectorXd& p,
                                 Eigen::VectorXd* residuals = nullptr);

struct KThetaBounds {
  double k_theta_min = 1e-3, k_theta_max = 1e3;  // m/s^2 per rad
  double lag_min = 1e-3, lag_max = 1.0;          // s
};

/// A starting point from the data alone: for each lag on a log grid the model is linear in
/// (x0, v0, k), solved by linear least squares; the best lag wins (variable
/// projection).
Eigen::VectorXd k_theta_initial_guess(const KThetaAxisData& data, const KThetaBounds& bounds = {});

/// The least-squares problem: parameter block "k_theta_parameters" (4, in KThetaParameter
/// order; k_theta and the lag within their bounds), started from k_theta_initial_guess clamped
/// into the bounds, residual block "position_errors" (k_theta_residuals with the Jacobian of
/// k_theta_jacobian).
struct KThetaProblem {
  solvers::LeastSquaresProblem problem;
  static constexpr const char* kBlock = "k_theta_parameters";
};
KThetaProblem k_theta_problem(const KThetaAxisData& data, const KThetaBounds& bounds = {});

}  // namespace mast::problems
