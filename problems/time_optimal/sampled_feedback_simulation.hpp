#pragma once
// Sampled-data closed loop: the outer loop evaluates the time-optimal law (3.20) every
// control_period (100 Hz in the thesis's code, errata 12 of docs/errata.md) and holds the
// command in between (zero-order hold); the plant is the multi-axis double integrator,
// integrated exactly across each hold by Dormand-Prince (the input is constant there). An axis
// whose state is inside the tolerance ball at a sample is handed off (latched, u = 0 afterwards:
// the thesis switches to a PID within 0.1 m), and the run ends when every axis has been handed
// off, at t_max, or when an axis needs more than max_switches. A switch is a change of the
// commanded sign between samples, so the chatter of a mistuned law (a_plant > a_law) shows up as
// many switches at the loop rate.
#include <array>

#include "mast/problems/time_optimal/feedback_simulation.hpp"

namespace mast::problems {

struct SampledFeedbackOptions {
  double control_period = 0.01;      // s
  double t_max = 100;                // s
  int max_switches = 1000;           // per axis
  double position_tolerance = 0.01;  // m, hand-off ball
  double velocity_tolerance = 0.05;  // m/s
  double rtol = 1e-10, atol = 1e-12;
};

/// Per-axis results on the common sample grid t = k * control_period; u is the command held
/// from each sample on. Endings: within_tolerance (handed off), t_max or switch_cap.
template <int Axes>
std::array<FeedbackTrajectory, Axes> simulate_sampled_time_optimal_feedback(
    const std::array<AxisTransfer, Axes>& axes, const SampledFeedbackOptions& options = {});

extern template std::array<FeedbackTrajectory, 1> simulate_sampled_time_optimal_feedback<1>(
    const std::array<AxisTransfer, 1>&, const SampledFeedbackOptions&);
extern template std::array<FeedbackTrajectory, 2> simulate_sampled_time_optimal_feedback<2>(
    const std::array<AxisTransfer, 2>&, const SampledFeedbackOptions&);

}  // namespace mast::problems
