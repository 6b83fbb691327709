#pragma once
// An input signal that is constant between switch times: u(t) = values[k] on [t_k, t_{k+1}),
// with t_0 = 0 and t_{m+1} = +infinity, so the last value holds for ever. Used for leader
// inputs (thesis 5.2: any measurable u_0 with |u_0| <= beta_0; the piecewise-constant ones are
// dense in that set and are what a sampled leader can produce).
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace mast::dynamics {

struct PiecewiseConstantInput {
  std::vector<double> switch_times;  // s, strictly increasing, > 0
  std::vector<double> values;        // size switch_times.size() + 1, in the signal's unit

  /// Value at time t >= 0 (right-continuous: at a switch time the new value applies).
  double at(double t) const {
    std::size_t k = 0;
    while (k < switch_times.size() && t >= switch_times[k]) ++k;
    return values[k];
  }

  /// The constant u everywhere.
  static PiecewiseConstantInput constant(double u) { return {{}, {u}}; }

  /// Throws std::invalid_argument naming `what`, the index and the value when sizes disagree,
  /// a time is not finite, not > 0 or not increasing, or |value| > bound (bound >= 0).
  void validate(const std::string& what, double bound) const {
    if (values.size() != switch_times.size() + 1)
      throw std::invalid_argument(what + ": " + std::to_string(values.size()) + " values for " +
                                  std::to_string(switch_times.size()) +
                                  " switch times (need one more value than switch times)");
    for (std::size_t k = 0; k < switch_times.size(); ++k) {
      const double t = switch_times[k];
      if (!std::isfinite(t) || t <= 0 || (k > 0 && t <= switch_times[k - 1]))
        throw std::invalid_argument(what + ": switch time " + std::to_string(k) + " = " +
                                    std::to_string(t) +
                                    " s must be finite, > 0 and greater than the previous one");
    }
    for (std::size_t k = 0; k < values.size(); ++k)
      if (!std::isfinite(values[k]) || std::abs(values[k]) > bound)
        throw std::invalid_argument(what + ": value " + std::to_string(k) + " = " +
                                    std::to_string(values[k]) + " exceeds the bound " +
                                    std::to_string(bound) + " in magnitude");
  }
};

}  // namespace mast::dynamics
