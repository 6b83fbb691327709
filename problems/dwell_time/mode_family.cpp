#include "mast/problems/dwell_time/mode_family.hpp"

#include <stdexcept>

#include "mast/problems/dwell_time/morse_bound.hpp"

namespace mast::problems {

ModeFamily mode_family(std::vector<Eigen::MatrixXd> modes, std::vector<std::string> names) {
  if (modes.empty()) throw std::invalid_argument("dwell time: the family has no modes");
  names.resize(modes.size());
  for (std::size_t s = 0; s < modes.size(); ++s) {
    if (names[s].empty()) names[s] = "mode " + std::to_string(s + 1);
    require_hurwitz(modes[s], names[s]);
    if (modes[s].rows() != modes[0].rows()) {
      throw std::invalid_argument(names[s] + " is " + std::to_string(modes[s].rows()) + "x" +
                                  std::to_string(modes[s].cols()) + "; every mode must have the size of " +
                                  names[0] + ", " + std::to_string(modes[0].rows()) + "x" +
                                  std::to_string(modes[0].cols()));
    }
  }
  ModeFamily f;
  f.modes = std::move(modes);
  f.names = std::move(names);
  return f;
}

}  // namespace mast::problems
