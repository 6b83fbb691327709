#pragma once
// Adaptive Dormand-Prince 5(4) with a PI step-size controller, dense output and event location.
//   integrate(f, t0, x0, t1, DormandPrinceOptions{...}, events, observer) -> Solution
// f(t, x) returns dx/dt as a State (any Eigen column vector; double or AutoDiffScalar entries:
// error control and events use the values). Events are located on the dense output of the step
// in which g changes sign, with Brent's method, to options.event_time_tolerance.
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include "mast/dynamics/integrators/dense_output.hpp"
#include "mast/dynamics/integrators/integration_result.hpp"
#include "mast/dynamics/integrators/root_finding.hpp"
#include "mast/dynamics/integrators/scalar_value.hpp"

namespace mast::dynamics {

struct DormandPrinceOptions {
  double rtol = 1e-8;       // relative tolerance per component
  double atol = 1e-10;      // absolute tolerance per component (state units)
  double initial_step = 0;  // s; 0: chosen from the local derivatives (Hairer's rule)
  double max_step = std::numeric_limits<double>::infinity();  // s
  long max_steps = 100000;  // step attempts (accepted + rejected) before giving up
  // PI controller h_new = h * safety * err^-(1/5 - 0.75 beta) * err_prev^beta (Hairer's DOPRI5).
  double safety = 0.9, min_factor = 0.2, max_factor = 10.0, pi_beta = 0.04;
  double event_time_tolerance = 1e-12;  // s, width of the final bracket of an event time
  // Output. With sample_times or sample_interval > 0 the solution holds those samples (from the
  // dense output); otherwise every accepted step when save_steps. include_endpoints adds t0 and
  // the final time in either case.
  std::vector<double> sample_times;  // increasing; those in [t0, t_final] are output
  double sample_interval = 0;        // s; samples at sample_origin + k * sample_interval
  double sample_origin = 0;          // s
  bool save_steps = true;
  bool include_endpoints = true;
};

namespace detail {

inline void check_options(const DormandPrinceOptions& o, double t0, double t1) {
  auto fail = [](const char* name, double value, const char* limit) {
    std::ostringstream msg;
    msg << "Dormand-Prince: " << name << " = " << value << " must be " << limit;
    throw std::invalid_argument(msg.str());
  };
  if (!(o.rtol > 0) || !std::isfinite(o.rtol)) fail("rtol", o.rtol, "finite and > 0");
  if (!(o.atol > 0) || !std::isfinite(o.atol)) fail("atol", o.atol, "finite and > 0");
  if (!(o.initial_step >= 0)) fail("initial_step", o.initial_step, ">= 0");
  if (!(o.max_step > 0)) fail("max_step", o.max_step, "> 0");
  if (o.max_steps < 1) fail("max_steps", static_cast<double>(o.max_steps), ">= 1");
  if (!(o.event_time_tolerance > 0)) fail("event_time_tolerance", o.event_time_tolerance, "> 0");
  if (!(o.sample_interval >= 0)) fail("sample_interval", o.sample_interval, ">= 0");
  if (!std::isfinite(t0)) fail("t0", t0, "finite");
  if (!std::isfinite(t1) || !(t1 >= t0)) fail("t1", t1, "finite and >= t0 (forward in time)");
  if (!std::is_sorted(o.sample_times.begin(), o.sample_times.end()))
    throw std::invalid_argument("Dormand-Prince: sample_times must be increasing");
}

/// Walks the requested sample times (explicit list or grid) that are >= t0.
class SampleCursor {
 public:
  SampleCursor(const DormandPrinceOptions& o, double t0) : o_(o) {
    if (!o.sample_times.empty()) {
      index_ = std::lower_bound(o.sample_times.begin(), o.sample_times.end(), t0) -
               o.sample_times.begin();
    } else if (o.sample_interval > 0) {
      index_ = static_cast<long>(std::ceil((t0 - o.sample_origin) / o.sample_interval));
      while (grid(index_) < t0) ++index_;
      while (index_ > 0 && grid(index_ - 1) >= t0) --index_;
    }
  }
  bool active() const { return !o_.sample_times.empty() || o_.sample_interval > 0; }
  bool has_next() const {
    return o_.sample_times.empty() ? o_.sample_interval > 0
                                   : index_ < static_cast<long>(o_.sample_times.size());
  }
  double next() const { return o_.sample_times.empty() ? grid(index_) : o_.sample_times[index_]; }
  void advance() { ++index_; }

