#pragma once
// The dwell-time bound of thesis Theorem 5 (and Theorem 12), computed rather than assumed: for a
// Hurwitz mode A, ||exp(A t)||_2 <= exp(alpha - chi t) for all t >= 0 holds with
//   alpha(chi) = sup_{t >= 0} [ ln ||exp(A t)||_2 + chi t ],   0 < chi < -a(A)
// (a the spectral abscissa), the smallest alpha for that chi. A family switching with every
// interval longer than tau = max_s alpha_s / chi_s is exponentially stable (each interval
// multiplies the norm by exp(chi_s (alpha_s / chi_s - t)) < 1). Per mode the pair is optimised:
// alpha(chi) is convex (a supremum of affine functions of chi) and nonnegative, so alpha(chi) /
// chi is quasiconvex on (0, -a) and a golden-section search finds its minimum; the inner supremum
// over t (which can have many local maxima when the mode oscillates) is scanned on a grid fine for
// the fastest rotation up to the time the eigenvector bound rules out, and each local maximum is
// refined by golden section. This is the "Morse" bound, certificate (a) of dwell_time_certificate.hpp.
#include <Eigen/Core>
#include <string>
#include <vector>

namespace mast::problems {

struct MorseBound {
  double alpha = 0;        // ln of the transient growth, dimensionless
  double chi = 0;          // decay rate, 1/s
  double dwell_time = 0;   // alpha / chi, s
  double peak_time = 0;    // s, where ln||exp(A t)|| + chi t is largest
};

/// Spectral abscissa max Re(lambda(A)).
double spectral_abscissa(const Eigen::MatrixXd& a);

/// max_s 1 / -a(A_s), s: the first bracket end of the dwell-time bisections.
double slowest_time_constant(const std::vector<Eigen::MatrixXd>& modes);

/// Throws std::invalid_argument naming `name` and the rightmost eigenvalue when A is not square
/// or not Hurwitz.
void require_hurwitz(const Eigen::MatrixXd& a, const std::string& name);

/// The tightest (alpha, chi) of one mode.
MorseBound morse_bound(const Eigen::MatrixXd& a, const std::string& name = "mode");

/// The same bound for a mode orthogonally similar to blkdiag(blocks) (A = W blkdiag(B_k) W' with
/// W orthogonal, so ||exp(A t)|| = max_k ||exp(B_k t)||): alpha(chi) is the largest block alpha.
/// Consensus modes with a symmetric L split this way into 2x2 blocks, one per eigenvalue of L.
MorseBound morse_bound_of_blocks(const std::vector<Eigen::MatrixXd>& blocks, const std::string& name = "mode");

/// max over the family of the per-mode dwell times, and the per-mode bounds.
struct FamilyMorseBound {
  double dwell_time = 0;  // s
  std::vector<MorseBound> modes;
};
FamilyMorseBound morse_bound(const std::vector<Eigen::MatrixXd>& modes,
                             const std::vector<std::string>& names = {});

}  // namespace mast::problems
