#pragma once
// exp(A t) enclosed entrywise in multiple-precision interval arithmetic (MPFI, on MPFR), so that
// the enclosure stays at the width of double rounding even for large non-normal modes. In double
// interval arithmetic each squaring of the scaling-and-squaring method widens the enclosure by
// about twice the absolute row sums of the factor: on a 100-state mode whose exp(A t 2^-k) grows
// to norm 19 on the way, the double enclosure was 4.7e-6 wide, and a switch inequality with
// ||P|| ~ 1e4 could not be proven. At 128 bits the same growth leaves it at the rounding of the
// final conversion to double.
#include <Eigen/Core>

#include "mast/problems/dwell_time/interval_enclosure.hpp"

namespace mast::problems {

/// exp(A t) by scaling and squaring in MPFI at `bits` of precision: B = A t / 2^s with
/// ||B||_inf <= 1/2, Taylor polynomial of degree 30 by Horner's rule (remainder
/// ||B||^31/31! / (1 - ||B||/32) < 2^-143, added to each entry as [-r, r]), s squarings, and the
/// endpoints rounded outward to doubles. Throws std::invalid_argument for a non-square A, a t
/// or an entry that is not finite, or bits outside [64, 1024].
MatrixEnclosure multiprecision_exp_enclosure(const Eigen::MatrixXd& a, double t, int bits = 128);

}  // namespace mast::problems
