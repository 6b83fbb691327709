#include "mast/problems/time_optimal/feedback_simulation.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "mast/dynamics/double_integrator.hpp"
#include "mast/dynamics/integrators/dormand_prince.hpp"
#include "mast/solvers/closed_form/switching_curve.hpp"

namespace mast::problems {

namespace {

using DI = dynamics::DoubleIntegrator1D;
using State = DI::State<double>;

int sign_of(double x) { return (x > 0) - (x < 0); }

[[noreturn]] void invalid(const char* quantity, double value, const char* unit, const char* limit) {
  std::ostringstream msg;
  msg << "time-optimal feedback simulation: " << quantity << " = " << value << unit
      << " is invalid; it must be " << limit;
  throw std::invalid_argument(msg.str());
}

// What the law does from a point on its own switching curve.
enum class Arc {
  off_curve,  // constant input until s crosses zero (or the tolerance ball)
  on_curve,   // tuned: the input keeps the state on the curve until v = vf (the target)
  sliding,    // both inputs push across the curve: Filippov slide with the equivalent input
};

struct Decision {
  Arc arc;
  int sign;  // input sign; on_curve/sliding: the nominal sign -sign(v - vf)
};

// On the curve, the law outputs sigma* = -sign(v - vf). Which side s moves to under input sign q
// decides what happens: ds/dt = v (1 + q sign(v - vf) a_plant / a_law). The law agrees with q
// where sign(s) = -q, i.e. when q ds/dt < 0. |v| <= v_zero counts as v = 0 (a located v = 0
// event leaves v at rounding level, on either side): the motion then starts in q's direction.
Decision decide_on_curve(const State& x, const AxisTransfer& p, bool tuned, double v_zero) {
  const int dv = sign_of(x[1] - p.vf);
  const int nominal = -dv;
  if (tuned) return {Arc::on_curve, nominal};
  const double rho = p.a_plant / p.a_law;
  auto rate = [&](int q) {
    const double v = std::abs(x[1]) > v_zero ? x[1] : q;
    return v * (1 + q * dv * rho);
  };
  if (nominal * rate(nominal) < 0) return {Arc::off_curve, nominal};
  if (-nominal * rate(-nominal) < 0) return {Arc::off_curve, -nominal};
  return {Arc::sliding, nominal};
}

class FeedbackRun {
 public:
  FeedbackRun(const AxisTransfer& p, const FeedbackSimulationOptions& o)
      : p_(p),
        o_(o),
        tuned_(std::abs(p.a_plant / p.a_law - 1) <= 1e-12),
        v_zero_(4 * o.event_time_tolerance * std::max(p.a_plant, p.a_law)) {}

  FeedbackTrajectory run() {
    double t = 0;
    State x(p_.x0, p_.v0);
    int sign = 0;  // 0 until the first arc starts
    Decision next = start_decision(x);
    int stalled = 0;  // consecutive arcs that ended where they began
    while (true) {
      if (x[0] == p_.xf && x[1] == p_.vf) return finish(t, x, FeedbackEnding::reached_target);
      // On the curve with v = vf (to within the event time resolution): at the target.
      if (next.arc != Arc::off_curve &&
          (next.sign == 0 || std::abs(x[1] - p_.vf) <= o_.event_time_tolerance * p_.a_plant))
        return finish(t, x, FeedbackEnding::reached_target);
      if (t >= o_.t_max) return finish(t, x, FeedbackEnding::t_max);
      if (next.arc == Arc::off_curve && inside_ball(x))
        return finish(t, x, FeedbackEnding::within_tolerance);
      if (sign != 0 && next.sign != sign) {
        if (out_.switch_count >= o_.max_switches) return finish(t, x, FeedbackEnding::switch_cap);
        ++out_.switch_count;
        out_.switches.push_back({t, x[0], x[1], sign, next.sign});
      }
      sign = next.sign;

      const double u = next.sign * (next.arc == Arc::sliding ? p_.a_law : p_.a_plant);
      const auto sol = integrate_arc(next, u, t, x);
      if (next.arc == Arc::sliding) out_.sliding_time += sol.t_final - t;
      stalled = sol.t_final - t <= o_.event_time_tolerance ? stalled + 1 : 0;
      t = sol.t_final;
      x = sol.x_final;
      if (stalled > 8) {  // a safety net: a classification that keeps returning to the same point
        out_.message = "no progress: arcs of zero length keep following each other";
        return finish(t, x, FeedbackEnding::integration_failure);
      }
      if (!sol.ok()) {
        out_.message = sol.message;
        return finish(t, x, FeedbackEnding::integration_failure);
      }
      const bool hit = sol.status == dynamics::IntegrationStatus::terminal_event;
      // Every event is terminal, so the hits are those of the last step, earliest first (and in
      // event order on a tie, which puts the target before v = 0).
      const std::size_t which = hit ? sol.events.front().event : 0;
      if (next.arc == Arc::off_curve) {
        if (!hit) return finish(t, x, FeedbackEnding::t_max);
        if (which == 1) return finish(t, x, FeedbackEnding::within_tolerance);
        next = decide_on_curve(x, p_, tuned_, v_zero_);  // s crossed zero: on the curve now
      } else {
        if (hit && which == 1) {  // the slide reached v = 0: the sliding condition may end
          next = decide_on_curve(x, p_, tuned_, v_zero_);
          continue;
        }
        // v - vf crossed zero (or the guard time of that crossing passed): at the target.
        if (t >= o_.t_max && !hit) return finish(t, x, FeedbackEnding::t_max);
        return finish(t, x, FeedbackEnding::reached_target);
      }
    }
  }

