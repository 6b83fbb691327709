#include "mast/solvers/nlp/blocks.hpp"

#include <utility>

namespace mast::solvers {

VariableBlock variables(std::string name, Eigen::VectorXd initial, double lower, double upper) {
  const Eigen::Index n = initial.size();
  return VariableBlock{std::move(name), Eigen::VectorXd::Constant(n, lower),
                       Eigen::VectorXd::Constant(n, upper), std::move(initial)};
}

ConstraintBlock::ConstraintBlock(std::string name, std::vector<std::string> touched,
                                 Eigen::VectorXd lower, Eigen::VectorXd upper)
    : name_(std::move(name)),
      touched_(std::move(touched)),
      lower_(std::move(lower)),
      upper_(std::move(upper)) {}

CostTerm::CostTerm(std::string name, std::vector<std::string> touched)
    : name_(std::move(name)), touched_(std::move(touched)) {}

std::vector<Nonzero> dense_pattern(int rows, int cols) {
  std::vector<Nonzero> pattern;
  pattern.reserve(static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols > 0 ? cols : 0));
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) pattern.push_back({r, c});
  }
  return pattern;
}

}  // namespace mast::solvers
