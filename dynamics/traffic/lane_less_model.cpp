#include "mast/dynamics/traffic/lane_less_model.hpp"

namespace mast::dynamics::traffic {

Eigen::MatrixXd longitudinal_disagreement_matrix(const InfluenceGraphs& g,
                                                 const std::vector<int>& modelled,
                                                 const LaneLessGains<double>& p) {
  const auto k = static_cast<Eigen::Index>(modelled.size());
  // L~ + D~: row r holds -w to modelled neighbours and, on the diagonal, the total weight
  // (modelled + pseudo-leader + unmodelled); the pseudo-leader's and unmodelled vehicles'
  // states are inputs of (8.3), not states.
  const Eigen::MatrixXd L = Eigen::MatrixXd(longitudinal_laplacian(g, modelled)).bottomRightCorner(k, k);
  const Eigen::VectorXd D = unmodelled_weight(g, modelled);
  Eigen::MatrixXd M = L;
  M.diagonal() += D;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 * k, 2 * k);
  A.topRightCorner(k, k).setIdentity();
  A.bottomLeftCorner(k, k) = -p.k_y * M;
  A.bottomRightCorner(k, k) = -p.b_y * M;
  for (Eigen::Index r = 0; r < k; ++r) {
    if (g.free[static_cast<std::size_t>(modelled[static_cast<std::size_t>(r)])]) {
      A(k + r, k + r) = -p.b_y;  // speed only: its position is not held
    } else {
      A(k + r, k + r) -= p.k_y * p.k_tilde;
    }
  }
  return A;
}

}  // namespace mast::dynamics::traffic
