#include "mast/problems/quadrotor/k_theta_tuning.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "mast/dynamics/quadrotor/quadrotor_simulation.hpp"
#include "mast/problems/quadrotor/time_optimal_outer_loop.hpp"
#include "mast/solvers/closed_form/switching_curve.hpp"

namespace mast::problems {
namespace {

// Fig. 3.4's ring order (as experiments/time_optimal): A1, A5 on the y axis, A3, A7 on x.
constexpr std::array<std::array<int, 2>, 8> kDirections = {
    {{0, 1}, {1, 1}, {1, 0}, {1, -1}, {0, -1}, {-1, -1}, {-1, 0}, {-1, 1}}};

std::string point_name(int ring, int index) {
  return std::string(1, "ABCD"[ring - 1]) + std::to_string(index + 1);
}

}  // namespace

const char* to_string(SwitchVerdict v) {
  switch (v) {
    case SwitchVerdict::one_switch: return "one_switch";
    case SwitchVerdict::too_small: return "too_small";
    case SwitchVerdict::too_large: return "too_large";
  }
  return "?";
}

FlightOutcome fly_time_optimal(const KThetaTuningSpec& spec, const std::array<double, 2>& k,
                               double x0, double y0) {
  const dynamics::QuadrotorModel model(spec.vehicle);
  TimeOptimalOuterLoopSettings s;
  s.angle_limit = spec.angle_limit;
  s.k_theta_law = k;
  s.altitude = 1;
  TimeOptimalOuterLoop loop(s);
  // The verdict needs where the second switch happened: watch the bang-bang sign per axis.
  FlightOutcome out;
  std::array<int, 2> last{0, 0}, count{0, 0};
  std::array<bool, 2> decided{false, false};
  const double start[2] = {x0, y0};
  dynamics::simulate_quadrotor(
      model, dynamics::InnerLoopGains{}, dynamics::hover_state(x0, y0, 1),
      [&](double t, const dynamics::QuadrotorState& x) {
        const auto c = loop(t, x);
        const double cmd[2] = {c.pitch, c.roll};
        for (int a = 0; a < 2; ++a)
          if (start[a] != 0) out.overshoot[a] = std::max(out.overshoot[a], start[a] > 0 ? -x(a) : x(a));
        for (int a = 0; a < 2; ++a) {
          if (loop.axis_handoff_time(a) >= 0) continue;
          const int sign = (cmd[a] > 0) - (cmd[a] < 0);
          if (sign != 0 && last[a] != 0 && sign != last[a] && ++count[a] == 2 && !decided[a]) {
            // Second switch: before the target (same side as the start) or past it.
            const double e = x(a) * (start[a] != 0 ? (start[a] > 0 ? 1 : -1) : 1);
            out.verdict[a] = e > 0 ? SwitchVerdict::too_small : SwitchVerdict::too_large;
            decided[a] = true;
          }
          if (sign != 0) last[a] = sign;
        }
        return c;
      },
      spec.flight_time);
  out.switches = loop.switches();
  for (int a = 0; a < 2; ++a)
    if (!decided[a]) out.verdict[a] = SwitchVerdict::one_switch;
  out.reached = loop.handed_off();
  return out;
}

KThetaTuningResult tune_k_theta(const KThetaTuningSpec& spec) {
  dynamics::validate(spec.vehicle);
  if (!(spec.angle_limit > 0 && spec.angle_limit <= M_PI / 4))
    throw std::invalid_argument("k_theta tuning: angle_limit must be in (0, pi/4] rad");
  for (double k : spec.initial_k_theta)
    if (!(k > 0 && std::isfinite(k)))
      throw std::invalid_argument("k_theta tuning: initial_k_theta must be finite and > 0");
  if (!(spec.spacing > 0) || !(spec.relative_tolerance > 0))
    throw std::invalid_argument("k_theta tuning: spacing and relative_tolerance must be > 0");

  KThetaTuningResult result;
  std::array<double, 2> k = spec.initial_k_theta;
  // Classify a gain on one axis from both of its ring-1 starts (the other axis keeps its gain).
  const auto classify = [&](int axis, double gain) {
    std::array<double, 2> kk = k;
    kk[axis] = gain;
    SwitchVerdict worst = SwitchVerdict::one_switch;
    for (int dir : {1, -1}) {
      const double x0 = axis == 0 ? dir * spec.spacing : 0, y0 = axis == 1 ? dir * spec.spacing : 0;
      const auto f = fly_time_optimal(spec, kk, x0, y0);
      ++result.trials[axis];
      const std::string start = point_name(1, axis == 0 ? (dir > 0 ? 2 : 6) : (dir > 0 ? 0 : 4));
      result.history.push_back({axis, gain, start, f.switches[axis], f.verdict[axis]});
      if (f.verdict[axis] != SwitchVerdict::one_switch) worst = f.verdict[axis];
      if (!f.reached && worst == SwitchVerdict::one_switch) worst = SwitchVerdict::too_small;
    }
    return worst;
  };
  // The thesis tunes y first (A1, A5), then x (A3, A7).
  for (int axis : {1, 0}) {
    double lo = 0, hi = 0, gain = k[axis];
    SwitchVerdict v = classify(axis, gain);
    // Bracket: step by factors of 2 until the verdict changes or one switch holds.
    while (v != SwitchVerdict::one_switch && result.trials[axis] < spec.max_trials_per_axis) {
      if (v == SwitchVerdict::too_small) lo = gain, gain *= 2;
      else hi = gain, gain /= 2;
      if (lo > 0 && hi > 0) break;
      v = classify(axis, gain);
    }
    if (v != SwitchVerdict::one_switch) {
      // Bisect in log k between a too-small lo and a too-large hi.
      while (result.trials[axis] < spec.max_trials_per_axis) {
        gain = std::sqrt(lo * hi);
        v = classify(axis, gain);
        if (v == SwitchVerdict::one_switch) break;
        (v == SwitchVerdict::too_small ? lo : hi) = gain;
        if (hi / lo - 1 < spec.relative_tolerance) break;
      }
    }
    k[axis] = gain;
    // The one-switch interval around the tuned gain: bisect each edge.
    const auto edge = [&](double inside, double outside) {
      while (std::abs(outside / inside - 1) > spec.relative_tolerance &&
             result.trials[axis] < spec.max_trials_per_axis * 2) {
        const double mid = std::sqrt(inside * outside);
        (classify(axis, mid) == SwitchVerdict::one_switch ? inside : outside) = mid;
      }
      return inside;
    };
    if (v == SwitchVerdict::one_switch) {
      double down = gain, up = gain;
      while (classify(axis, down) == SwitchVerdict::one_switch && result.trials[axis] < spec.max_trials_per_axis * 2) down /= 1.25;
      while (classify(axis, up) == SwitchVerdict::one_switch && result.trials[axis] < spec.max_trials_per_axis * 2) up *= 1.25;
      result.one_switch_low[axis] = edge(gain, down);
      result.one_switch_high[axis] = edge(gain, up);
      k[axis] = std::sqrt(result.one_switch_low[axis] * result.one_switch_high[axis]);
    }
  }
  result.k_theta = k;
  // Verification from every start of the rings (steps 5-6).
  result.all_one_switch = true;
  for (int ring = 1; ring <= spec.rings; ++ring)
    for (int i = 0; i < 8; ++i) {
      PointCheck p;
      p.name = point_name(ring, i);
      p.x0 = ring * spec.spacing * kDirections[i][0];
      p.y0 = ring * spec.spacing * kDirections[i][1];
      const auto f = fly_time_optimal(spec, k, p.x0, p.y0);
      p.switches = f.switches;
      p.reached = f.reached;
      result.all_one_switch = result.all_one_switch && f.reached && f.switches[0] <= 1 && f.switches[1] <= 1;
      result.verification.push_back(p);
    }
  return result;
}

}  // namespace mast::problems
