#pragma once
// The continuous extension of one accepted Dormand-Prince step: the state at any t in the step
// without new calls of f. Used for sampling, event location and Solution-independent replay.
#include "mast/dynamics/integrators/dormand_prince_tableau.hpp"

namespace mast::dynamics {

template <class State>
struct DenseStep {
  double t0 = 0, h = 0;  // the step covers [t0, t0 + h]
  State r1, r2, r3, r4, r5;

  /// From the step's start x0, end x1, its stages k1, k3..k7 (k7 = f(t0 + h, x1)).
  static DenseStep make(double t0, double h, const State& x0, const State& x1, const State& k1,
                        const State& k3, const State& k4, const State& k5, const State& k6,
                        const State& k7) {
    using namespace dopri5;
    DenseStep s;
    s.t0 = t0;
    s.h = h;
    s.r1 = x0;
    s.r2 = x1 - x0;
    s.r3 = h * k1 - s.r2;
    s.r4 = s.r2 - h * k7 - s.r3;
    s.r5 = h * (d1 * k1 + d3 * k3 + d4 * k4 + d5 * k5 + d6 * k6 + d7 * k7);
    return s;
  }

  double t1() const { return t0 + h; }

  State operator()(double t) const {
    const double th = (t - t0) / h, th1 = 1 - th;
    return State(r1 + th * (r2 + th1 * (r3 + th * (r4 + th1 * r5))));
  }
};

}  // namespace mast::dynamics
