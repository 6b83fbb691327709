#include "mast/problems/consensus_tracking/exact_tree_simulation.hpp"
#include "mast/dynamics/double_integrator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace mast::problems {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double sgn(double x) { return static_cast<double>((x > 0) - (x < 0)); }

struct Link {
  int agent = -1, parent = -1;   // ids
  int parent_slot = -1;          // index of the parent in the top-down arrays (-1: leader)
  double beta = 0, b = 0;        // beta_i and beta_i - beta_p, m/s^2
  LinkMode mode = LinkMode::bang;
  double sigma = 0;              // bang sign
  double branch = 0;             // sign of zdot on the curve while sliding: z'' = -branch b
  double z = 0, zdot = 0;        // difference state
  double accel = 0;              // z'' in the current segment
  double input = 0;              // u_i in the current segment
  double next_event = kInf;      // absolute time
};

// Smallest root in [lo, hi] of A t^2 + B t + C (or +infinity), computed without cancellation.
double first_root_in(double A, double B, double C, double lo, double hi) {
  double r1, r2;
  if (A == 0) {
    if (B == 0) return std::numeric_limits<double>::infinity();
    r1 = r2 = -C / B;
  } else {
    const double disc = B * B - 4 * A * C;
    if (disc < 0) {  // no crossing; a rounded double root shows as a tiny negative disc
      r1 = r2 = -B / (2 * A);
      const double v = (A * r1 + B) * r1 + C;
      if (std::abs(v) > 1e-12 * (std::abs(C) + std::abs(B * r1) + 1e-300))
        return std::numeric_limits<double>::infinity();
    } else {
      const double q = -0.5 * (B + (B >= 0 ? 1 : -1) * std::sqrt(disc));
      r1 = q / A;
      r2 = q != 0 ? C / q : r1;
      if (r1 > r2) std::swap(r1, r2);
    }
  }
  if (r1 >= lo && r1 <= hi) return r1;
  if (r2 >= lo && r2 <= hi) return r2;
  return std::numeric_limits<double>::infinity();
}

// Delay until a bang arc (constant z'' = a) meets the switching curve s = z + zdot|zdot|/(2b) =
// 0. zdot(t) = zdot + a t changes sign at most once, at t0 = -zdot/a; on each side s is the
// quadratic z(t) + rho zdot(t)^2 / (2b) with rho the sign of zdot there. The arc can meet
// either branch: a parent that helps (|z''| > b) can bring it to the branch it is moving along.
double curve_hit_delay(double z, double zdot, double a, double b) {
  const auto root = [&](double rho, double lo, double hi) {
    const double A = 0.5 * a + rho * a * a / (2 * b);
    const double B = zdot + rho * zdot * a / b;
    const double C = z + rho * zdot * zdot / (2 * b);
    return first_root_in(A, B, C, lo, hi);
  };
  const double t0 = (a != 0) ? -zdot / a : -1;
  if (t0 > 0) {
    const double first = root(zdot > 0 ? 1 : -1, 0, t0);
    if (std::isfinite(first)) return first;
    return root(a > 0 ? 1 : -1, t0, kInf);
  }
  const double rho = (zdot != 0) ? (zdot > 0 ? 1 : -1) : (a > 0 ? 1 : -1);
  const double r = root(rho, 0, kInf);
  return std::isfinite(r) ? r : 0;  // rounding left no crossing: the arc is on the curve now
}

}  // namespace

