#pragma once
// The plain value of a scalar: itself for double/float, .value() (recursively) for
// Eigen::AutoDiffScalar. Step-size control, error norms and event tests work on values, so the
// integrators also run on differentiated states without differentiating their own decisions.
#include <Eigen/Core>
#include <cmath>

namespace mast::dynamics {

template <class T>
constexpr auto value_of(const T& x) {
  if constexpr (requires { x.value(); }) {
    return value_of(x.value());
  } else {
    return x;
  }
}

/// True when every component's value is finite.
template <class State>
bool all_finite(const State& x) {
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    if (!std::isfinite(static_cast<double>(value_of(x[i])))) return false;
  }
  return true;
}

}  // namespace mast::dynamics
