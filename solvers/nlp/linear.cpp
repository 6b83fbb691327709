#include "mast/solvers/nlp/linear.hpp"

#include <stdexcept>
#include <utility>

namespace mast::solvers {

LinearConstraint::LinearConstraint(std::string name, std::vector<std::string> touched,
                                   std::vector<Eigen::SparseMatrix<double>> a,
                                   Eigen::VectorXd lower, Eigen::VectorXd upper)
    : ConstraintBlock(std::move(name), std::move(touched), std::move(lower), std::move(upper)),
      a_(std::move(a)) {
  const std::string owner = "linear constraint block '" + this->name() + "'";
  if (a_.size() != this->touched().size())
    throw std::invalid_argument(owner + " has " + std::to_string(a_.size()) + " matrices for " +
                                std::to_string(this->touched().size()) + " touched blocks");
  for (std::size_t k = 0; k < a_.size(); ++k) {
    if (a_[k].rows() != rows())
      throw std::invalid_argument(owner + ": the matrix for '" + this->touched()[k] + "' has " +
                                  std::to_string(a_[k].rows()) + " rows; the bounds have " +
                                  std::to_string(rows()));
    a_[k].makeCompressed();
  }
}

LinearConstraint::LinearConstraint(std::string name, std::string block,
                                   Eigen::SparseMatrix<double> a, Eigen::VectorXd lower,
                                   Eigen::VectorXd upper)
    : LinearConstraint(std::move(name), std::vector<std::string>{std::move(block)},
                       std::vector<Eigen::SparseMatrix<double>>{std::move(a)}, std::move(lower),
                       std::move(upper)) {}

int LinearConstraint::expected_size(int k) const {
  return static_cast<int>(a_.at(static_cast<std::size_t>(k)).cols());
}

void LinearConstraint::evaluate(Blocks x, Eigen::Ref<Eigen::VectorXd> g) const {
  g.setZero();
  for (std::size_t k = 0; k < a_.size(); ++k) g += a_[k] * x[k];
}

std::vector<Nonzero> LinearConstraint::sparsity(int k) const {
  const auto& a = a_.at(static_cast<std::size_t>(k));
  std::vector<Nonzero> pattern;
  pattern.reserve(static_cast<std::size_t>(a.nonZeros()));
  for (Eigen::Index col = 0; col < a.outerSize(); ++col)
    for (Eigen::SparseMatrix<double>::InnerIterator it(a, col); it; ++it)
      pattern.push_back({static_cast<int>(it.row()), static_cast<int>(it.col())});
  return pattern;
}

void LinearConstraint::jacobian(Blocks /*x*/, int k, Eigen::Ref<Eigen::VectorXd> values) const {
  const auto& a = a_.at(static_cast<std::size_t>(k));
  values = Eigen::Map<const Eigen::VectorXd>(a.valuePtr(), a.nonZeros());  // same order as sparsity
}

LinearCost::LinearCost(std::string name, std::string block, Eigen::VectorXd c)
    : CostTerm(std::move(name), {std::move(block)}), c_(std::move(c)) {}

int LinearCost::expected_size(int /*k*/) const { return static_cast<int>(c_.size()); }

double LinearCost::evaluate(Blocks x) const { return c_.dot(x[0]); }

void LinearCost::gradient(Blocks /*x*/, int /*k*/, Eigen::Ref<Eigen::VectorXd> grad) const {
  grad = c_;
}

}  // namespace mast::solvers
