#include "mast/solvers/least_squares/jacobian_check.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mast::solvers {

DerivativeReport check_jacobians(const LeastSquaresProblem& problem, const Eigen::VectorXd& x,
                                 const DerivativeCheckOptions& o) {
  problem.validate();
  if (x.size() != problem.num_parameters())
    throw std::invalid_argument("check_jacobians: point of " + std::to_string(x.size()) + " entries for " +
                                std::to_string(problem.num_parameters()) + " parameters");
  Eigen::VectorXd r;
  Eigen::MatrixXd J;
  problem.evaluate(x, r, &J);
  // Central differences of all residuals, one column per entry.
  Eigen::MatrixXd N(J.rows(), J.cols());
  for (Eigen::Index j = 0; j < x.size(); ++j) {
    const double h = o.step * std::max(1.0, std::abs(x(j)));
    Eigen::VectorXd xp = x, xm = x, rp, rm;
    xp(j) += h, xm(j) -= h;
    problem.evaluate(xp, rp);
    problem.evaluate(xm, rm);
    N.col(j) = (rp - rm) / (2 * h);
  }
  DerivativeReport report;
  // Rows by residual block, columns by parameter block.
  Eigen::Index row = 0;
  for (const auto& res : problem.residual_blocks()) {
    const ResidualBlock& b = *res.block;
    for (const ParameterBlock& p : problem.parameter_blocks()) {
      const int col0 = problem.parameter_offset(p.name);
      for (int i = 0; i < b.rows(); ++i)
        for (Eigen::Index c = 0; c < p.initial.size(); ++c) {
          const double a = J(row + i, col0 + c), n = N(row + i, col0 + c);
          ++report.entries_checked;
          if (std::abs(a - n) > o.absolute_tolerance + o.relative_tolerance * std::max(std::abs(a), std::abs(n))) {
            DerivativeMismatch m;
            m.function = b.name();
            m.variable_block = p.name;
            m.row = i;
            m.col = static_cast<int>(c);
            m.analytic = a;
            m.numeric = n;
            // An entry of a block the residuals do not declare they touch must be zero.
            m.missing_from_sparsity =
                std::find(b.touched().begin(), b.touched().end(), p.name) == b.touched().end();
            report.mismatches.push_back(m);
          }
        }
    }
    row += b.rows();
  }
  return report;
}

}  // namespace mast::solvers
