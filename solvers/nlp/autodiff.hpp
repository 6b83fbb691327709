#pragma once
// Constraints and costs whose exact first derivatives come from the same templated code that
// computes their values: the functor runs once with double and once with AutoDiffScalar.
//
//   struct Circle {  // g(x) = x0^2 + x1^2
//     template <class T>
//     void operator()(const std::vector<mast::solvers::Vec<T>>& x, mast::solvers::Vec<T>& g) const {
//       g[0] = x[0][0] * x[0][0] + x[0][1] * x[0][1];
//     }
//   };
//   problem.add_constraint(autodiff_constraint("circle", {{"x", 2}}, lo, hi, Circle{}));
//
// A cost functor instead returns T: template <class T> T operator()(const std::vector<Vec<T>>&).
// Write constants as double literals (2.0 * x), not T(2.0): a T built from a bare double has no
// derivative vector, which Eigen's AutoDiffScalar cannot combine inside expressions.
#include "mast/solvers/nlp/blocks.hpp"

// Eigen/Core must precede the unsupported module, which does not include it itself.
#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace mast::solvers {

template <class T>
using Vec = Eigen::Matrix<T, Eigen::Dynamic, 1>;
using AutoDiff = Eigen::AutoDiffScalar<Eigen::VectorXd>;

/// A touched variable block and the size the functor expects it to have.
struct BlockRef {
  std::string name;
  int size = 0;
};

namespace detail {

inline std::vector<std::string> names_of(const std::vector<BlockRef>& blocks) {
  std::vector<std::string> names;
  for (const BlockRef& b : blocks) names.push_back(b.name);
  return names;
}

template <class T>
std::vector<Vec<T>> copy_blocks(Blocks x) {
  std::vector<Vec<T>> out(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) out[i] = x[i].template cast<T>();
  return out;
}

// Block k seeded with the identity, every other block with zero derivatives of the same length.
// Empty derivative vectors would be cheaper for the passive blocks, but Eigen 3.4 cannot mix an
// empty derivative inside an expression (e.g. b0 + 2.0 * a1) with a sized one: it asserts in
// debug builds and silently drops the derivative in release builds.
inline std::vector<Vec<AutoDiff>> seed_block(Blocks x, int k) {
  const Eigen::Index nk = x[static_cast<std::size_t>(k)].size();
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(nk);
  std::vector<Vec<AutoDiff>> out(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    out[i].resize(x[i].size());
    for (Eigen::Index j = 0; j < x[i].size(); ++j)
      out[i][j] = static_cast<int>(i) == k ? AutoDiff(x[i][j], nk, j) : AutoDiff(x[i][j], zero);
  }
  return out;
}

// A zero with sized zero derivatives, for outputs the functor accumulates into.
inline AutoDiff zero_like(Blocks x, int k) {
  return AutoDiff(0.0, Eigen::VectorXd::Zero(x[static_cast<std::size_t>(k)].size()));
}

// Derivative of an output w.r.t. entry col; an output the functor set to a constant carries
// no derivative vector at all, which means zero.
inline double derivative(const AutoDiff& y, int col) {
  return y.derivatives().size() > col ? y.derivatives()[col] : 0.0;
}

void check_block_sizes(const std::string& owner, const std::vector<int>& sizes, Blocks x);

}  // namespace detail

template <class F>
class AutoDiffConstraint final : public ConstraintBlock {
 public:
  /// sparsity: one pattern per touched block, or empty for dense blocks. A pattern must cover
  /// every entry the formula can make nonzero; entries outside it are dropped (and flagged by
  /// the derivative checker).
  AutoDiffConstraint(std::string name, std::vector<BlockRef> touched, Eigen::VectorXd lower,
                     Eigen::VectorXd upper, F f = F{},
                     std::vector<std::vector<Nonzero>> sparsity = {})
      : ConstraintBlock(std::move(name), detail::names_of(touched), std::move(lower),
                        std::move(upper)),
        f_(std::move(f)),
        sparsity_(std::move(sparsity)) {
    for (const BlockRef& b : touched) sizes_.push_back(b.size);
    if (sparsity_.empty()) {
      for (const int size : sizes_) sparsity_.push_back(dense_pattern(rows(), size));
    } else if (sparsity_.size() != sizes_.size()) {
      throw std::invalid_argument("constraint block '" + this->name() + "' gives " +
                                  std::to_string(sparsity_.size()) + " sparsity patterns for " +
                                  std::to_string(sizes_.size()) + " touched blocks");
    }
  }

