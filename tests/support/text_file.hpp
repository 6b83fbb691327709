#pragma once
// Whole-file reads for tests that compare or edit configs and outputs.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace mast::testing {

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace mast::testing
