#include "mast/common/assert.hpp"

#include <algorithm>
#include <string_view>

namespace mast::common {

void internal_error(const char* file, int line, const char* condition, const std::string& what) {
  // The path from the top folder of the tree on (e.g. "dynamics/traffic/influence_graphs.cpp").
  std::string_view path(file);
  std::size_t first = std::string_view::npos;
  for (const char* top : {"/common/", "/dynamics/", "/solvers/", "/problems/", "/fitting/", "/experiments/", "/tests/"})
    first = std::min(first, path.find(top));
  if (first != std::string_view::npos) path.remove_prefix(first + 1);
  throw InternalError("internal error (a bug in mast, please report it) at " + std::string(path) + ":" +
                      std::to_string(line) + ": " + what + " [" + condition + " failed]");
}

}  // namespace mast::common
