#pragma once
// LMI dwell-time certificates (c) and (d), solved with CSDP through solvers/sdp/.
//
// (c) Geromel & Colaneri (SIAM J. Control Optim. 45(5), 2006): Hurwitz modes A_1..A_m
// switching with every interval >= T are globally asymptotically stable if there are P_i ≻ 0 with
//   A_i'P_i + P_i A_i ≺ 0   and   exp(A_i'T) P_j exp(A_i T) - P_i ≺ 0   for all i != j.
// (v = x'P_σ x decreases inside each interval and does not grow across a switch.) The smallest
// such T is found by bisection.
//
// (d) A common quadratic Lyapunov function: one P ≻ 0 with A_i'P + P A_i ≺ 0 for all i certifies
// stability under arbitrary switching, i.e. dwell time 0.
//
// Strict LMIs are homogeneous in P, so each test is posed as a margin problem that is always
// feasible and bounded: maximise t subject to P_i ⪯ I (the normalisation), P_i ⪰ t I, and each
// "≺ 0" condition written as "⪯ -t I". The strict LMIs hold iff the optimal margin t* > 0; a T
// counts as certified when the solver reports a solution, t > margin_tolerance, and an
// independent Eigen check of the returned P_i passes with strict signs.
#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "mast/problems/dwell_time/lyapunov_basis.hpp"
#include "mast/solvers/sdp/lmi_solve.hpp"

namespace mast::problems {

/// The certificate's conditions recomputed with Eigen from P_i and T (not from the solver).
struct LmiCertificateCheck {
  double min_eig_p = 0;         // min_i lambda_min(P_i); must be > 0
  double max_eig_lyapunov = 0;  // max_i lambda_max(A_i'P_i + P_i A_i); must be < 0
  double max_eig_jump = 0;      // max_{i != j} lambda_max(exp(A_i'T) P_j exp(A_i T) - P_i); < 0
                                // (-inf for a single mode or the common-P test)
  bool passed() const { return min_eig_p > 0 && max_eig_lyapunov < 0 && max_eig_jump < 0; }
};

/// Check for P_i (one per mode, or a single P for all modes) at dwell time T, s.
LmiCertificateCheck check_lmi_certificate(const std::vector<Eigen::MatrixXd>& modes,
                                          const std::vector<Eigen::MatrixXd>& p, double dwell_time);

struct GeromelColaneriOptions {
  double upper_bound = 0;            // s, first bracket end (0: the slowest mode's time constant)
  int max_doublings = 30;            // of the upper bound while it is not certified
  double relative_tolerance = 1e-6;  // bisection stops at (hi - lo) <= tolerance * hi
  int max_bisections = 200;
  // LMI margin t, in units of the normalisation: P_i ⪯ I, or trace P_i <= n over a basis.
  double margin_tolerance = 1e-7;
  solvers::LmiOptions lmi;
  // Empty: every P_i is a full symmetric matrix. Otherwise P_i = sum_k y_ik B_ik over
  // basis.per_mode[i] (and the common P over basis.common): far fewer unknowns for large modes,
  // a valid but possibly larger dwell time (lyapunov_basis.hpp).
  LyapunovBasis basis;
  int jump_image_levels = 1;  // with a basis: rounds of jump images added at each T (jump_image_bases)
  double time_limit_s = 0;    // wall time of the bisection (0: none); the bound stays certified
  std::function<void(const std::string&)> on_step;  // "T = 2.75 s certified", for progress
};

/// The margin problem at one T.
struct GeromelColaneriTest {
  bool certified = false;            // solution, margin > tolerance and check.passed()
  double margin = 0;                 // t*
  std::vector<Eigen::MatrixXd> p;    // P_i
  solvers::Status status = solvers::Status::failed;
  std::string message;
  int iterations = 0;
  LmiCertificateCheck check;
  std::vector<std::size_t> unknowns;  // per P_i over a basis (empty: full symmetric P_i)
};

struct GeromelColaneriBound {
  double dwell_time = 0;        // s, the smallest certified T found (the feasible bracket end)
  double uncertified_below = 0; // s, the largest T tried without a certificate (the other end)
  GeromelColaneriTest certificate;  // the test at dwell_time: P_i, margin, status, check
  int solves = 0;
  int total_iterations = 0;
  bool cut_short = false;       // the time limit ended the bisection before its tolerance
};

/// Throws std::invalid_argument for an empty family, modes of different sizes or a non-Hurwitz
/// mode (naming it), and std::runtime_error when no T up to the last doubling is certified.
GeromelColaneriBound geromel_colaneri_bound(const std::vector<Eigen::MatrixXd>& modes,
                                            const GeromelColaneriOptions& options = {},
                                            const std::vector<std::string>& names = {});

GeromelColaneriTest geromel_colaneri_test(const std::vector<Eigen::MatrixXd>& modes, double dwell_time,
                                          const GeromelColaneriOptions& options = {},
                                          const std::vector<std::string>& names = {});

struct CommonLyapunov {
  bool feasible = false;     // certified: margin > tolerance and check.passed()
  double dwell_time = 0;     // 0 when feasible; +inf when this test alone certifies nothing
  Eigen::MatrixXd p;
  double margin = 0;
  solvers::Status status = solvers::Status::failed;
  std::string message;
  int iterations = 0;
  LmiCertificateCheck check;
};

CommonLyapunov common_lyapunov(const std::vector<Eigen::MatrixXd>& modes,
                               const GeromelColaneriOptions& options = {},
                               const std::vector<std::string>& names = {});

}  // namespace mast::problems
