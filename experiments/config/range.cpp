#include "mast/experiments/config/range.hpp"

#include <cmath>
#include <sstream>

namespace mast::experiments {

bool Range::contains(double v) const {
  if (!std::isfinite(v)) return false;  // configs never accept nan or inf
  const bool lo_ok = min_inclusive ? v >= min : v > min;
  const bool hi_ok = max_inclusive ? v <= max : v < max;
  return lo_ok && hi_ok;
}

std::string Range::describe() const {
  std::ostringstream out;
  out.precision(12);
  const bool has_min = std::isfinite(min), has_max = std::isfinite(max);
  if (has_min && has_max) {
    out << "must be in " << (min_inclusive ? "[" : "(") << min << ", " << max
        << (max_inclusive ? "]" : ")");
  } else if (has_min) {
    out << "must be " << (min_inclusive ? ">= " : "> ") << min;
  } else if (has_max) {
    out << "must be " << (max_inclusive ? "<= " : "< ") << max;
  } else {
    out << "must be finite";
  }
  return out.str();
}

}  // namespace mast::experiments