 private:
  Decision start_decision(const State& x) const {
    if (solvers::on_switching_curve(x[0], x[1], p_.xf, p_.vf, p_.a_law))
      return decide_on_curve(x, p_, tuned_, v_zero_);
    return {Arc::off_curve, solvers::feedback_sign(x[0], x[1], p_.xf, p_.vf, p_.a_law)};
  }

  double s_law(const State& x) const {
    return solvers::switching_function(x[0], x[1], p_.xf, p_.vf, p_.a_law);
  }

  bool ball_enabled() const { return o_.position_tolerance > 0 && o_.velocity_tolerance > 0; }
  double ball(const State& x) const {  // < 0 inside
    return std::max(std::abs(x[0] - p_.xf) / o_.position_tolerance,
                    std::abs(x[1] - p_.vf) / o_.velocity_tolerance) -
           1;
  }
  bool inside_ball(const State& x) const { return ball_enabled() && ball(x) <= 0; }

  dynamics::Solution<State> integrate_arc(const Decision& d, double u, double t0, const State& x0) {
    const DI::Input<double> input(u);
    auto f = [&](double t, const State& x) { return DI::derivative(t, x, input); };
    dynamics::DormandPrinceOptions opt;
    opt.rtol = o_.rtol;
    opt.atol = o_.atol;
    opt.event_time_tolerance = o_.event_time_tolerance;
    opt.sample_interval = o_.sample_interval;
    opt.include_endpoints = false;
    opt.max_steps = 1000000;
    // Steps short against the local time scale, so no double crossing of s hides in one step.
    const double dist = std::abs(x0[0] - p_.xf), dvel = std::abs(x0[1] - p_.vf);
    const double scale = dvel / p_.a_plant + std::sqrt(dist / p_.a_plant);
    opt.max_step = std::max(0.25 * scale, 1e-9);

    std::vector<dynamics::Event<State>> events;
    double t1 = o_.t_max;
    const int sgn = d.sign;
    if (d.arc == Arc::off_curve) {
      events.push_back({[this, sgn](double, const State& x) { return sgn * s_law(x); },
                        dynamics::EventDirection::rising, true});
      if (ball_enabled())
        events.push_back({[this](double, const State& x) { return ball(x); },
                          dynamics::EventDirection::falling, true});
    } else {
      const double vf = p_.vf;
      events.push_back(
          {[vf](double, const State& x) { return x[1] - vf; },
           sgn > 0 ? dynamics::EventDirection::rising : dynamics::EventDirection::falling, true});
      // Sliding needs sign(v) = sign(v - vf); it may end where v passes zero before vf.
      if (d.arc == Arc::sliding && x0[1] * vf < 0)
        events.push_back(
            {[](double, const State& x) { return x[1]; }, dynamics::EventDirection::any, true});
      // The crossing is due after |v - vf| / |u|; stop just past it should rounding hide it.
      t1 = std::min(t1, t0 + dvel / std::abs(u) * (1 + 1e-9) + 1e-12);
    }
    auto sol = dynamics::integrate(f, t0, x0, t1, opt, events);
    for (std::size_t i = 0; i < sol.t.size(); ++i) record(sol.t[i], sol.x[i], u);
    return sol;
  }

  void record(double t, const State& x, double u) {
    if (!out_.t.empty() && t <= out_.t.back()) return;
    out_.t.push_back(t);
    out_.x.push_back(x[0]);
    out_.v.push_back(x[1]);
    out_.u.push_back(u);
    out_.s.push_back(s_law(x));
  }

