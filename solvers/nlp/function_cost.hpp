#pragma once
// A cost term given as a function of one variable block, for objectives that come out of a
// simulation (worst-case leader, unstable switching). Meant for derivative-free back-ends; the
// gradient a CostTerm must offer is a central difference with step 1e-7 max(1, |x_j|), correct
// wherever the function is differentiable.
#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <utility>

#include "mast/solvers/nlp/blocks.hpp"

namespace mast::solvers {

class FunctionCost : public CostTerm {
 public:
  using Function = std::function<double(const Eigen::VectorXd&)>;

  FunctionCost(std::string name, std::string block, Function f)
      : CostTerm(std::move(name), {std::move(block)}), f_(std::move(f)) {}

  double evaluate(Blocks x) const override { return f_(x[0]); }

  void gradient(Blocks x, int, Eigen::Ref<Eigen::VectorXd> grad) const override {
    Eigen::VectorXd u = x[0];
    for (Eigen::Index j = 0; j < u.size(); ++j) {
      const double keep = u(j), h = 1e-7 * std::max(1.0, std::abs(keep));
      u(j) = keep + h;
      const double up = f_(u);
      u(j) = keep - h;
      const double down = f_(u);
      u(j) = keep;
      grad(j) = (up - down) / (2 * h);
    }
  }

 private:
  Function f_;
};

}  // namespace mast::solvers
