#pragma once
// The continuous Lyapunov equation A'P + P A = -Q for a Hurwitz A, by the Bartels-Stewart method
// on the complex Schur form A = U T U^H: with Y = U^H P U and C = -U^H Q U the equation is
// T^H Y + Y T = C, whose columns follow one by one from lower-triangular solves,
//   (T^H + t_jj I) y_j = c_j - sum_{k<j} t_kj y_k,
// in O(n^3) operations (the Kronecker form would cost O(n^6)). The solution is unique when no two
// eigenvalues of A sum to zero, which holds for a Hurwitz A; for Q ≻ 0 it is P ≻ 0.
#include <Eigen/Core>

namespace mast::problems {

/// P with A'P + P A = -Q, symmetrised. Throws std::invalid_argument for sizes that differ or a
/// matrix that is not square.
Eigen::MatrixXd solve_lyapunov_equation(const Eigen::MatrixXd& a, const Eigen::MatrixXd& q);

}  // namespace mast::problems
