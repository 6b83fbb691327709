#include "mast/problems/dwell_time/lyapunov_basis.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <stdexcept>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>

namespace mast::problems {
namespace {

double relative_asymmetry(const Eigen::MatrixXd& m) {
  return (m - m.transpose()).norm() / std::max(m.norm(), 1e-300);
}

}  // namespace

std::vector<Eigen::MatrixXd> second_order_basis(const SecondOrderMode& mode, int degree) {
  const Eigen::MatrixXd& k = mode.stiffness;
  const Eigen::MatrixXd& h = mode.metric;
  const int d = static_cast<int>(k.rows());
  if (degree < 0) throw std::invalid_argument("Lyapunov basis: degree " + std::to_string(degree) + " must be >= 0");
  if (d == 0 || k.cols() != d || h.rows() != d || h.cols() != d)
    throw std::invalid_argument("Lyapunov basis: stiffness and metric must be square and of one size");
  if (relative_asymmetry(h) > 1e-9) throw std::invalid_argument("Lyapunov basis: the metric H is not symmetric");
  const Eigen::MatrixXd hk = h * k;
  if (relative_asymmetry(hk) > 1e-9)
    throw std::invalid_argument("Lyapunov basis: H K is not symmetric (K is not self-adjoint in H)");
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eh(h, Eigen::EigenvaluesOnly);
  if (!(eh.eigenvalues()(0) > 0)) throw std::invalid_argument("Lyapunov basis: the metric H is not positive definite");
  // K's eigenvalues: the generalised symmetric problem (H K) v = mu H v.
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> ek(0.5 * (hk + hk.transpose()), h, Eigen::EigenvaluesOnly);
  const Eigen::VectorXd mu = ek.eigenvalues();
  const double lo = mu(0), hi = mu(d - 1);
  int distinct = 1;
  for (int i = 1; i < d; ++i)
    if (mu(i) - mu(i - 1) > 1e-9 * std::max(1.0, std::abs(hi))) ++distinct;
  degree = std::min(degree, distinct - 1);
  // Chebyshev polynomials of S = (2K - (hi + lo) I) / (hi - lo), times H.
  const Eigen::MatrixXd id = Eigen::MatrixXd::Identity(d, d);
  const Eigen::MatrixXd s = degree > 0 ? Eigen::MatrixXd((2 * k - (hi + lo) * id) / (hi - lo)) : id;
  std::vector<Eigen::MatrixXd> t = {id, s};  // T_j(S): T_0 = I, T_1 = S, T_j = 2 S T_{j-1} - T_{j-2}
  for (int j = 2; j <= degree; ++j) t.push_back(2 * s * t[j - 1] - t[j - 2]);
  std::vector<Eigen::MatrixXd> basis;
  for (int j = 0; j <= degree; ++j) {
    const Eigen::MatrixXd hj = h * t[j];
    const Eigen::MatrixXd xj = 0.5 * (hj + hj.transpose());
    Eigen::MatrixXd b = Eigen::MatrixXd::Zero(2 * d, 2 * d);
    b.topLeftCorner(d, d) = xj;
    basis.push_back(b);
    b.setZero();
    b.topRightCorner(d, d) = xj;
    b.bottomLeftCorner(d, d) = xj;
    basis.push_back(b);
    b.setZero();
    b.bottomRightCorner(d, d) = xj;
    basis.push_back(b);
  }
  return basis;
}

LyapunovBasis second_order_bases(const ModeFamily& family, int degree) {
  if (family.second_order.size() != family.modes.size() || family.modes.empty())
    throw std::invalid_argument("Lyapunov basis: the family has no second-order structure");
  LyapunovBasis out;
  for (const auto& m : family.second_order) out.per_mode.push_back(second_order_basis(m, degree));
  // The common basis: the union, without what is already spanned (e.g. the identity blocks that
  // every Laplacian mode shares).
  std::vector<Eigen::MatrixXd> all;
  for (const auto& mode_basis : out.per_mode) all.insert(all.end(), mode_basis.begin(), mode_basis.end());
  out.common = independent_symmetric(all);
  return out;
}

std::vector<Eigen::MatrixXd> independent_symmetric(const std::vector<Eigen::MatrixXd>& matrices) {
  std::vector<Eigen::MatrixXd> orthonormal, out;
  for (const auto& m : matrices) {
    const Eigen::MatrixXd b = 0.5 * (m + m.transpose());
    const double norm = b.norm();
    if (!(norm > 0)) continue;
    Eigen::MatrixXd r = b / norm;
    for (int pass = 0; pass < 2; ++pass)  // twice: classical Gram-Schmidt loses orthogonality
      for (const auto& q : orthonormal) r -= (q.array() * r.array()).sum() * q;
    if (r.norm() > 1e-8) {
      orthonormal.push_back(r / r.norm());
      out.push_back(b / norm);
    }
  }
  return out;
}

LyapunovBasis jump_image_bases(const std::vector<Eigen::MatrixXd>& modes, const LyapunovBasis& base,
                               double dwell_time, int levels) {
  if (base.empty()) return base;
  if (levels < 0) throw std::invalid_argument("Lyapunov basis: jump image levels " + std::to_string(levels) + " must be >= 0");
  LyapunovBasis b = base;
  for (auto& p : b.per_mode) p = base.common;
  std::vector<Eigen::MatrixXd> e;
  for (const auto& a : modes) e.push_back((a * dwell_time).exp());
  for (int level = 0; level < levels; ++level) {
    LyapunovBasis next = b;
    for (std::size_t i = 0; i < modes.size(); ++i) {
      for (std::size_t j = 0; j < modes.size(); ++j) {
        if (j == i) continue;
        for (const auto& bj : b.per_mode[j]) next.per_mode[i].push_back(e[i].transpose() * bj * e[i]);
      }
      next.per_mode[i] = independent_symmetric(next.per_mode[i]);
    }
    b = std::move(next);
  }
  return b;
}

}  // namespace mast::problems
