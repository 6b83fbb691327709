#pragma once
// Random switched families with a nontrivial minimum dwell time: each mode is a lightly damped
// rotation seen through its own random change of coordinates, A_s = S_s R_s S_s^{-1}, plus, above
// two states, stable real modes. Different coordinates make fast switching unstable (the
// classic pair is of this kind), so the witness search finds an unstable cycle and the bounds
// have a gap to close. Gaussian random matrices rarely do this: most such pairs share a
// quadratic Lyapunov function.
#include <Eigen/Dense>
#include <random>
#include <vector>

namespace mast::testing {

inline std::vector<Eigen::MatrixXd> oscillatory_family(std::mt19937_64& rng, int n, int modes) {
  std::normal_distribution<double> g(0, 1);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Eigen::MatrixXd> out;
  for (int s = 0; s < modes; ++s) {
    Eigen::MatrixXd r = Eigen::MatrixXd::Zero(n, n);
    const double damping = 0.05 + 0.25 * u(rng), omega = 0.5 + 2 * u(rng);
    r(0, 0) = r(1, 1) = -damping;
    r(0, 1) = omega;
    r(1, 0) = -omega;
    for (int k = 2; k < n; ++k) r(k, k) = -(0.2 + u(rng));
    Eigen::MatrixXd basis = Eigen::MatrixXd::NullaryExpr(n, n, [&] { return g(rng); });
    basis += 2 * Eigen::MatrixXd::Identity(n, n);  // keep it well away from singular
    out.push_back(basis * r * basis.inverse());
  }
  return out;
}

}  // namespace mast::testing
