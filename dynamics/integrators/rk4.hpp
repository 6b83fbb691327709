#pragma once
// Classical fixed-step Runge-Kutta 4. Generic in the time type and the state type (fixed or
// dynamic Eigen vectors of double or Eigen::AutoDiffScalar), so derivatives of a simulated end
// state with respect to initial conditions or parameters come from the same code.
#include <Eigen/Core>
#include <sstream>
#include <stdexcept>

#include "mast/dynamics/integrators/integration_result.hpp"

namespace mast::dynamics {

/// One RK4 step of x' = f(t, x) from (t, x) with step h.
template <class F, class Time, class State>
State rk4_step(F&& f, const Time& t, const State& x, const Time& h) {
  const Time half = h / 2;
  const State k1 = f(t, x);
  const State k2 = f(Time(t + half), State(x + half * k1));
  const State k3 = f(Time(t + half), State(x + half * k2));
  const State k4 = f(Time(t + h), State(x + h * k3));
  return State(x + (h / 6) * (k1 + k2 + k2 + k3 + k3 + k4));
}

/// Preallocated stages of rk4_step_into, sized to the state: a large state (a traffic scene) is
/// too big to allocate four times per step.
template <class State>
struct Rk4Stages {
  explicit Rk4Stages(Eigen::Index n) : k1(n), k2(n), k3(n), k4(n), stage(n) {}
  State k1, k2, k3, k4, stage;
};

/// One RK4 step of x' = f(t, x) in place, with f(t, x, dx) writing x' into dx.
template <class F, class State>
void rk4_step_into(F&& f, double t, State& x, double h, Rk4Stages<State>& w) {
  f(t, x, w.k1);
  w.stage = x + (h / 2) * w.k1;
  f(t + h / 2, w.stage, w.k2);
  w.stage = x + (h / 2) * w.k2;
  f(t + h / 2, w.stage, w.k3);
  w.stage = x + h * w.k3;
  f(t + h, w.stage, w.k4);
  x += (h / 6) * (w.k1 + 2 * w.k2 + 2 * w.k3 + w.k4);
}

/// The state at t1 after `steps` equal RK4 steps from (t0, x0). No allocation beyond State's.
template <class F, class Time, class State>
State rk4_final_state(F&& f, const Time& t0, const State& x0, const Time& t1, long steps) {
  if (steps < 1) throw std::invalid_argument("rk4: steps must be >= 1");
  const Time h = (t1 - t0) / static_cast<double>(steps);
  State x = x0;
  for (long i = 0; i < steps; ++i) x = rk4_step(f, Time(t0 + static_cast<double>(i) * h), x, h);
  return x;
}

struct Rk4Options {
  long steps = 100;        // equal steps over [t0, t1]
  bool save_steps = true;  // keep every step in Solution::t/x (else only t0 and t1)
};

/// integrate(f, t0, x0, t1, Rk4Options) -> Solution: fixed-step RK4 from t0 to t1.
template <class F, class Time, class XDerived, class State = typename XDerived::PlainObject>
Solution<State, Time> integrate(F&& f, const Time& t0, const Eigen::MatrixBase<XDerived>& x0,
                                const Time& t1, const Rk4Options& options) {
  if (options.steps < 1) {
    std::ostringstream msg;
    msg << "rk4: steps = " << options.steps << " must be >= 1";
    throw std::invalid_argument(msg.str());
  }
  Solution<State, Time> out;
  const Time h = (t1 - t0) / static_cast<double>(options.steps);
  State x = x0;
  out.t.push_back(t0);
  out.x.push_back(x);
  for (long i = 0; i < options.steps; ++i) {
    const Time t = t0 + static_cast<double>(i) * h;
    x = rk4_step(f, t, x, h);
    if (options.save_steps || i + 1 == options.steps) {
      out.t.push_back(i + 1 == options.steps ? t1 : Time(t + h));
      out.x.push_back(x);
    }
  }
  out.steps = options.steps;
  out.evaluations = 4 * options.steps;
  out.t_final = t1;
  out.x_final = x;
  return out;
}

}  // namespace mast::dynamics