ExactTreeRun simulate_tree_exact(const PursuitTree& tree, const std::vector<AxisState>& states,
                                 const dynamics::PiecewiseConstantInput& leader_input,
                                 const ExactTreeOptions& options) {
  validate_pursuit_tree(tree);
  if (static_cast<int>(states.size()) != tree.size())
    throw std::invalid_argument("simulate_tree_exact: " + std::to_string(states.size()) +
                                " states for " + std::to_string(tree.size()) + " agents");
  for (int i = 0; i < tree.size(); ++i)
    if (!std::isfinite(states[i].position) || !std::isfinite(states[i].velocity))
      throw std::invalid_argument("simulate_tree_exact: agent " + std::to_string(i) +
                                  " has a non-finite state");
  const double beta0 = tree.accel_bound[tree.leader];
  leader_input.validate("leader input of agent " + std::to_string(tree.leader), beta0);
  if (!(options.horizon_s > 0))
    throw std::invalid_argument("simulate_tree_exact: horizon_s must be > 0");
  if (!std::is_sorted(options.sample_times.begin(), options.sample_times.end()))
    throw std::invalid_argument("simulate_tree_exact: sample_times must be ascending");

  const std::vector<int> order = top_down_order(tree);
  std::vector<int> slot(tree.size(), -1);
  for (std::size_t k = 1; k < order.size(); ++k) slot[order[k]] = static_cast<int>(k) - 1;

  ExactTreeRun run;
  std::vector<Link> links(order.size() - 1);
  for (std::size_t k = 1; k < order.size(); ++k) {
    Link& l = links[k - 1];
    l.agent = order[k];
    l.parent = tree.parent[l.agent];
    l.parent_slot = slot[l.parent];
    l.beta = tree.accel_bound[l.agent];
    l.b = l.beta - tree.accel_bound[l.parent];
    const AxisState d = link_difference(tree, states, l.agent);
    l.z = d.position;
    l.zdot = d.velocity;
    const auto link = tree_link(tree, l.agent);
    LinkOutcome out{l.agent, l.parent};
    out.max_abs_separation = std::abs(l.z);
    if (l.z == 0 && l.zdot == 0) {
      l.mode = LinkMode::captured;
      out.capture_time = 0;
    } else if (solvers::on_switching_curve(l.z, l.zdot, 0, 0, l.b)) {
      l.mode = LinkMode::sliding;
      l.branch = sgn(l.zdot);
    } else {
      l.mode = LinkMode::bang;
      l.sigma = solvers::pursuit_feedback_sign(link, l.z, l.zdot);
      out.first_sign = static_cast<int>(l.sigma);
    }
    run.links.push_back(out);
  }

  double x0 = states[tree.leader].position, v0 = states[tree.leader].velocity;
  std::size_t next_switch = 0, next_sample = 0;
  double t = 0;
  // The states h seconds into the current segment (every acceleration is constant there).
  auto record = [&](double time, double h, double u0) {
    TreeSample s;
    s.time = time;
    s.states.resize(tree.size());
    s.inputs.assign(tree.size(), 0.0);
    const auto leader = dynamics::exact_step(x0, v0, u0, h);
    s.states[tree.leader] = {leader.position, leader.velocity};
    s.inputs[tree.leader] = u0;
    for (const Link& l : links) {  // top-down: the parent is already filled in
      const AxisState& p = s.states[l.parent];
      const auto z = dynamics::exact_step(l.z, l.zdot, l.accel, h);
      s.states[l.agent] = {p.position + z.position, p.velocity + z.velocity};
      s.inputs[l.agent] = l.input;
    }
    run.samples.push_back(std::move(s));
  };

  while (true) {
    while (next_switch < leader_input.switch_times.size() &&
           leader_input.switch_times[next_switch] <= t)
      ++next_switch;
    const double u0 = leader_input.values[next_switch];
    // Inputs top-down for this segment, then each link's next event.
    bool all_captured = true;
    double t_next = std::min(options.horizon_s,
                             next_switch < leader_input.switch_times.size()
                                 ? leader_input.switch_times[next_switch]
                                 : kInf);
    for (Link& l : links) {
      const double up = l.parent_slot < 0 ? u0 : links[l.parent_slot].input;
      switch (l.mode) {
        case LinkMode::bang:
          l.input = l.sigma * l.beta;
          l.accel = l.input - up;
          l.next_event = t + curve_hit_delay(l.z, l.zdot, l.accel, l.b);
          break;
        case LinkMode::sliding:
          l.accel = -l.branch * l.b;
          l.input = up + l.accel;
          l.next_event = t + std::abs(l.zdot) / l.b;
          break;
        case LinkMode::captured:
          l.accel = 0;
          l.input = up;
          l.next_event = kInf;
          break;
      }
      all_captured = all_captured && l.mode == LinkMode::captured;
      t_next = std::min(t_next, l.next_event);
    }
    // Once every link is captured only the samples remain: run on to the last one.
    if (all_captured && next_sample < options.sample_times.size())
      t_next = std::min(t_next, std::max(t, options.sample_times.back()));
    // Samples due before the next event are taken on the way.
    while (next_sample < options.sample_times.size() && options.sample_times[next_sample] <= t_next) {
      const double ts = options.sample_times[next_sample++];
      if (ts < t) continue;
      record(ts, ts - t, u0);
    }
    if (all_captured) run.all_captured = true;
    if (all_captured && next_sample >= options.sample_times.size()) break;
    if (t >= options.horizon_s) {
      run.message = "not every link was captured by the horizon " +
                    std::to_string(options.horizon_s) + " s";
      break;
    }
    if (++run.events > options.max_events) {
      run.message = "more than max_events = " + std::to_string(options.max_events) + " events";
      break;
    }
    // Advance every state exactly to t_next, tracking max |z| (the extreme of a quadratic is at
    // an end or where zdot = 0).
    const double h = t_next - t;
    for (std::size_t k = 0; k < links.size(); ++k) {
      Link& l = links[k];
      LinkOutcome& out = run.links[k];
      if (l.accel != 0) {
        const double tv = -l.zdot / l.accel;
        if (tv > 0 && tv < h) {
          const double zv = l.z + dynamics::displacement(l.zdot, l.accel, tv);
          if (std::abs(zv) > out.max_abs_separation) {
            out.max_abs_separation = std::abs(zv);
            out.max_abs_separation_time = t + tv;
          }
        }
      }
      const auto z = dynamics::exact_step(l.z, l.zdot, l.accel, h);
      l.z = z.position;
      l.zdot = z.velocity;
      if (std::abs(l.z) > out.max_abs_separation) {
        out.max_abs_separation = std::abs(l.z);
        out.max_abs_separation_time = t_next;
      }
    }
    const auto leader = dynamics::exact_step(x0, v0, u0, h);
    x0 = leader.position;
    v0 = leader.velocity;
    t = t_next;
    // Mode changes for the links whose event is now (a relative slack absorbs rounding).
    const double slack = 1e-12 * std::max(1.0, t);
    for (std::size_t k = 0; k < links.size(); ++k) {
      Link& l = links[k];
      if (l.next_event > t + slack) continue;
      if (l.mode == LinkMode::bang) {
        l.mode = LinkMode::sliding;
        l.branch = sgn(l.zdot);
        run.links[k].curve_time = t;
        if (std::abs(l.zdot) <= slack * l.b) l.mode = LinkMode::captured;  // hit at the origin
      } else if (l.mode == LinkMode::sliding) {
        l.mode = LinkMode::captured;
      }
      if (l.mode == LinkMode::captured) {
        l.z = l.zdot = 0;  // the curve ends at the origin; remove rounding drift
        run.links[k].capture_time = t;
      }
    }
  }
  if (run.all_captured) {
    run.consensus_time = 0;
    for (const auto& out : run.links) run.consensus_time = std::max(run.consensus_time, out.capture_time);
  }
  return run;
}

dynamics::PiecewiseConstantInput forcing_leader_input(const PursuitTree& tree,
                                                      const TreeTimeBound& bound, int follower) {
  const auto find = [&](int agent) -> const LinkTime& {
    for (const auto& l : bound.links)
      if (l.follower == agent) return l;
    throw std::invalid_argument("forcing_leader_input: agent " + std::to_string(agent) +
                                " is not a follower of the tree");
  };
  const LinkTime& target = find(follower);
  if (!target.certified)
    throw std::invalid_argument("forcing_leader_input: the worst case of agent " +
                                std::to_string(follower) + " (parent agent " +
                                std::to_string(target.parent) +
                                ") is not certified to be attainable by the leader");
  if (target.first_sign == 0 || target.first_arc == 0)
    return dynamics::PiecewiseConstantInput::constant(0);  // its time does not depend on u_0
  int first = follower;  // the path's first link below the leader
  while (tree.parent.at(first) != tree.leader) first = tree.parent.at(first);
  const LinkTime& top = find(first);
  const double beta0 = tree.accel_bound[tree.leader];
  return {{top.first_arc}, {top.first_sign * beta0, -top.first_sign * beta0}};
}

}  // namespace mast::problems
