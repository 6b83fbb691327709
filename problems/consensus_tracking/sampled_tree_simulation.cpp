#include "mast/problems/consensus_tracking/sampled_tree_simulation.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "mast/solvers/closed_form/min_max_pursuit.hpp"
#include "mast/dynamics/double_integrator.hpp"

namespace mast::problems {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr long kMaxSteps = 2'000'000'000;

[[noreturn]] void fail_option(const char* name, double value, const char* limit) {
  std::ostringstream m;
  m << "sampled tree simulation: " << name << " = " << value << " is invalid; it must be " << limit;
  throw std::invalid_argument(m.str());
}

void validate_options(const SampledTreeOptions& o) {
  if (!std::isfinite(o.sample_period) || !(o.sample_period > 0))
    fail_option("sample_period [s]", o.sample_period, "finite and > 0");
  if (!std::isfinite(o.duration) || !(o.duration > 0))
    fail_option("duration [s]", o.duration, "finite and > 0");
  const double steps = std::round(o.duration / o.sample_period);
  if (!(steps >= 1) || steps > kMaxSteps)
    fail_option("duration / sample_period", o.duration / o.sample_period, "in [1, 2e9] (steps)");
  if (o.handoff && (!std::isfinite(o.handoff_radius) || !(o.handoff_radius >= 0)))
    fail_option("handoff_radius [m]", o.handoff_radius, "finite and >= 0");
  for (auto [name, value] : {std::pair{"pid.kp [1/s^2]", o.pid.kp}, std::pair{"pid.ki [1/s^3]", o.pid.ki},
                             std::pair{"pid.kd [1/s]", o.pid.kd}})
    if (!std::isfinite(value) || value < 0) fail_option(name, value, "finite and >= 0");
  if (!std::isfinite(o.consensus_position_tolerance) || !(o.consensus_position_tolerance > 0))
    fail_option("consensus_position_tolerance [m]", o.consensus_position_tolerance, "finite and > 0");
  if (!std::isfinite(o.consensus_velocity_tolerance) || !(o.consensus_velocity_tolerance > 0))
    fail_option("consensus_velocity_tolerance [m/s]", o.consensus_velocity_tolerance,
                "finite and > 0");
  if (o.record_every < 0) fail_option("record_every", o.record_every, ">= 0");
  if (std::isnan(o.communication_radius) || !(o.communication_radius > 0))
    fail_option("communication_radius [m]", o.communication_radius, "> 0 (or +infinity)");
}

double sign(double x) { return static_cast<double>((x > 0) - (x < 0)); }

// The approach direction of an error: from e when it is outside the position tolerance, else
// from e' when that is outside the velocity tolerance, else none (rounding in e(0) = 0 must not
// pick a direction).
double approach_sign(double e, double e_rate, const SampledTreeOptions& o) {
  if (std::abs(e) > o.consensus_position_tolerance) return sign(e);
  if (std::abs(e_rate) > o.consensus_velocity_tolerance) return -sign(e_rate);
  return 0;
}

// Exact path length of one step of constant input u from velocity v0 to v1 = v0 + u h.
inline double step_distance(double dx, double v0, double v1, double u) {
  return v0 * v1 >= 0 ? std::abs(dx) : (v0 * v0 + v1 * v1) / (2 * std::abs(u));
}

}  // namespace

