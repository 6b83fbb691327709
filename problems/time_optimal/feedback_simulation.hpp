#pragma once
// Closed-loop simulation of the time-optimal feedback law (3.20) on the double integrator
// (dynamics/double_integrator.hpp), integrated with adaptive Dormand-Prince and event location:
// each arc runs with a constant bang input until the law's switching function s crosses zero
// (an event located to ~1e-12 s), then the law is re-evaluated. Tuned, one switch brings the
// state onto the curve and the final arc ends exactly at the target (v - vf crosses zero there).
//
// Mistuning (thesis 3.3.3, k_theta tuning): the law's curve assumes bound a_law while the plant
// delivers a_plant for a full command. Then
//   a_plant < a_law: the plant cannot brake as hard as the law assumes; it overshoots the curve,
//     s crosses zero again and again, and the switches accumulate towards the target (Zeno). The
//     run stops inside the target tolerance ball or at max_switches, and says which.
//   a_plant > a_law: on reaching the curve both inputs push the state back across it, so the law
//     chatters (infinitely fast in continuous time). The simulation slides along the law's curve
//     with the equivalent input -a_law sign(v - vf) (Filippov) and reports the time spent so in
//     sliding_time. The sampled-data mode (sampled_feedback_simulation.hpp) shows the chatter as
//     real switches at the loop rate.
// All accelerations here are in m/s^2 (errata 2, docs/errata.md): a pitch command would be
// u / k_theta.
#include <array>
#include <string>
#include <vector>

namespace mast::problems {

/// One axis: start, target and the two acceleration bounds.
struct AxisTransfer {
  double x0 = 0, v0 = 0;  // start, m and m/s
  double xf = 0, vf = 0;  // target, m and m/s
  double a_law = 1;       // m/s^2, bound assumed by the switching curve (k_theta estimate * beta)
  double a_plant = 1;     // m/s^2, acceleration of a full command (true k_theta * beta)
};

enum class FeedbackEnding {
  reached_target,    // the final arc (or slide) ended at the target: v - vf crossed zero there
  within_tolerance,  // entered the target tolerance ball on an off-curve arc
  t_max,
  switch_cap,          // one more switch was needed after max_switches
  integration_failure  // the integrator stopped (its message is in FeedbackTrajectory::message)
};

const char* to_string(FeedbackEnding ending);

struct SwitchRecord {
  double t, x, v;  // s, m, m/s at the switch
  int from, to;    // input sign before and after
};

struct FeedbackSimulationOptions {
  double sample_interval = 0.01;  // s, output grid t = k * sample_interval
  double t_max = 100;             // s
  int max_switches = 100;
  double position_tolerance = 1e-6;     // m; with velocity_tolerance, the ball that ends off-curve
  double velocity_tolerance = 1e-6;     // m/s  arcs (0 in either disables it)
  double rtol = 1e-10, atol = 1e-12;    // integrator tolerances
  double event_time_tolerance = 1e-12;  // s
};

/// Samples on the grid (not the event instants: those are in `switches` and final_*).
struct FeedbackTrajectory {
  std::vector<double> t;  // s
  std::vector<double> x;  // m
  std::vector<double> v;  // m/s
  std::vector<double> u;  // m/s^2, plant acceleration applied from this sample on
  std::vector<double> s;  // m, the law's switching function
  std::vector<SwitchRecord> switches;
  int switch_count = 0;
  double sliding_time = 0;  // s along the law's curve with the equivalent input (chattering)
  double final_time = 0, final_position = 0, final_velocity = 0;
  double position_error = 0, velocity_error = 0;  // |final - target|
  FeedbackEnding ending = FeedbackEnding::t_max;
  std::string message;
};

/// Throws std::invalid_argument naming the quantity, its value and its limit.
void validate_feedback_simulation(const AxisTransfer& transfer,
                                  const FeedbackSimulationOptions& options);

FeedbackTrajectory simulate_time_optimal_feedback(const AxisTransfer& transfer,
                                                  const FeedbackSimulationOptions& options = {});

/// Independent axes (x, y), each with its own law and bounds, on one output grid. An axis that
/// ends first coasts with u = 0 (its samples are padded so), so both series have equal length.
struct PlanarFeedbackTrajectory {
  std::array<FeedbackTrajectory, 2> axis;
  double final_time = 0;  // s, the later axis
};

PlanarFeedbackTrajectory simulate_time_optimal_feedback_per_axis(
    const std::array<AxisTransfer, 2>& axes, const FeedbackSimulationOptions& options = {});

}  // namespace mast::problems
