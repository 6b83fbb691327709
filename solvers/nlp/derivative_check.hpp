#pragma once
// Compares every Jacobian block of every constraint and every gradient block of every cost term
// with central finite differences, and flags numerically nonzero entries that the declared
// sparsity leaves out (those would be silently dropped by the solvers).
#include <string>
#include <vector>

#include "mast/solvers/nlp/problem.hpp"

namespace mast::solvers {

struct DerivativeCheckOptions {
  double step = 1e-6;                ///< central-difference step h = step * max(1, |x_j|)
  double relative_tolerance = 1e-5;  ///< entries agree if |a - n| <= abs + rel * max(|a|, |n|)
  double absolute_tolerance = 1e-6;
};

struct DerivativeMismatch {
  std::string function;  ///< constraint block or cost term
  bool is_cost = false;
  std::string variable_block;
  int row = 0;            ///< row within the constraint block (0 for a cost term)
  int col = 0;            ///< entry within the variable block
  double analytic = 0.0;  ///< 0 for an entry missing from the sparsity
  double numeric = 0.0;
  bool missing_from_sparsity = false;

  std::string to_string() const;
};

struct DerivativeReport {
  std::vector<DerivativeMismatch> mismatches;
  int entries_checked = 0;  ///< dense entries compared, declared or not

  bool ok() const { return mismatches.empty(); }
  std::string to_string() const;
};

/// Throws std::invalid_argument if the problem does not validate or x has the wrong size.
/// Steps may leave the variable bounds; check at points where the functions are defined nearby.
DerivativeReport check_derivatives(const Problem& problem, Eigen::Ref<const Eigen::VectorXd> x,
                                   const DerivativeCheckOptions& options = {});

}  // namespace mast::solvers
