#include "mast/dynamics/consensus/consensus_network.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <cmath>
#include <stdexcept>
#include <string>

namespace mast::dynamics {
namespace {

void require_damping(double gamma) {
  if (!(std::isfinite(gamma) && gamma > 0))
    throw std::invalid_argument("consensus: damping gain gamma = " + std::to_string(gamma) +
                                " 1/s must be finite and > 0");
}

void require_square(const Eigen::MatrixXd& L) {
  if (L.rows() != L.cols() || L.rows() < 1)
    throw std::invalid_argument("consensus: the interaction matrix must be square and non-empty");
}

}  // namespace

Eigen::MatrixXd interaction_matrix(const CommunicationGraph& graph, InteractionForm form) {
  const int n = graph.size();
  // Validates the graph (symmetric lists, ids in range) through the tree machinery's checks.
  std::vector<std::pair<int, int>> edges;
  for (int i = 0; i < n; ++i)
    for (int j : graph.neighbours[i]) {
      if (j < 0 || j >= n || j == i)
        throw std::invalid_argument("consensus: agent " + std::to_string(i) + " lists neighbour " +
                                    std::to_string(j) + " (out of range or itself)");
      if (!graph.adjacent(j, i))
        throw std::invalid_argument("consensus: the graph is not undirected: " + std::to_string(i) +
                                    " lists " + std::to_string(j) + " but not the reverse");
    }
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    const double d = static_cast<double>(graph.neighbours[i].size());
    const double scale = form == InteractionForm::laplacian ? 1.0 : 1.0 / (d + 1.0);
    for (int j : graph.neighbours[i]) L(i, j) = -scale;
    L(i, i) = d * scale;
  }
  return L;
}

Eigen::MatrixXd consensus_closed_loop(const Eigen::MatrixXd& L, double gamma) {
  require_square(L);
  require_damping(gamma);
  const Eigen::Index n = L.rows();
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  a.topRightCorner(n, n).setIdentity();
  a.bottomLeftCorner(n, n) = -L;
  a.bottomRightCorner(n, n) = -gamma * Eigen::MatrixXd::Identity(n, n);
  return a;
}

Eigen::MatrixXd disagreement_closed_loop(const Eigen::MatrixXd& L, double gamma) {
  require_square(L);
  require_damping(gamma);
  const Eigen::Index n = L.rows();
  if (n < 2) throw std::invalid_argument("consensus: the disagreement form needs n >= 2 agents");
  const Eigen::Index m = n - 1;
  Eigen::MatrixXd T(m, n), S = Eigen::MatrixXd::Zero(n, m);
  T.col(0).setOnes();
  T.rightCols(m) = -Eigen::MatrixXd::Identity(m, m);
  S.bottomRows(m).setIdentity();
  // p - p_1 1 = -S p~ and L 1 = 0, so T L p = T L (p - p_1 1) = -T L S p~; then
  // v~' = T v' = T (-L p - gamma v) = T L S p~ - gamma v~.
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(2 * m, 2 * m);
  a.topRightCorner(m, m).setIdentity();
  a.bottomLeftCorner(m, m) = T * L * S;
  a.bottomRightCorner(m, m) = -gamma * Eigen::MatrixXd::Identity(m, m);
  return a;
}

std::vector<std::complex<double>> predicted_eigenvalues(const Eigen::MatrixXd& L, double gamma) {
  require_square(L);
  require_damping(gamma);
  const Eigen::VectorXcd mu = L.eigenvalues();
  std::vector<std::complex<double>> out;
  for (Eigen::Index i = 0; i < mu.size(); ++i) {
    const std::complex<double> root = std::sqrt(std::complex<double>(gamma * gamma) - 4.0 * mu(i));
    out.push_back((-gamma + root) / 2.0);
    out.push_back((-gamma - root) / 2.0);
  }
  return out;
}

Eigen::VectorXd consensus_weights(const Eigen::MatrixXd& L) {
  require_square(L);
  // Left null vector: the right singular vector of L^T for the smallest singular value.
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(L.transpose(), Eigen::ComputeFullV);
  const Eigen::VectorXd s = svd.singularValues();
  const Eigen::Index n = L.rows();
  const double scale = std::max(1.0, s(0));
  if (n > 1 && s(n - 2) <= 1e-10 * scale)
    throw std::invalid_argument("consensus: zero is not a simple eigenvalue of L: the graph is "
                                "not connected, so there is no single consensus point");
  Eigen::VectorXd w = svd.matrixV().col(n - 1);
  w /= w.sum();
  return w;
}

double consensus_point(const Eigen::MatrixXd& L, const Eigen::VectorXd& p0,
                       const Eigen::VectorXd& v0, double gamma) {
  require_damping(gamma);
  if (p0.size() != L.rows() || v0.size() != L.rows())
    throw std::invalid_argument("consensus: p0 and v0 must have one entry per agent");
  const Eigen::VectorXd w = consensus_weights(L);
  return w.dot(p0 + v0 / gamma);
}

}  // namespace mast::dynamics
