#pragma once
// Residual blocks whose Jacobians come from the same templated model code that computes the
// residuals (forward-mode automatic differentiation, as solvers/nlp/autodiff.hpp does for NLP
// blocks), or from a function the caller writes (checked by the derivative checker through
// LeastSquaresProblem::to_nlp).
//
//   struct Exponential {  // r_i = x0 exp(x1 t_i) - y_i
//     std::vector<double> t, y;
//     template <class T>
//     void operator()(const std::vector<mast::solvers::Vec<T>>& x, mast::solvers::Vec<T>& r) const {
//       for (std::size_t i = 0; i < t.size(); ++i) r[i] = x[0][0] * exp(x[0][1] * t[i]) - y[i];
//     }
//   };
//   problem.add_residuals(autodiff_residuals("fit", {{"p", 2}}, n, Exponential{t, y}));
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "mast/solvers/least_squares/least_squares_problem.hpp"
#include "mast/solvers/nlp/autodiff.hpp"

namespace mast::solvers {

template <class F>
class AutoDiffResiduals final : public ResidualBlock {
 public:
  AutoDiffResiduals(std::string name, std::vector<BlockRef> touched, int rows, F f)
      : ResidualBlock(std::move(name), detail::names_of(touched), rows), f_(std::move(f)) {
    for (const BlockRef& b : touched) sizes_.push_back(b.size);
  }

  void evaluate(Blocks x, Eigen::Ref<Eigen::VectorXd> r,
                std::vector<Eigen::MatrixXd>* jacobians) const override {
    detail::check_block_sizes("residual block '" + name() + "'", sizes_, x);
    {
      const auto xv = detail::copy_blocks<double>(x);
      Vec<double> out = Vec<double>::Zero(rows());
      f_(xv, out);
      check_rows(out.size());
      r = out;
    }
    if (jacobians == nullptr) return;
    for (std::size_t k = 0; k < x.size(); ++k) {
      const auto xa = detail::seed_block(x, static_cast<int>(k));
      Vec<AutoDiff> out(rows());
      for (Eigen::Index i = 0; i < out.size(); ++i) out[i] = detail::zero_like(x, static_cast<int>(k));
      f_(xa, out);
      check_rows(out.size());
      Eigen::MatrixXd& J = (*jacobians)[k];
      for (Eigen::Index i = 0; i < out.size(); ++i)
        for (Eigen::Index j = 0; j < J.cols(); ++j) J(i, j) = detail::derivative(out[i], static_cast<int>(j));
    }
  }

 private:
  void check_rows(Eigen::Index n) const {
    if (n != rows())
      throw std::invalid_argument("residual block '" + name() + "' returned " + std::to_string(n) +
                                  " residuals, declared " + std::to_string(rows()));
  }
  F f_;
  std::vector<int> sizes_;
};

/// A residual block from a templated functor (see above); `touched` names the parameter blocks
/// in the order the functor receives them, with their sizes.
template <class F>
std::shared_ptr<const ResidualBlock> autodiff_residuals(std::string name, std::vector<BlockRef> touched,
                                                        int rows, F f) {
  return std::make_shared<AutoDiffResiduals<F>>(std::move(name), std::move(touched), rows, std::move(f));
}

/// Residuals and Jacobians computed by the caller: f(x, r, jacobians) as ResidualBlock::evaluate.
using ResidualFunction =
    std::function<void(Blocks x, Eigen::Ref<Eigen::VectorXd> r, std::vector<Eigen::MatrixXd>* jacobians)>;
std::shared_ptr<const ResidualBlock> function_residuals(std::string name, std::vector<std::string> touched,
                                                        int rows, ResidualFunction f);

}  // namespace mast::solvers
