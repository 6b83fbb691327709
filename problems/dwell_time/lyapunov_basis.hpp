#pragma once
// Small bases of Lyapunov matrices for the LMIs of large families (consensus of 50
// agents, dimension 98, where a full symmetric P_i has 4,851 unknowns per mode).
//
// For a second-order mode [[0, I], [-K, -gamma I]] with H K symmetric (SecondOrderMode), every
// block H p(K) is symmetric, and
//   P = [[H p11(K), H p12(K)], [H p12(K), H p22(K)]]
// is, in K's eigenvectors, one 2x2 matrix per eigenvalue mu: [[p11(mu), p12(mu)], [p12(mu),
// p22(mu)]] scaled by the metric. Polynomials of degree <= d give 3 (d + 1) unknowns per mode. The
// basis always holds a Lyapunov function of the mode (degree 1 suffices:
// P = [[H K + c gamma H, c H], [c H, H]], 0 < c < gamma, the energy plus a cross term), and at
// degree (number of distinct eigenvalues - 1) it holds every P aligned with the mode. Restricting
// P_i to a subspace keeps every certificate valid (it is still checked on the full matrices); it
// can only make the certified dwell time larger than the full LMI's.
//
// Polynomials are Chebyshev polynomials of K scaled to [-1, 1] over its spectrum, so the basis
// stays well conditioned at high degree.
#include <Eigen/Core>
#include <vector>

#include "mast/problems/dwell_time/mode_family.hpp"

namespace mast::problems {

/// Symmetric basis matrices (2d x 2d) for one mode, degree capped at its distinct eigenvalues - 1.
/// Throws std::invalid_argument for a negative degree, sizes that do not fit, a metric that is not
/// symmetric positive definite, or H K not symmetric (relative 1e-9).
std::vector<Eigen::MatrixXd> second_order_basis(const SecondOrderMode& mode, int degree);

/// Per-mode bases for the Geromel-Colaneri LMI and one common basis (the union of the modes'
/// bases, made linearly independent) for the common-Lyapunov test. Throws std::invalid_argument
/// when the family has no second-order structure.
struct LyapunovBasis {
  std::vector<std::vector<Eigen::MatrixXd>> per_mode;
  std::vector<Eigen::MatrixXd> common;
  bool empty() const { return per_mode.empty(); }
};
LyapunovBasis second_order_bases(const ModeFamily& family, int degree);

/// The basis the Geromel-Colaneri LMI uses at dwell time T: every P_i ranges over the common
/// basis, then `levels` rounds add the jump images exp(A_i'T) B exp(A_i T) for B in the basis of
/// P_j, j != i: the matrices that the jump condition exp(A_i'T) P_j exp(A_i T) ≺ P_i compares
/// P_i with. Each round costs solve time and tightens the bound: on the 50-agent family of
/// docs/dwell_time.md, 0.894 s with none, 0.816 s with one, 0.797 s with two (degree 1).
LyapunovBasis jump_image_bases(const std::vector<Eigen::MatrixXd>& modes, const LyapunovBasis& base,
                               double dwell_time, int levels);

/// A linearly independent subset of symmetrised matrices (Frobenius Gram-Schmidt, relative
/// tolerance 1e-8), in the order given.
std::vector<Eigen::MatrixXd> independent_symmetric(const std::vector<Eigen::MatrixXd>& matrices);

}  // namespace mast::problems