  int expected_size(int k) const override { return sizes_.at(static_cast<std::size_t>(k)); }

  void evaluate(Blocks x, Eigen::Ref<Eigen::VectorXd> g) const override {
    detail::check_block_sizes("constraint block '" + name() + "'", sizes_, x);
    const auto xv = detail::copy_blocks<double>(x);
    Vec<double> out = Vec<double>::Zero(rows());
    f_(xv, out);
    check_rows(out.size());
    g = out;
  }

  std::vector<Nonzero> sparsity(int k) const override {
    return sparsity_.at(static_cast<std::size_t>(k));
  }

  void jacobian(Blocks x, int k, Eigen::Ref<Eigen::VectorXd> values) const override {
    detail::check_block_sizes("constraint block '" + name() + "'", sizes_, x);
    const auto xv = detail::seed_block(x, k);
    Vec<AutoDiff> out = Vec<AutoDiff>::Constant(rows(), detail::zero_like(x, k));
    f_(xv, out);
    check_rows(out.size());
    const auto& pattern = sparsity_[static_cast<std::size_t>(k)];
    for (std::size_t e = 0; e < pattern.size(); ++e)
      values[static_cast<Eigen::Index>(e)] =
          detail::derivative(out[pattern[e].row], pattern[e].col);
  }

 private:
  void check_rows(Eigen::Index got) const {
    if (got != rows())
      throw std::runtime_error("constraint block '" + name() + "' produced " + std::to_string(got) +
                               " rows; it declares " + std::to_string(rows()));
  }

  F f_;
  std::vector<int> sizes_;
  std::vector<std::vector<Nonzero>> sparsity_;
};

template <class F>
class AutoDiffCost final : public CostTerm {
 public:
  AutoDiffCost(std::string name, std::vector<BlockRef> touched, F f = F{})
      : CostTerm(std::move(name), detail::names_of(touched)), f_(std::move(f)) {
    for (const BlockRef& b : touched) sizes_.push_back(b.size);
  }

  int expected_size(int k) const override { return sizes_.at(static_cast<std::size_t>(k)); }

  double evaluate(Blocks x) const override {
    detail::check_block_sizes("cost term '" + name() + "'", sizes_, x);
    return f_(detail::copy_blocks<double>(x));
  }

  void gradient(Blocks x, int k, Eigen::Ref<Eigen::VectorXd> grad) const override {
    detail::check_block_sizes("cost term '" + name() + "'", sizes_, x);
    const AutoDiff y = f_(detail::seed_block(x, k));
    for (Eigen::Index j = 0; j < grad.size(); ++j)
      grad[j] = detail::derivative(y, static_cast<int>(j));
  }

 private:
  F f_;
  std::vector<int> sizes_;
};

template <class F>
std::shared_ptr<AutoDiffConstraint<F>> autodiff_constraint(
    std::string name, std::vector<BlockRef> touched, Eigen::VectorXd lower, Eigen::VectorXd upper,
    F f, std::vector<std::vector<Nonzero>> sparsity = {}) {
  return std::make_shared<AutoDiffConstraint<F>>(std::move(name), std::move(touched),
                                                 std::move(lower), std::move(upper), std::move(f),
                                                 std::move(sparsity));
}

template <class F>
std::shared_ptr<AutoDiffCost<F>> autodiff_cost(std::string name, std::vector<BlockRef> touched,
                                               F f) {
  return std::make_shared<AutoDiffCost<F>>(std::move(name), std::move(touched), std::move(f));
}

}  // namespace mast::solvers
