#include "mast/problems/time_optimal/sampled_feedback_simulation.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "mast/dynamics/double_integrator.hpp"
#include "mast/dynamics/integrators/dormand_prince.hpp"
#include "mast/solvers/closed_form/switching_curve.hpp"

namespace mast::problems {

namespace {

void validate_sampled(const SampledFeedbackOptions& o) {
  auto fail = [](const char* name, double value, const char* limit) {
    std::ostringstream msg;
    msg << "sampled time-optimal feedback: " << name << " = " << value << " is invalid; it must be "
        << limit;
    throw std::invalid_argument(msg.str());
  };
  if (!std::isfinite(o.control_period) || !(o.control_period > 0))
    fail("control_period [s]", o.control_period, "finite and > 0");
  if (!std::isfinite(o.t_max) || !(o.t_max > 0)) fail("t_max [s]", o.t_max, "finite and > 0");
  if (o.max_switches < 0) fail("max_switches", o.max_switches, ">= 0");
  if (!(o.position_tolerance > 0)) fail("position_tolerance [m]", o.position_tolerance, "> 0");
  if (!(o.velocity_tolerance > 0)) fail("velocity_tolerance [m/s]", o.velocity_tolerance, "> 0");
}

void finish_axis(FeedbackTrajectory& out, const AxisTransfer& p, double t, double x, double v,
                 FeedbackEnding ending) {
  out.ending = ending;
  out.final_time = t;
  out.final_position = x;
  out.final_velocity = v;
  out.position_error = std::abs(x - p.xf);
  out.velocity_error = std::abs(v - p.vf);
  std::ostringstream msg;
  msg << to_string(ending) << " at t = " << t << " s after " << out.switch_count
      << " switches (sampled); |x - xf| = " << out.position_error
      << " m, |v - vf| = " << out.velocity_error << " m/s";
  out.message = msg.str();
}

}  // namespace

template <int Axes>
std::array<FeedbackTrajectory, Axes> simulate_sampled_time_optimal_feedback(
    const std::array<AxisTransfer, Axes>& axes, const SampledFeedbackOptions& o) {
  using DI = dynamics::DoubleIntegrator<Axes>;
  using State = typename DI::template State<double>;
  using Input = typename DI::template Input<double>;
  validate_sampled(o);
  FeedbackSimulationOptions per_axis;  // reuse the per-axis checks of the inputs
  for (int i = 0; i < Axes; ++i) {
    try {
      validate_feedback_simulation(axes[i], per_axis);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("axis " + std::to_string(i) + ": " + e.what());
    }
  }

  std::array<FeedbackTrajectory, Axes> out;
  std::array<bool, Axes> done{};
  std::array<int, Axes> sign{};
  State X;
  for (int i = 0; i < Axes; ++i) {
    X[i] = axes[i].x0;
    X[Axes + i] = axes[i].v0;
  }
  dynamics::DormandPrinceOptions opt;
  opt.rtol = o.rtol;
  opt.atol = o.atol;
  opt.save_steps = false;
  opt.include_endpoints = false;

  for (long k = 0;; ++k) {
    const double t = static_cast<double>(k) * o.control_period;
    Input U = Input::Zero();
    bool all_done = true, cap = false;
    for (int i = 0; i < Axes; ++i) {
      const AxisTransfer& p = axes[i];
      const double x = X[i], v = X[Axes + i];
      if (!done[i] && std::abs(x - p.xf) <= o.position_tolerance &&
          std::abs(v - p.vf) <= o.velocity_tolerance) {
        done[i] = true;  // hand-off
        finish_axis(out[i], p, t, x, v, FeedbackEnding::within_tolerance);
      }
      int q = 0;
      if (!done[i]) {
        all_done = false;
        q = solvers::feedback_sign(x, v, p.xf, p.vf, p.a_law);
        if (sign[i] != 0 && q != 0 && q != sign[i]) {
          if (out[i].switch_count >= o.max_switches) {
            cap = true;
          } else {
            ++out[i].switch_count;
            out[i].switches.push_back({t, x, v, sign[i], q});
          }
        }
        if (q != 0) sign[i] = q;
      }
      U[i] = q * p.a_plant;
      out[i].t.push_back(t);
      out[i].x.push_back(x);
      out[i].v.push_back(v);
      out[i].u.push_back(U[i]);
      out[i].s.push_back(solvers::switching_function(x, v, p.xf, p.vf, p.a_law));
    }
    if (all_done) break;
    if (cap || t >= o.t_max) {
      for (int i = 0; i < Axes; ++i)
        if (!done[i])
          finish_axis(out[i], axes[i], t, X[i], X[Axes + i],
                      cap ? FeedbackEnding::switch_cap : FeedbackEnding::t_max);
      break;
    }
    auto f = [&](double tt, const State& x) { return DI::derivative(tt, x, U); };
    const double t_next = static_cast<double>(k + 1) * o.control_period;
    const auto sol = dynamics::integrate(f, t, X, t_next, opt);
    if (!sol.ok()) {
      for (int i = 0; i < Axes; ++i)
        if (!done[i]) {
          finish_axis(out[i], axes[i], t, X[i], X[Axes + i], FeedbackEnding::integration_failure);
          out[i].message += "; " + sol.message;
        }
      break;
    }
    X = sol.x_final;
  }
  return out;
}

template std::array<FeedbackTrajectory, 1> simulate_sampled_time_optimal_feedback<1>(
    const std::array<AxisTransfer, 1>&, const SampledFeedbackOptions&);
template std::array<FeedbackTrajectory, 2> simulate_sampled_time_optimal_feedback<2>(
    const std::array<AxisTransfer, 2>&, const SampledFeedbackOptions&);

}  // namespace mast::problems
