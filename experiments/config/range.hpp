#pragma once
// Admissible intervals for numeric config values, with the wording used in error messages.
#include <limits>
#include <string>

namespace mast::experiments {

struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_inclusive = true;
  bool max_inclusive = true;

  static Range any() { return {}; }
  static Range positive() { return {0.0, std::numeric_limits<double>::infinity(), false, true}; }
  static Range non_negative() { return {0.0, std::numeric_limits<double>::infinity(), true, true}; }
  static Range at_least(double lo) { return {lo, std::numeric_limits<double>::infinity(), true, true}; }
  static Range between(double lo, double hi) { return {lo, hi, true, true}; }

  bool contains(double v) const;
  /// "must be > 0", "must be in [1, 100]", ...
  std::string describe() const;
};

}  // namespace mast::experiments
