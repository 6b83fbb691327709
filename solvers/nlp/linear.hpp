#pragma once
// Linear constraints and costs, whose sparsity is the structural pattern of their matrices.
#include <Eigen/SparseCore>
#include <string>
#include <vector>

#include "mast/solvers/nlp/blocks.hpp"

namespace mast::solvers {

/// lower <= sum_k A_k x_k <= upper. Every stored entry of A_k is structural, explicit zeros
/// included, so a coefficient that is zero today may change without changing the structure.
class LinearConstraint final : public ConstraintBlock {
 public:
  LinearConstraint(std::string name, std::vector<std::string> touched,
                   std::vector<Eigen::SparseMatrix<double>> a, Eigen::VectorXd lower,
                   Eigen::VectorXd upper);
  /// One touched block.
  LinearConstraint(std::string name, std::string block, Eigen::SparseMatrix<double> a,
                   Eigen::VectorXd lower, Eigen::VectorXd upper);

  int expected_size(int k) const override;
  void evaluate(Blocks x, Eigen::Ref<Eigen::VectorXd> g) const override;
  std::vector<Nonzero> sparsity(int k) const override;
  void jacobian(Blocks x, int k, Eigen::Ref<Eigen::VectorXd> values) const override;

 private:
  std::vector<Eigen::SparseMatrix<double>> a_;  // column-major, compressed
};

/// c^T x for one variable block.
class LinearCost final : public CostTerm {
 public:
  LinearCost(std::string name, std::string block, Eigen::VectorXd c);

  int expected_size(int k) const override;
  double evaluate(Blocks x) const override;
  void gradient(Blocks x, int k, Eigen::Ref<Eigen::VectorXd> grad) const override;

 private:
  Eigen::VectorXd c_;
};

}  // namespace mast::solvers