 private:
  double grid(long k) const {
    return o_.sample_origin + static_cast<double>(k) * o_.sample_interval;
  }
  const DormandPrinceOptions& o_;
  long index_ = 0;
};

/// RMS over components of e_i / (atol + rtol * max(|x_i|, |y_i|)).
template <class State>
double error_norm(const State& e, const State& x, const State& y, double atol, double rtol) {
  double sum = 0;
  for (Eigen::Index i = 0; i < e.size(); ++i) {
    const double scale = atol + rtol * std::max(std::abs(static_cast<double>(value_of(x[i]))),
                                                std::abs(static_cast<double>(value_of(y[i]))));
    const double r = static_cast<double>(value_of(e[i])) / scale;
    sum += r * r;
  }
  return e.size() > 0 ? std::sqrt(sum / static_cast<double>(e.size())) : 0.0;
}

/// Hairer's starting step: |h| ~ 0.01 |x|/|f|, refined with one Euler step's change in f.
template <class F, class State>
double initial_step(F& f, double t0, const State& x0, const State& f0, double t1,
                    const DormandPrinceOptions& o, long& evaluations) {
  const State zero = State(x0 - x0);
  const double dnf = error_norm(f0, zero, x0, o.atol, o.rtol);
  const double dny = error_norm(x0, zero, x0, o.atol, o.rtol);
  double h = (dnf <= 1e-10 || dny <= 1e-10) ? 1e-6 : 0.01 * dny / dnf;
  h = std::min({h, o.max_step, t1 - t0});
  const State x1 = State(x0 + h * f0);
  const State f1 = f(t0 + h, x1);
  ++evaluations;
  const double der2 = error_norm(State(f1 - f0), zero, x0, o.atol, o.rtol) / h;
  const double der12 = std::max(std::abs(der2), dnf);
  const double h1 = der12 <= 1e-15 ? std::max(1e-6, h * 1e-3) : std::pow(0.01 / der12, 0.2);
  return std::min({100 * h, h1, o.max_step});
}

}  // namespace detail

/// Integrates x' = f(t, x) from (t0, x0) to t1 (>= t0). Stops early at a terminal event, after
/// max_steps attempts, on step-size underflow or on a non-finite state, each with its status
/// and a message. observer(step) sees the dense output of every accepted step (step.t_end is
/// where the solution ended inside it when a terminal event cut it short).
template <class F, class XDerived, class State = typename XDerived::PlainObject>
Solution<State> integrate(
    F&& f, double t0, const Eigen::MatrixBase<XDerived>& x0_in, double t1,
    const DormandPrinceOptions& options,
    const std::type_identity_t<std::vector<Event<State>>>& events = {},
    const std::type_identity_t<std::function<void(const DenseStep<State>&, double t_end)>>&
        observer = {}) {
  using namespace dopri5;
  const State x0 = x0_in;
  detail::check_options(options, t0, t1);
  constexpr double eps = std::numeric_limits<double>::epsilon();

  Solution<State> out;
  detail::SampleCursor samples(options, t0);
  const bool step_output = !samples.active() && options.save_steps;
  auto emit = [&](double t, const State& x) {
    if (out.t.empty() || t > out.t.back()) {
      out.t.push_back(t);
      out.x.push_back(x);
    }
  };
  // Records how the run ended and hands the solution over (moved out: call it in a return).
  auto finish = [&](IntegrationStatus status, double t, const State& x,
                    std::string message) -> Solution<State> {
    out.status = status;
    out.message = std::move(message);
    out.t_final = t;
    out.x_final = x;
    if (options.include_endpoints || step_output) emit(t, x);
    return std::move(out);
  };

  if (options.include_endpoints || step_output) emit(t0, x0);
  if (samples.active() && samples.has_next() && samples.next() == t0) {
    emit(t0, x0);
    samples.advance();
  }
  if (!all_finite(x0))
    return finish(IntegrationStatus::non_finite_state, t0, x0, "x0 is not finite");

  std::vector<double> g_old(events.size());
  for (std::size_t i = 0; i < events.size(); ++i)
    g_old[i] = static_cast<double>(value_of(events[i].g(t0, x0)));

  double t = t0;
  State x = x0;
  State k1 = f(t, x);
  out.evaluations = 1;
  if (t1 == t0) return finish(IntegrationStatus::completed, t0, x0, "");
  double h = options.initial_step > 0
                 ? std::min(options.initial_step, options.max_step)
                 : detail::initial_step(f, t, x, k1, t1, options, out.evaluations);
  double err_prev = 1e-4;
  bool rejected_last = false;
  const double expo = 0.2 - 0.75 * options.pi_beta;
  std::vector<double> g_new(events.size());

  while (true) {
    if (out.steps + out.rejected >= options.max_steps) {
      std::ostringstream msg;
      msg << "Dormand-Prince: max_steps = " << options.max_steps
          << " step attempts used at t = " << t << " before t1 = " << t1 << " (last step " << h
          << " s); raise max_steps or loosen rtol/atol";
      return finish(IntegrationStatus::max_steps_reached, t, x, msg.str());
    }
    h = std::min(h, options.max_step);
    bool last = false;
    if (t + 1.01 * h >= t1) {  // take the remainder now rather than a sliver later
      h = t1 - t;
      last = true;
    }
    if (h <= 16 * eps * std::abs(t)) {
      if (last) {  // t1 is within rounding of t: one Euler step closes the gap
        x = State(x + h * k1);
        return finish(IntegrationStatus::completed, t1, x, "");
      }
      std::ostringstream msg;
      msg << "Dormand-Prince: step size " << h << " s underflows at t = " << t;
      return finish(IntegrationStatus::step_size_underflow, t, x, msg.str());
    }

    const State k2 = f(t + c2 * h, State(x + h * (a21 * k1)));
    const State k3 = f(t + c3 * h, State(x + h * (a31 * k1 + a32 * k2)));
    const State k4 = f(t + c4 * h, State(x + h * (a41 * k1 + a42 * k2 + a43 * k3)));
    const State k5 = f(t + c5 * h, State(x + h * (a51 * k1 + a52 * k2 + a53 * k3 + a54 * k4)));
    const double t_new = last ? t1 : t + h;
    const State k6 =
        f(t_new, State(x + h * (a61 * k1 + a62 * k2 + a63 * k3 + a64 * k4 + a65 * k5)));
    const State x_new = State(x + h * (b1 * k1 + b3 * k3 + b4 * k4 + b5 * k5 + b6 * k6));
    const State k7 = f(t_new, x_new);
    out.evaluations += 6;
    const State e = State(h * (e1 * k1 + e3 * k3 + e4 * k4 + e5 * k5 + e6 * k6 + e7 * k7));
    const double err = detail::error_norm(e, x, x_new, options.atol, options.rtol);

    if (!std::isfinite(err)) {
      if (!all_finite(x_new) && h > 1e3 * eps * std::max(1.0, std::abs(t))) {
        h *= 0.1;  // a blow-up inside a too-long step; retry shorter before giving up
        ++out.rejected;
        rejected_last = true;
        continue;
      }
      std::ostringstream msg;
      msg << "Dormand-Prince: f or the state is not finite near t = " << t;
      return finish(IntegrationStatus::non_finite_state, t, x, msg.str());
    }

    const double fac_err = std::pow(err, expo);
    if (err > 1) {  // reject and shrink
      h /= std::min(1 / options.min_factor, fac_err / options.safety);
      ++out.rejected;
      rejected_last = true;
      continue;
    }

    // Accepted.
    ++out.steps;
    double fac = fac_err / std::pow(err_prev, options.pi_beta) / options.safety;
    fac = std::clamp(fac, 1 / options.max_factor, 1 / options.min_factor);
    double h_next = h / fac;
    if (rejected_last) h_next = std::min(h_next, h);
    err_prev = std::max(err, 1e-4);
    rejected_last = false;

    const bool need_dense = !events.empty() || samples.active() || static_cast<bool>(observer);
    DenseStep<State> dense;
    if (need_dense) dense = DenseStep<State>::make(t, h, x, x_new, k1, k3, k4, k5, k6, k7);

    // Events: locate every crossing in this step, keep them in time order, stop at a terminal one.
    double t_end = t_new;
    State x_end = x_new;
    bool terminal = false;
    if (!events.empty()) {
      struct Found {
        std::size_t index;
        double t;
        bool rising;
      };
      std::vector<Found> found;
      for (std::size_t i = 0; i < events.size(); ++i) {
        g_new[i] = static_cast<double>(value_of(events[i].g(t_new, x_new)));
        if (!crosses(g_old[i], g_new[i], events[i].direction)) continue;
        auto g_of_t = [&](double s) {
          return static_cast<double>(value_of(events[i].g(s, dense(s))));
        };
        const double root =
            brent_root(g_of_t, t, t_new, g_old[i], g_new[i], options.event_time_tolerance);
        found.push_back({i, root, g_old[i] < 0});
      }
      std::stable_sort(found.begin(), found.end(),
                       [](const Found& a, const Found& b) { return a.t < b.t; });
      for (const Found& hit : found) {
        if (terminal && hit.t > t_end) break;
        const State x_hit = hit.t == t_new ? x_new : dense(hit.t);
        out.events.push_back({hit.index, hit.t, x_hit, hit.rising});
        if (events[hit.index].terminal && !terminal) {
          terminal = true;
          t_end = hit.t;
          x_end = x_hit;
        }
      }
      g_old = g_new;
    }

    if (samples.active()) {
      while (samples.has_next() && samples.next() <= t_end) {
        const double s = samples.next();
        emit(s, s == t_new ? x_new : dense(s));
        samples.advance();
      }
    } else if (step_output) {
      emit(t_end, x_end);
    }
    if (observer) observer(dense, t_end);

    if (terminal)
      return finish(IntegrationStatus::terminal_event, t_end, x_end, "stopped at a terminal event");
    t = t_new;
    x = x_new;
    k1 = k7;  // first same as last
    if (last) return finish(IntegrationStatus::completed, t, x, "");
    h = h_next;
  }
}

}  // namespace mast::dynamics
