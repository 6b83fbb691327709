#pragma once
// What an upper dwell-time bound rests on, as data that can be checked without the solver that
// found it: the modes, the dwell time T, and homogeneous polynomial Lyapunov functions
// v_i(x) = x^{[N]}' P_i x^{[N]} of degree 2N (power_vector.hpp; N = 1 is the quadratic x'P_i x of
// the Geromel-Colaneri LMI), with the slack matrices that certify each inequality. Claimed:
//
//   positivity  P_i ≻ 0                                         (v_i(x) > 0 for x ≠ 0)
//   flow        A_i#' P_i + P_i A_i# + L_i ≺ 0                  (v_i decreases along x' = A_i x)
//   jump        E_i' P_j E_i - P_i + L_ij ≺ 0, E_i = exp(A_i T)^{[N]}   (v_j(exp(A_i T) x) < v_i(x))
//
// for every mode i and every ordered pair i ≠ j, where A_i# is the extended matrix of A_i and each
// L is a slack matrix (x^{[N]}' L x^{[N]} = 0). Together they prove that every switching signal
// whose intervals are all at least T is globally asymptotically stable: along an interval of mode
// i, v_i falls, and at a switch to j, v_j(x(t+)) < v_i(x(t+ - T')) for the interval's length
// T' >= T (the flow condition makes the jump condition hold for every T' >= T). With one common
// P (no jump inequalities) the claim is stability under arbitrary switching.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "mast/problems/dwell_time/dwell_time_certificate.hpp"

namespace mast::problems {

struct JumpInequality {
  int from = 0;           // mode i, left after at least T
  int to = 0;             // mode j
  Eigen::MatrixXd slack;  // L_ij
};

struct LyapunovCertificate {
  std::string method;                   // "geromel-colaneri", "polynomial lyapunov", "common lyapunov"
  std::vector<Eigen::MatrixXd> modes;   // A_i
  std::vector<std::string> names;       // one per mode
  double dwell_time = 0;                // T, s (0 with a common P)
  int half_degree = 1;                  // N
  std::vector<Eigen::MatrixXd> p;       // P_i, one per mode (one in all for a common P)
  std::vector<Eigen::MatrixXd> flow_slack;  // L_i, one per mode (zero for N = 1)
  std::vector<JumpInequality> jumps;    // every ordered pair i ≠ j; empty for a common P

  bool common() const { return p.size() == 1 && modes.size() > 1; }
};

/// The certificates behind the upper bounds of a certify_dwell_time result that carry matrices:
/// the Geromel-Colaneri LMI at its bound, each polynomial bound, and a feasible common Lyapunov
/// function. (The Morse and Lyapunov-norm bounds rest on closed forms, not on matrices.)
std::vector<LyapunovCertificate> lyapunov_certificates(const ModeFamily& family, const DwellTimeCertificate& c);

}  // namespace mast::problems
