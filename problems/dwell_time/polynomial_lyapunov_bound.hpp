#pragma once
// Dwell-time upper bounds from homogeneous polynomial Lyapunov functions of degree 2N, with the
// exact exponential in the jump condition (Chesi, Colaneri, Geromel, Middleton and Shorten, "A
// nonconservative LMI condition for stability of switched systems with guaranteed dwell time",
// IEEE TAC 57(5), 2012). With v_i(x) = x^{[N]}' P_i x^{[N]} (power_vector.hpp), the margin problem
// at a dwell time T is
//
//   maximise t  subject to  t I ⪯ P_i ⪯ I,
//                           A_i#' P_i + P_i A_i# + L_i ⪯ -t I,
//                           E_i' P_j E_i - P_i + L_ij ⪯ -t I,   E_i = exp(A_i T)^{[N]} = exp(A_i# T),
//
// over P_i and the slack matrices L (each a combination of slack_basis()). T is certified when
// the solver reports a solution, t > margin_tolerance and an independent Eigen check of every
// inequality passes with strict signs. At N = 1 the slack space is empty and the problem is the
// Geromel-Colaneri LMI; the condition becomes necessary as N grows. P_i ⪰ t I asks for a
// positive definite representation, i.e. v_i a sum of squares: sufficient for positivity.
//
// Powers of a certificate are certificates: if the P_i certify T at degree 2, the functions
// (x'P_i x)^N certify T at degree 2N (a^N - b^N = (a - b)(a^{N-1} + ... + b^{N-1}), and products
// of positive semidefinite quadratic forms are sums of squares), so the bound at N never exceeds
// the bound at 1. The bisection therefore starts from the LMI bound (or the best bound so far).
#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "mast/solvers/sdp/lmi_solve.hpp"

namespace mast::problems {

struct PolynomialLyapunovOptions {
  double upper_bound = 0;            // s, a dwell time expected to be certified (0: the slowest time constant)
  double lower_bound = 0;            // s, below which nothing can be certified (a witnessed lower bound)
  // The upper bound is normally a lower degree's certified T, certifiable at every higher degree
  // in exact arithmetic: a few doublings are enough to show that numerics, not T, are the limit.
  int max_doublings = 4;
  double relative_tolerance = 1e-6;  // bisection stops at (hi - lo) <= tolerance * hi
  int max_bisections = 200;
  // t, in units of the normalisation P_i ⪯ I. Lower than the LMI's 1e-7: the margin of a
  // degree-2N function of a slowly decaying mode is small at every T (9.5e-8 at 16 times the
  // bound, on a pair with damping 0.05), and the independent check with strict signs, not the
  // margin, is what certifies.
  double margin_tolerance = 1e-9;
  solvers::LmiOptions lmi;
  double time_limit_s = 0;           // wall time for the whole bisection (0: none)
  // U: solve in the coordinates z = U x (empty: in x). With x'P x = |U x|^2 for a quadratic
  // certificate P, the powers |z|^{2N} start the representation well conditioned; a certificate
  // in z maps back exactly (P -> U#' P U#, U# the lift of U, and likewise each slack), and the
  // check is made in x.
  Eigen::MatrixXd coordinates;
  std::function<void(const std::string&)> on_step;  // "N = 3: T = 2.7101 s certified", for progress
};

/// The inequalities recomputed with Eigen from P_i, the slacks and T (not from the solver).
struct PolynomialCertificateCheck {
  double min_eig_p = 0;         // min_i lambda_min(P_i) > 0
  double max_eig_flow = 0;      // max_i lambda_max(A_i#'P_i + P_i A_i# + L_i) < 0
  double max_eig_jump = 0;      // max_{i≠j} lambda_max(E_i'P_j E_i - P_i + L_ij) < 0
  double max_slack_defect = 0;  // max |coefficient| of x^{[N]}'L x^{[N]} over all slacks (≈ 0)
  bool passed() const { return min_eig_p > 0 && max_eig_flow < 0 && max_eig_jump < 0; }
};

struct PolynomialLyapunovTest {
  bool certified = false;
  double margin = 0;
  std::vector<Eigen::MatrixXd> p;          // P_i
  std::vector<Eigen::MatrixXd> flow_slack; // L_i
  std::vector<Eigen::MatrixXd> jump_slack; // L_ij in the order i = 0.., j = 0.. (j ≠ i)
  solvers::Status status = solvers::Status::failed;
  std::string message;
  int iterations = 0;
  PolynomialCertificateCheck check;
};

struct PolynomialLyapunovBound {
  int half_degree = 1;           // N: Lyapunov functions of degree 2N
  int monomials = 0;             // length of the power vector
  int unknowns = 0;              // LMI variables
  double dwell_time = 0;         // s, smallest certified T
  double uncertified_below = 0;  // s, largest T tried without a certificate
  bool cut_short = false;        // the time limit stopped the bisection (dwell_time still certified)
  PolynomialLyapunovTest certificate;
  int solves = 0;
  int total_iterations = 0;
  double wall_time_s = 0;
};

/// The margin problem at one T.
PolynomialLyapunovTest polynomial_lyapunov_test(const std::vector<Eigen::MatrixXd>& modes, int half_degree,
                                                double dwell_time, const PolynomialLyapunovOptions& options = {});

/// Throws std::invalid_argument for fewer than two modes, modes of different sizes, a non-Hurwitz
/// mode or N < 1, and std::runtime_error when nothing up to the last doubling is certified.
PolynomialLyapunovBound polynomial_lyapunov_bound(const std::vector<Eigen::MatrixXd>& modes, int half_degree,
                                                  const PolynomialLyapunovOptions& options = {},
                                                  const std::vector<std::string>& names = {});

/// The check of a candidate certificate, with Eigen.
PolynomialCertificateCheck check_polynomial_certificate(const std::vector<Eigen::MatrixXd>& modes, int half_degree,
                                                        double dwell_time, const std::vector<Eigen::MatrixXd>& p,
                                                        const std::vector<Eigen::MatrixXd>& flow_slack,
                                                        const std::vector<Eigen::MatrixXd>& jump_slack);

}  // namespace mast::problems