  FeedbackTrajectory finish(double t, const State& x, FeedbackEnding ending) {
    out_.ending = ending;
    out_.final_time = t;
    out_.final_position = x[0];
    out_.final_velocity = x[1];
    out_.position_error = std::abs(x[0] - p_.xf);
    out_.velocity_error = std::abs(x[1] - p_.vf);
    std::ostringstream msg;
    msg << to_string(ending) << " at t = " << t << " s after " << out_.switch_count
        << (out_.switch_count == 1 ? " switch" : " switches")
        << "; |x - xf| = " << out_.position_error << " m, |v - vf| = " << out_.velocity_error
        << " m/s";
    if (out_.sliding_time > 0)
      msg << "; chattering: slid along the law's curve for " << out_.sliding_time
          << " s (a_plant = " << p_.a_plant << " > a_law = " << p_.a_law << " m/s^2)";
    if (!out_.message.empty()) msg << "; " << out_.message;
    out_.message = msg.str();
    return std::move(out_);
  }

  const AxisTransfer& p_;
  const FeedbackSimulationOptions& o_;
  const bool tuned_;
  const double v_zero_;  // m/s: velocity resolution of a located event
  FeedbackTrajectory out_;
};

// After an axis ends it coasts with u = 0; pad its samples to the other axis's grid.
void pad_by_coasting(FeedbackTrajectory& a, const std::vector<double>& grid,
                     const AxisTransfer& p) {
  for (std::size_t k = a.t.size(); k < grid.size(); ++k) {
    const double t = grid[k];
    const double x = a.final_position + a.final_velocity * (t - a.final_time);
    a.t.push_back(t);
    a.x.push_back(x);
    a.v.push_back(a.final_velocity);
    a.u.push_back(0.0);
    a.s.push_back(solvers::switching_function(x, a.final_velocity, p.xf, p.vf, p.a_law));
  }
}

}  // namespace

const char* to_string(FeedbackEnding ending) {
  switch (ending) {
    case FeedbackEnding::reached_target:
      return "reached_target";
    case FeedbackEnding::within_tolerance:
      return "within_tolerance";
    case FeedbackEnding::t_max:
      return "t_max";
    case FeedbackEnding::switch_cap:
      return "switch_cap";
    case FeedbackEnding::integration_failure:
      return "integration_failure";
  }
  return "unknown";
}

void validate_feedback_simulation(const AxisTransfer& p, const FeedbackSimulationOptions& o) {
  if (!std::isfinite(p.x0)) invalid("x0", p.x0, " m", "finite");
  if (!std::isfinite(p.v0)) invalid("v0", p.v0, " m/s", "finite");
  if (!std::isfinite(p.xf)) invalid("xf", p.xf, " m", "finite");
  if (!std::isfinite(p.vf)) invalid("vf", p.vf, " m/s", "finite");
  if (!std::isfinite(p.a_law) || !(p.a_law > 0))
    invalid("a_law", p.a_law, " m/s^2", "finite and > 0");
  if (!std::isfinite(p.a_plant) || !(p.a_plant > 0))
    invalid("a_plant", p.a_plant, " m/s^2", "finite and > 0");
  if (!std::isfinite(o.sample_interval) || !(o.sample_interval > 0))
    invalid("sample_interval", o.sample_interval, " s", "finite and > 0");
  if (!std::isfinite(o.t_max) || !(o.t_max > 0)) invalid("t_max", o.t_max, " s", "finite and > 0");
  if (o.max_switches < 0) invalid("max_switches", o.max_switches, "", ">= 0");
  if (!(o.position_tolerance >= 0))
    invalid("position_tolerance", o.position_tolerance, " m", ">= 0");
  if (!(o.velocity_tolerance >= 0))
    invalid("velocity_tolerance", o.velocity_tolerance, " m/s", ">= 0");
  if (!(o.rtol > 0)) invalid("rtol", o.rtol, "", "> 0");
  if (!(o.atol > 0)) invalid("atol", o.atol, "", "> 0");
  if (!(o.event_time_tolerance > 0))
    invalid("event_time_tolerance", o.event_time_tolerance, " s", "> 0");
}

FeedbackTrajectory simulate_time_optimal_feedback(const AxisTransfer& transfer,
                                                  const FeedbackSimulationOptions& options) {
  validate_feedback_simulation(transfer, options);
  return FeedbackRun(transfer, options).run();
}

PlanarFeedbackTrajectory simulate_time_optimal_feedback_per_axis(
    const std::array<AxisTransfer, 2>& axes, const FeedbackSimulationOptions& options) {
  PlanarFeedbackTrajectory out;
  for (int i = 0; i < 2; ++i) {
    try {
      out.axis[i] = simulate_time_optimal_feedback(axes[i], options);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string(i == 0 ? "x axis: " : "y axis: ") + e.what());
    }
  }
  const int longer = out.axis[1].t.size() > out.axis[0].t.size() ? 1 : 0;
  pad_by_coasting(out.axis[1 - longer], out.axis[longer].t, axes[1 - longer]);
  out.final_time = std::max(out.axis[0].final_time, out.axis[1].final_time);
  return out;
}

}  // namespace mast::problems
