#include "mast/problems/dwell_time/random_family.hpp"

#include <Eigen/LU>
#include <stdexcept>
#include <string>

namespace mast::problems {

std::vector<Eigen::MatrixXd> random_oscillatory_modes(std::mt19937_64& rng, int n, int modes) {
  if (n < 2 || modes < 1)
    throw std::invalid_argument("random family: need dimension >= 2 and at least one mode, got dimension " +
                                std::to_string(n) + ", " + std::to_string(modes) + " modes");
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
    basis += 2 * Eigen::MatrixXd::Identity(n, n);  // keeps it well away from singular
    out.push_back(basis * r * basis.inverse());
  }
  return out;
}

}  // namespace mast::problems
