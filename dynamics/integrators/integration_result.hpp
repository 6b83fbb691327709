#pragma once
// What every integrator returns, and the switching-function events it can locate.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace mast::dynamics {

enum class EventDirection { rising, falling, any };

/// A scalar switching function g(t, x); an event is a sign change of g along the solution.
/// A start with g(t0, x0) == 0 is not an event: only crossings after t0 are.
template <class State, class Real = double>
struct Event {
  std::function<Real(Real, const State&)> g;
  EventDirection direction = EventDirection::any;
  bool terminal = false;  // stop the integration at the first such crossing
};

template <class State, class Real = double>
struct EventHit {
  std::size_t event = 0;  // index into the events passed to integrate
  Real t{};
  State x;
  bool rising = false;  // g went from negative to non-negative
};

enum class IntegrationStatus {
  completed,          // reached t1
  terminal_event,     // stopped at a terminal event
  max_steps_reached,  // options.max_steps step attempts before t1
  step_size_underflow,
  non_finite_state,  // f or the state became inf/nan
};

template <class State, class Real = double>
struct Solution {
  std::vector<Real> t;   // output times (steps or requested samples, see the options)
  std::vector<State> x;  // states at those times
  std::vector<EventHit<State, Real>> events;  // in time order
  IntegrationStatus status = IntegrationStatus::completed;
  std::string message;  // why it stopped, when that is not `completed`
  Real t_final{};       // where the integration ended (t1, an event time, or the failure time)
  State x_final;
  long steps = 0;        // accepted steps
  long rejected = 0;     // rejected step attempts
  long evaluations = 0;  // calls of f

  bool ok() const {
    return status == IntegrationStatus::completed || status == IntegrationStatus::terminal_event;
  }
};

inline const char* to_string(IntegrationStatus status) {
  switch (status) {
    case IntegrationStatus::completed:
      return "completed";
    case IntegrationStatus::terminal_event:
      return "terminal_event";
    case IntegrationStatus::max_steps_reached:
      return "max_steps_reached";
    case IntegrationStatus::step_size_underflow:
      return "step_size_underflow";
    case IntegrationStatus::non_finite_state:
      return "non_finite_state";
  }
  return "unknown";
}

/// Whether g went from g_old to g_new across zero in the requested direction. A start exactly at
/// zero does not count, so an event that ended one step is not found again at the next.
inline bool crosses(double g_old, double g_new, EventDirection direction) {
  const bool rising = g_old < 0 && g_new >= 0;
  const bool falling = g_old > 0 && g_new <= 0;
  switch (direction) {
    case EventDirection::rising:
      return rising;
    case EventDirection::falling:
      return falling;
    case EventDirection::any:
      return rising || falling;
  }
  return false;
}

}  // namespace mast::dynamics