SampledTreeSimulation::SampledTreeSimulation(const SampledTreeSetup& setup,
                                             const SampledTreeOptions& options)
    : o_(options), leader_input_(setup.leader_input) {
  validate_options(o_);
  const PursuitTree& tree = setup.tree;
  if (std::isfinite(o_.communication_radius))
    validate_pursuit_tree(tree, setup.initial, o_.communication_radius);
  else
    validate_pursuit_tree(tree);
  n_ = tree.size();
  if (static_cast<int>(setup.initial.size()) != n_)
    throw std::invalid_argument("sampled tree simulation: " + std::to_string(setup.initial.size()) +
                                " initial states for " + std::to_string(n_) + " agents");
  if (static_cast<int>(setup.offset.size()) != n_)
    throw std::invalid_argument("sampled tree simulation: " + std::to_string(setup.offset.size()) +
                                " offsets for " + std::to_string(n_) + " agents");
  for (int i = 0; i < n_; ++i) {
    if (!std::isfinite(setup.initial[i].position) || !std::isfinite(setup.initial[i].velocity))
      throw std::invalid_argument("sampled tree simulation: agent " + std::to_string(i) +
                                  " has a non-finite initial state");
    if (!std::isfinite(setup.offset[i]))
      throw std::invalid_argument("sampled tree simulation: agent " + std::to_string(i) +
                                  " has a non-finite offset");
  }
  leader_input_.validate("leader input of agent " + std::to_string(tree.leader),
                         tree.accel_bound[tree.leader]);

  h_ = o_.sample_period;
  half_h2_ = 0.5 * h_ * h_;
  steps_total_ = static_cast<long>(std::round(o_.duration / h_));

  id_ = top_down_order(tree);
  slot_of_.assign(n_, -1);
  for (int s = 0; s < n_; ++s) slot_of_[id_[s]] = s;
  parent_.assign(n_, -1);
  depth_.assign(n_, 0);
  beta_.resize(n_);
  offset_.assign(n_, 0.0);
  path_offset_.assign(n_, 0.0);
  x0_.resize(n_);
  v0_.resize(n_);
  for (int s = 0; s < n_; ++s) {
    const int i = id_[s];
    beta_[s] = tree.accel_bound[i];
    x0_[s] = setup.initial[i].position;
    v0_[s] = setup.initial[i].velocity;
    if (s == 0) continue;
    const int p = slot_of_[tree.parent[i]];  // < s: parents come first
    parent_[s] = p;
    depth_[s] = depth_[p] + 1;
    offset_[s] = setup.offset[i];
    path_offset_[s] = path_offset_[p] + offset_[s];
  }
  sigma_.assign(n_, 0.0);
  sigma_formation_.assign(n_, 0.0);
  for (int s = 1; s < n_; ++s) {
    const int p = parent_[s];
    sigma_[s] = approach_sign(x0_[s] - x0_[p] - offset_[s], v0_[s] - v0_[p], o_);
    sigma_formation_[s] = approach_sign(x0_[s] - x0_[0] - path_offset_[s], v0_[s] - v0_[0], o_);
  }
  if (o_.record_every > 0) {
    const long re = o_.record_every;
    const long samples = steps_total_ / re + 1 + (steps_total_ % re != 0);
    const auto cells = static_cast<std::size_t>(samples) * static_cast<std::size_t>(n_);
    record_.agents = n_;
    record_.t.reserve(static_cast<std::size_t>(samples));
    for (auto* c : {&record_.x, &record_.v, &record_.u, &record_.e, &record_.e_rate})
      c->reserve(cells);
  }
  reset();
}

void SampledTreeSimulation::reset() {
  k_ = 0;
  x_ = x0_;
  v_ = v0_;
  u_.assign(n_, 0.0);
  integral_.assign(n_, 0.0);
  pid_.assign(n_, 0);
  handoff_step_.assign(n_, -1);
  last_violation_step_.assign(n_, -1);
  first_entry_step_.assign(n_, -1);
  distance_.assign(n_, 0.0);
  overshoot_.assign(n_, 0.0);
  formation_overshoot_.assign(n_, 0.0);
  separation_.assign(n_, 0.0);
  record_.t.clear();
  for (auto* c : {&record_.x, &record_.v, &record_.u, &record_.e, &record_.e_rate}) c->clear();
}

// Appends one sample of the current states with the inputs in u_ (advance() overwrites them
// with the ones held from this sample on; at the final sample they are the last held ones).
void SampledTreeSimulation::sample_record() {
  record_.t.push_back(static_cast<double>(k_) * h_);
  const std::size_t base = record_.x.size();
  const std::size_t n = static_cast<std::size_t>(n_);
  for (auto* c : {&record_.x, &record_.v, &record_.u, &record_.e, &record_.e_rate})
    c->resize(base + n);  // within the reserved capacity: no allocation
  for (int s = 0; s < n_; ++s) {
    const std::size_t at = base + static_cast<std::size_t>(id_[s]);
    record_.x[at] = x_[s];
    record_.v[at] = v_[s];
    record_.u[at] = u_[s];
    if (s > 0) {
      const int p = parent_[s];
      record_.e[at] = x_[s] - x_[p] - offset_[s];
      record_.e_rate[at] = v_[s] - v_[p];
    } else {
      record_.e[at] = record_.e_rate[at] = 0;
    }
  }
}

// The leader's input may switch inside a step: split the step there so the motion stays exact.
void SampledTreeSimulation::step_leader(double t0, double h) {
  const auto& sw = leader_input_.switch_times;
  const double t1 = t0 + h;
  double t = t0, x = x_[0], v = v_[0], dist = 0;
  std::size_t idx = std::upper_bound(sw.begin(), sw.end(), t0) - sw.begin();
  while (t < t1) {
    const double u = leader_input_.values[idx];
    const double end = idx < sw.size() ? std::min(t1, sw[idx]) : t1;
    const double d = end - t;
    const double v1 = v + u * d;
    const double dx = dynamics::displacement(v, u, d);
    dist += step_distance(dx, v, v1, u);
    x += dx;
    v = v1;
    t = end;
    if (idx < sw.size() && end >= sw[idx]) ++idx;
  }
  x_[0] = x;
  v_[0] = v;
  distance_[0] += dist;
}

