#pragma once
// Number of random cases for property tests: MAST_PROPERTY_CASES (CI sets more), default 200.
// Expensive tests read their own variable (e.g. MAST_COLLOCATION_CASES) with its own default.
#include <cstdlib>
#include <string>

namespace mast::testing {

inline int property_cases(const char* variable, int fallback) {
  const char* env = std::getenv(variable);
  if (env == nullptr || *env == '\0') return fallback;
  try {
    const int n = std::stoi(env);
    return n > 0 ? n : fallback;
  } catch (...) {
    return fallback;
  }
}

inline int property_cases(int fallback = 200) {
  return property_cases("MAST_PROPERTY_CASES", fallback);
}

}  // namespace mast::testing
