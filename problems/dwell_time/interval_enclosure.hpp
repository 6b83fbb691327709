#pragma once
// Rigorous enclosures, entry by entry, of the matrices a dwell-time certificate's inequalities
// are made of: exp(A T), its lift exp(A T)^{[N]}, the extended matrix A#, and the left-hand sides
// of the flow and jump inequalities. Each enclosure is a pair of double matrices lower <= upper
// such that the exact matrix (of the exact data, with the exact weights sqrt(c_a) of the power
// vector) lies between them. exp(A T) is enclosed in 128-bit MPFI intervals
// (multiprecision_exp.hpp); everything else in double interval arithmetic whose every operation
// rounds to nearest and then steps outward by one unit in the last place on the side where an
// error-free transformation shows the exact result to lie (interval_enclosure.cpp), so the
// enclosures hold whatever the compiler's floating-point flags and the rounding mode.
#include <Eigen/Core>

#include "mast/problems/dwell_time/power_vector.hpp"

namespace mast::problems {

struct MatrixEnclosure {
  Eigen::MatrixXd lower, upper;

  bool contains(const Eigen::MatrixXd& m) const;
  /// max_ij (upper - lower), rounded to nearest (a diagnostic, not a bound used in a proof).
  double max_width() const;
};

/// exp(A t): multiprecision_exp_enclosure at 128 bits (multiprecision_exp.hpp). Throws
/// std::invalid_argument for a non-square A or a t or entry that is not finite.
MatrixEnclosure exp_enclosure(const Eigen::MatrixXd& a, double t);

/// exp(A t)^{[N]}: the lift of exp_enclosure(a, t) with interval weights.
MatrixEnclosure lifted_exp_enclosure(const PowerVector& v, const Eigen::MatrixXd& a, double t);

/// A#, the extended matrix, with interval weights.
MatrixEnclosure extended_matrix_enclosure(const PowerVector& v, const Eigen::MatrixXd& a);

/// A#' P + P A# + L.
MatrixEnclosure flow_enclosure(const PowerVector& v, const Eigen::MatrixXd& a, const Eigen::MatrixXd& p,
                               const Eigen::MatrixXd& slack);

/// E' P_to E - P_from + L with E = exp(A_from t)^{[N]}.
MatrixEnclosure jump_enclosure(const PowerVector& v, const Eigen::MatrixXd& a_from, double t,
                               const Eigen::MatrixXd& p_from, const Eigen::MatrixXd& p_to,
                               const Eigen::MatrixXd& slack);

/// An upper bound on sum_g |coef_g| over the coefficients of the polynomial x^{[N]}' L x^{[N]}
/// (represented_coefficients with interval weights): |x^{[N]}' L x^{[N]}| <= that times
/// ||x||^{2N}, since |x^g| <= ||x||^{2N} for every monomial of degree 2N. Zero for L = 0.
double slack_defect_bound(const PowerVector& v, const Eigen::MatrixXd& slack);

}  // namespace mast::problems
