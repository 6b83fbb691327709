#pragma once
// The k_theta tuning procedure of thesis 3.3.3 (Fig. 3.4), automated on the quadrotor model.
//
// From a start on an axis the time-optimal loop (3.19)-(3.20) should reach the target with one
// switch. A wrong law gain shows in the second switch: if it happens before the target is reached
// (the error still has the starting sign) the law switched too early, i.e. k_theta is too small;
// if it happens past the target (overshoot) k_theta is too large. Per axis the procedure
//   1. flies from the two starts on that axis (A1, A5 for y; A3, A7 for x, ring 1),
//   2. brackets the gain by doubling or halving until "too small" and "too large" are both seen
//      (or one switch already holds), then bisects in log k_theta on that classification,
//   3. verifies with the tuned gains from every start of the rings (A1..A8, B1..B8),
// and also reports the interval of gains that give one switch from both axis starts (the
// procedure's own uncertainty), found by bisection on each edge.
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "mast/dynamics/quadrotor/quadrotor_parameters.hpp"

namespace mast::problems {

struct KThetaTuningSpec {
  dynamics::QuadrotorParameters vehicle;
  double angle_limit = 7 * M_PI / 180;        // beta, rad
  std::array<double, 2> initial_k_theta{};    // m/s^2 per rad, the wrong start (x, y)
  double spacing = 1.0;                       // m, one grid unit
  int rings = 2;                              // verification rings
  double flight_time = 12.0;                  // s per trial
  double relative_tolerance = 0.01;           // bisection stops when the bracket is this narrow
  int max_trials_per_axis = 60;
};

enum class SwitchVerdict { one_switch, too_small, too_large };
const char* to_string(SwitchVerdict v);

struct TuningTrial {
  int axis = 0;                 // 0 = x, 1 = y
  double k_theta = 0;           // m/s^2 per rad, the law's gain in this trial
  std::string start;            // e.g. "A1"
  int switches = 0;
  SwitchVerdict verdict = SwitchVerdict::one_switch;
};

struct PointCheck {
  std::string name;             // A1..A8, B1..B8
  double x0 = 0, y0 = 0;        // m
  std::array<int, 2> switches{};
  bool reached = false;         // handed off at the target within the flight time
};

struct KThetaTuningResult {
  std::array<double, 2> k_theta{};          // tuned, m/s^2 per rad
  std::array<double, 2> one_switch_low{}, one_switch_high{};  // interval with one switch
  std::array<int, 2> trials{};              // flights used per axis (bracketing + bisection)
  std::vector<TuningTrial> history;
  std::vector<PointCheck> verification;
  bool all_one_switch = false;              // every verification start: <= 1 switch per axis
};

/// Throws std::invalid_argument for a bad vehicle, beta outside (0, pi/4], a non-positive
/// initial gain, spacing or tolerance.
KThetaTuningResult tune_k_theta(const KThetaTuningSpec& spec);

/// One flight from (x0, y0) with the law gains k (x, y): switches and the verdict per axis, the
/// overshoot per axis (m: the largest excursion past the target, away from the start; 0 for an
/// axis that starts at the target), and whether it handed off at the target.
struct FlightOutcome {
  std::array<int, 2> switches{};
  std::array<SwitchVerdict, 2> verdict{};
  std::array<double, 2> overshoot{};
  bool reached = false;
};
FlightOutcome fly_time_optimal(const KThetaTuningSpec& spec, const std::array<double, 2>& k,
                               double x0, double y0);

}  // namespace mast::problems
