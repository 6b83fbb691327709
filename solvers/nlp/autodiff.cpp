#include "mast/solvers/nlp/autodiff.hpp"

namespace mast::solvers::detail {

void check_block_sizes(const std::string& owner, const std::vector<int>& sizes, Blocks x) {
  if (x.size() != sizes.size())
    throw std::invalid_argument(owner + " received " + std::to_string(x.size()) +
                                " variable blocks; it touches " + std::to_string(sizes.size()));
  for (std::size_t k = 0; k < sizes.size(); ++k) {
    if (x[k].size() != sizes[k])
      throw std::invalid_argument(owner + ": touched block #" + std::to_string(k) + " has " +
                                  std::to_string(x[k].size()) + " entries; it expects " +
                                  std::to_string(sizes[k]));
  }
}

}  // namespace mast::solvers::detail
