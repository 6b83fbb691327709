#pragma once
// The Geromel-Colaneri LMI (geromel_colaneri.hpp) for large generic families, where CSDP's Schur
// complement over m n(n+1)/2 unknowns is out of reach (a pair at n = 40 ran for more than ten
// minutes per bisection step). At one T the conditions
//   P_i - I ⪰ 0,   -(A_i'P_i + P_i A_i) - eps I ⪰ 0,   P_i - E_i'P_j E_i - eps I ⪰ 0 (i ≠ j)
// are met iff the convex, continuously differentiable penalty
//   f(P) = sum over the blocks C of ||[C(P)]_-||_F^2      ([C]_- the negative part of C)
// is zero; L-BFGS (NLopt) minimises f from the Lyapunov-equation matrices (or, within the
// bisection, from the last certified P_i) and stops as soon as f = 0. Each evaluation costs one
// symmetric eigendecomposition per block, O(m^2 n^3) in all, and nothing is stored beyond the
// P_i. T counts as certified only when the P_i found pass check_lmi_certificate with strict
// signs, as for the interior-point solve. A T the minimisation cannot bring to f = 0 within its
// budget is taken as not certified, so the bound is valid but can sit a little above the LMI
// optimum; the relative bisection tolerance is coarser than the interior-point one for the same
// reason (each step costs seconds).
#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "mast/problems/dwell_time/geromel_colaneri.hpp"

namespace mast::problems {

struct PenaltyLmiOptions {
  double margin = 1e-6;              // eps, with the normalisation P_i ⪰ I
  int max_evaluations = 2000;        // of f per T
  double relative_tolerance = 1e-3;  // of the bisection
  double upper_bound = 0;            // s, first bracket end (0: the slowest mode's time constant)
  double lower_bound = 0;            // s, below which nothing can be certified
  int max_doublings = 30;
  double time_limit_s = 0;           // wall time of the whole bisection (0: none)
  std::function<void(const std::string&)> on_step;  // "T = 2.75 s certified (412 evaluations)"
};

struct PenaltyLmiTest {
  bool certified = false;
  double penalty = 0;            // f at the end
  int evaluations = 0;
  std::vector<Eigen::MatrixXd> p;
  LmiCertificateCheck check;
  std::string message;           // the minimiser's status
};

/// At one T, starting from `start` (one P_i per mode; empty: the Lyapunov-equation matrices).
PenaltyLmiTest geromel_colaneri_penalty_test(const std::vector<Eigen::MatrixXd>& modes, double dwell_time,
                                             const PenaltyLmiOptions& options = {},
                                             const std::vector<Eigen::MatrixXd>& start = {});

/// The bisection, reported as the interior-point bound is (certificate.p, check; margin is the
/// smallest eigenvalue margin of the check, status solved). cut_short tells that the time limit
/// ended the bisection early (dwell_time is still certified).
struct PenaltyLmiBound {
  GeromelColaneriBound bound;
  bool cut_short = false;
  long evaluations = 0;
};
PenaltyLmiBound geromel_colaneri_penalty_bound(const std::vector<Eigen::MatrixXd>& modes,
                                               const PenaltyLmiOptions& options = {},
                                               const std::vector<std::string>& names = {});

}  // namespace mast::problems
