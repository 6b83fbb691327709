#pragma once
// The Lyapunov-function version of the Morse bound (certificate (b)). For a mode A and chi > 0, a
// P with I ⪯ P ⪯ kappa I and A'P + P A + 2 chi P ⪯ 0 gives, with V = x'P x, V' <= -2 chi V, so
//   ||exp(A t)|| <= sqrt(kappa) exp(-chi t),   i.e. alpha = ln(kappa) / 2.
// For each chi the smallest kappa is an SDP (solved with CSDP); alpha(chi) / chi is then
// minimised over chi in (0, -a(A)) by golden section, and the family's dwell time is the largest
// per-mode alpha / chi, as in Theorem 5. The bound is never below the Morse bound (which uses the
// exact transient norm), but its certificate is a matrix anyone can check: the reported alpha and
// chi are recomputed with Eigen from the returned P (condition number and the largest eigenvalue
// of P^{-1/2} (A'P + P A) P^{-1/2}), not taken from the solver.
//
// A mode orthogonally similar to blocks (consensus with a symmetric L, see mode_family.hpp) gets
// kappa(chi) = max over blocks: each block's P can be scaled into [I, kappa I] independently.
#include <string>
#include <vector>

#include "mast/problems/dwell_time/mode_family.hpp"

namespace mast::problems {

struct LyapunovModeBound {
  double alpha = 0;       // ln sqrt(cond P)
  double chi = 0;         // 1/s, the decay rate V certifies, recomputed from P
  double dwell_time = 0;  // alpha / chi, s
  std::vector<Eigen::MatrixXd> p;  // P (or one P per block)
  int solves = 0;
};

struct LyapunovBound {
  double dwell_time = 0;  // s, max over modes
  std::vector<LyapunovModeBound> modes;
};

/// Throws std::runtime_error naming the mode when no SDP at any chi returns a usable P. A mode
/// (or block) larger than sdp_max_dimension takes P from the Lyapunov equation
/// (A + chi I)'P + P (A + chi I) = -I instead of the SDP, O(n^3) per chi: the SDP over n(n+1)/2
/// unknowns ran for more than ten minutes on a 40-state pair without finishing. That P is valid for chi, not the best-conditioned one,
/// so the bound can be larger than the SDP's.
LyapunovModeBound lyapunov_bound(const Eigen::MatrixXd& a, const std::string& name = "mode",
                                 int sdp_max_dimension = 12);
LyapunovModeBound lyapunov_bound_of_blocks(const std::vector<Eigen::MatrixXd>& blocks,
                                           const std::string& name = "mode", int sdp_max_dimension = 12);
/// Per mode, using the blocks when the family has them.
LyapunovBound lyapunov_bound(const ModeFamily& family, int sdp_max_dimension = 12);

}  // namespace mast::problems
