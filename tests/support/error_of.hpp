#pragma once
// Runs f, expects std::invalid_argument, and returns its message ("<no exception>" or
// "<other exception>" otherwise), so tests can check what a bad input's error names.
#include <stdexcept>
#include <string>

namespace mast::testing {

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  } catch (...) {
    return "<other exception>";
  }
  return "<no exception>";
}

}  // namespace mast::testing