void SampledTreeSimulation::advance(long steps) {
  const long end = std::min(steps_total_, k_ + std::max(0L, steps));
  const double h = h_, half_h2 = half_h2_;
  const double tol_p = o_.consensus_position_tolerance, tol_v = o_.consensus_velocity_tolerance;
  const double radius = o_.handoff ? o_.handoff_radius : -1.0;  // -1: never hands off
  const double kp = o_.pid.kp, ki = o_.pid.ki, kd = o_.pid.kd;
  const long re = o_.record_every;
  double* x = x_.data();
  double* v = v_.data();
  double* u = u_.data();
  double* integral = integral_.data();
  std::uint8_t* pid = pid_.data();
  const int* parent = parent_.data();
  const double* beta = beta_.data();
  const double* offset = offset_.data();
  const double* path_offset = path_offset_.data();
  const double* sigma = sigma_.data();
  const double* sigma_f = sigma_formation_.data();
  long* handoff_step = handoff_step_.data();
  long* last_violation = last_violation_step_.data();
  long* first_entry = first_entry_step_.data();
  double* distance = distance_.data();
  double* overshoot = overshoot_.data();
  double* formation_overshoot = formation_overshoot_.data();
  double* separation = separation_.data();

  for (; k_ < end; ++k_) {
    const long k = k_;
    const double x_leader = x[0];
    u[0] = leader_input_.at(static_cast<double>(k) * h);
    const bool recording = re > 0 && k % re == 0;
    if (recording) sample_record();  // states of t_k; the inputs are filled in after the pass
    // Children have larger slots than their parents, so walking the slots downwards updates
    // every agent after all its children have read its state at t_k: one synchronous pass.
    for (int s = n_ - 1; s >= 1; --s) {
      const int p = parent[s];
      const double xi = x[s], vi = v[s];
      const double e = xi - x[p] - offset[s];
      const double e_rate = vi - v[p];
      // Statistics of the sample t_k.
      const bool violates = std::abs(e) > tol_p || std::abs(e_rate) > tol_v;
      last_violation[s] = violates ? k : last_violation[s];
      first_entry[s] = (first_entry[s] < 0 && !violates) ? k : first_entry[s];
      overshoot[s] = std::max(overshoot[s], -sigma[s] * e);
      formation_overshoot[s] =
          std::max(formation_overshoot[s], -sigma_f[s] * (xi - x_leader - path_offset[s]));
      separation[s] = std::max(separation[s], std::abs(xi - x[p]));
      // The input held over [t_k, t_k+1).
      if (!pid[s] && std::abs(e) <= radius) {
        pid[s] = 1;
        handoff_step[s] = k;
      }
      double ui;
      if (pid[s]) {
        const double raw = -(kp * e + kd * e_rate + ki * integral[s]);
        ui = std::clamp(raw, -beta[s], beta[s]);
        if (ui == raw) integral[s] += e * h;  // conditional integration: no wind-up
      } else {
        const solvers::PursuitLink link{s, p, beta[s], beta[p]};
        ui = solvers::pursuit_acceleration(link, e, e_rate);
      }
      u[s] = ui;
      const double dx = vi * h + ui * half_h2;
      const double v1 = vi + ui * h;
      distance[s] += step_distance(dx, vi, v1, ui);
      x[s] = xi + dx;
      v[s] = v1;
    }
    if (recording) {
      const std::size_t base = record_.u.size() - static_cast<std::size_t>(n_);
      for (int s = 0; s < n_; ++s) record_.u[base + static_cast<std::size_t>(id_[s])] = u[s];
    }
    step_leader(static_cast<double>(k) * h, h);
  }
  if (k_ == steps_total_ && re > 0 &&
      (record_.t.empty() || record_.t.back() < static_cast<double>(k_) * h - 0.5 * h))
    sample_record();  // the final state
}

