#include "mast/problems/dwell_time/lyapunov_equation.hpp"

#include <Eigen/Eigenvalues>
#include <complex>
#include <stdexcept>
#include <string>

namespace mast::problems {

Eigen::MatrixXd solve_lyapunov_equation(const Eigen::MatrixXd& a, const Eigen::MatrixXd& q) {
  const Eigen::Index n = a.rows();
  if (a.cols() != n || q.rows() != n || q.cols() != n)
    throw std::invalid_argument("Lyapunov equation: A is " + std::to_string(a.rows()) + "x" + std::to_string(a.cols()) +
                                " and Q is " + std::to_string(q.rows()) + "x" + std::to_string(q.cols()) +
                                "; both must be square of one size");
  using Complex = std::complex<double>;
  const Eigen::ComplexSchur<Eigen::MatrixXcd> schur(a.cast<Complex>());
  const Eigen::MatrixXcd& u = schur.matrixU();
  const Eigen::MatrixXcd& t = schur.matrixT();
  const Eigen::MatrixXcd c = -(u.adjoint() * q.cast<Complex>() * u);
  const Eigen::MatrixXcd th = t.adjoint();  // lower triangular
  Eigen::MatrixXcd y(n, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    Eigen::VectorXcd rhs = c.col(j);
    if (j > 0) rhs.noalias() -= y.leftCols(j) * t.col(j).head(j);
    Eigen::MatrixXcd m = th;
    m.diagonal().array() += t(j, j);
    y.col(j) = m.triangularView<Eigen::Lower>().solve(rhs);
  }
  const Eigen::MatrixXd p = (u * y * u.adjoint()).real();
  return 0.5 * (p + p.transpose());
}

}  // namespace mast::problems
