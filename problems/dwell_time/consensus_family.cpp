#include "mast/problems/dwell_time/consensus_family.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/QR>
#include <cmath>
#include <stdexcept>

namespace mast::problems {

Eigen::MatrixXd disagreement_basis(int n) {
  if (n < 2) throw std::invalid_argument("disagreement basis: n = " + std::to_string(n) + ", needs n >= 2");
  // The Householder reflection of QR(1) maps e_1 to 1 / sqrt(n); its other columns span 1-perp.
  const Eigen::MatrixXd q = Eigen::HouseholderQR<Eigen::MatrixXd>(Eigen::MatrixXd::Ones(n, 1)).householderQ();
  return q.rightCols(n - 1);
}

ModeFamily consensus_family(const std::vector<dynamics::CommunicationGraph>& graphs,
                            dynamics::InteractionForm form, double damping, std::vector<std::string> names) {
  if (graphs.empty()) throw std::invalid_argument("consensus family: no graphs");
  if (!(damping > 0) || !std::isfinite(damping))
    throw std::invalid_argument("consensus family: damping = " + std::to_string(damping) + ", must be > 0");
  const int n = graphs.front().size();
  names.resize(graphs.size());
  const Eigen::MatrixXd q = disagreement_basis(n);
  ModeFamily f;
  for (std::size_t g = 0; g < graphs.size(); ++g) {
    if (names[g].empty()) names[g] = "graph " + std::to_string(g + 1);
    if (graphs[g].size() != n) {
      throw std::invalid_argument("consensus family: " + names[g] + " has " + std::to_string(graphs[g].size()) +
                                  " agents, the first graph has " + std::to_string(n));
    }
    if (const auto tree = dynamics::breadth_first_tree(graphs[g], 0); !tree.unreached.empty()) {
      throw std::invalid_argument("consensus family: " + names[g] + " is not connected (agent " +
                                  std::to_string(tree.unreached.front()) +
                                  " has no path to agent 0), so its disagreement mode is not Hurwitz");
    }
    const Eigen::MatrixXd reduced = q.transpose() * dynamics::interaction_matrix(graphs[g], form) * q;
    const int d = n - 1;
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(2 * d, 2 * d);
    a.topRightCorner(d, d).setIdentity();
    a.bottomLeftCorner(d, d) = -reduced;
    a.bottomRightCorner(d, d) = -damping * Eigen::MatrixXd::Identity(d, d);
    f.modes.push_back(a);
    // K = W^-1 L with W = I (Laplacian) or diag(degree + 1) (centroid), L the plain Laplacian, so
    // with L~ = Q'LQ: Q'KQ = M L~, M = Q'W^-1 Q (L = Q L~ Q' as L1 = 0 = 1'L), and H = M^-1
    // makes H (M L~) = L~ symmetric.
    Eigen::VectorXd w_inv = Eigen::VectorXd::Ones(n);
    if (form == dynamics::InteractionForm::centroid)
      for (int i = 0; i < n; ++i) w_inv(i) = 1.0 / (static_cast<double>(graphs[g].neighbours[i].size()) + 1.0);
    const Eigen::MatrixXd m = q.transpose() * w_inv.asDiagonal() * q;
    Eigen::MatrixXd h = m.inverse();
    f.second_order.push_back({reduced, 0.5 * (h + h.transpose()), damping});
    if (form == dynamics::InteractionForm::laplacian) {
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (reduced + reduced.transpose()));
      std::vector<Eigen::MatrixXd> blocks;
      Eigen::MatrixXd w = Eigen::MatrixXd::Zero(2 * d, 2 * d);  // block k acts on (z, w) along u_k
      for (int k = 0; k < d; ++k) {
        Eigen::Matrix2d b;
        b << 0, 1, -eig.eigenvalues()(k), -damping;
        blocks.push_back(b);
        w.block(0, 2 * k, d, 1) = eig.eigenvectors().col(k);
        w.block(d, 2 * k + 1, d, 1) = eig.eigenvectors().col(k);
      }
      f.blocks.push_back(std::move(blocks));
      f.block_bases.push_back(std::move(w));
    }
  }
  ModeFamily checked = mode_family(std::move(f.modes), names);  // Hurwitz check names the graph
  checked.blocks = std::move(f.blocks);
  checked.block_bases = std::move(f.block_bases);
  checked.second_order = std::move(f.second_order);
  return checked;
}

}  // namespace mast::problems