SampledTreeResult SampledTreeSimulation::result() const {
  SampledTreeResult r;
  r.steps = k_;
  r.end_time = static_cast<double>(k_) * h_;
  r.agents.resize(n_);
  r.all_handed_off = r.all_consensus = true;
  double worst = 0;
  for (int s = 0; s < n_; ++s) {
    AgentOutcome& a = r.agents[id_[s]];
    a.agent = id_[s];
    a.depth = depth_[s];
    a.distance = distance_[s];
    a.final_position = x_[s];
    a.final_velocity = v_[s];
    if (s == 0) continue;
    const int p = parent_[s];
    a.parent = id_[p];
    // The current (last) sample is observed here; advance() observed the earlier ones.
    const double e = x_[s] - x_[p] - offset_[s], e_rate = v_[s] - v_[p];
    a.final_error = e;
    a.final_error_rate = e_rate;
    a.overshoot = std::max(overshoot_[s], -sigma_[s] * e);
    a.formation_overshoot =
        std::max(formation_overshoot_[s], -sigma_formation_[s] * (x_[s] - x_[0] - path_offset_[s]));
    a.max_separation = std::max(separation_[s], std::abs(x_[s] - x_[p]));
    if (handoff_step_[s] >= 0) a.handoff_time = static_cast<double>(handoff_step_[s]) * h_;
    const bool violates = std::abs(e) > o_.consensus_position_tolerance ||
                          std::abs(e_rate) > o_.consensus_velocity_tolerance;
    if (!violates) a.consensus_time = static_cast<double>(last_violation_step_[s] + 1) * h_;
    if (first_entry_step_[s] >= 0)
      a.capture_time = static_cast<double>(first_entry_step_[s]) * h_;
    else if (!violates)
      a.capture_time = a.consensus_time;  // entered at the final sample
    r.all_handed_off = r.all_handed_off && a.handed_off();
    r.all_consensus = r.all_consensus && a.reached_consensus();
    if (a.reached_consensus()) worst = std::max(worst, a.consensus_time);
  }
  r.consensus_time = r.all_consensus ? worst : kNaN;
  r.record = record_;
  return r;
}

SampledTreeResult simulate_sampled_tree(const SampledTreeSetup& setup,
                                        const SampledTreeOptions& options) {
  SampledTreeSimulation sim(setup, options);
  sim.advance(sim.steps_total());
  return sim.result();
}

DifferenceTrajectory difference_trajectory(const SampledTreeRecord& record, int follower) {
  if (follower < 0 || follower >= record.agents)
    throw std::invalid_argument("difference_trajectory: agent " + std::to_string(follower) +
                                " is not in the record of " + std::to_string(record.agents) +
                                " agents");
  DifferenceTrajectory d;
  for (std::size_t j = 0; j < record.samples(); ++j) {
    d.t.push_back(record.t[j]);
    d.e.push_back(record.at(record.e, j, follower));
    d.e_rate.push_back(record.at(record.e_rate, j, follower));
  }
  return d;
}

namespace {

void validate_trajectory(const DifferenceTrajectory& d, const char* name) {
  const auto fail = [&](const std::string& what) {
    throw std::invalid_argument(std::string("rms_deviation: trajectory ") + name + ": " + what);
  };
  if (d.t.empty()) fail("has no samples");
  if (d.e.size() != d.t.size() || d.e_rate.size() != d.t.size()) fail("column sizes differ");
  if (std::abs(d.t.front()) > 1e-12) fail("does not start at t = 0");
  for (std::size_t k = 1; k < d.t.size(); ++k)
    if (!(d.t[k] > d.t[k - 1])) fail("times are not increasing at sample " + std::to_string(k));
}

// Evaluates d at t, moving the interval cursor k forwards (t is non-decreasing across calls).
void evaluate(const DifferenceTrajectory& d, double t, std::size_t& k, double& e, double& e_rate) {
  const std::size_t last = d.t.size() - 1;
  while (k < last && d.t[k + 1] <= t) ++k;
  if (k == last) {
    e = d.e[last];
    e_rate = d.e_rate[last];
    return;
  }
  const double h = d.t[k + 1] - d.t[k], tau = t - d.t[k];
  const double a = (d.e_rate[k + 1] - d.e_rate[k]) / h;
  const auto moved = dynamics::exact_step(d.e[k], d.e_rate[k], a, tau);
  e = moved.position;
  e_rate = moved.velocity;
}

}  // namespace

TrajectoryDeviation rms_deviation(const DifferenceTrajectory& a, const DifferenceTrajectory& b,
                                  double grid_step) {
  validate_trajectory(a, "a");
  validate_trajectory(b, "b");
  if (!std::isfinite(grid_step) || !(grid_step > 0)) {
    std::ostringstream m;
    m << "rms_deviation: grid_step = " << grid_step << " s is invalid; it must be finite and > 0";
    throw std::invalid_argument(m.str());
  }
  const double end = std::min(a.t.back(), b.t.back());
  std::size_t ka = 0, kb = 0;
  double sp = 0, sv = 0;
  TrajectoryDeviation out;
  for (long j = 0;; ++j) {
    const double t = static_cast<double>(j) * grid_step;
    if (t > end + 1e-12) break;
    double ea, va, eb, vb;
    evaluate(a, t, ka, ea, va);
    evaluate(b, t, kb, eb, vb);
    sp += (ea - eb) * (ea - eb);
    sv += (va - vb) * (va - vb);
    ++out.points;
  }
  out.position = std::sqrt(sp / out.points);
  out.velocity = std::sqrt(sv / out.points);
  out.combined = std::hypot(out.position, out.velocity);
  return out;
}

}  // namespace mast::problems
