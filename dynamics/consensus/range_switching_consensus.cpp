#include "mast/dynamics/consensus/range_switching_consensus.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "mast/dynamics/integrators/rk4.hpp"
#include "mast/dynamics/integrators/root_finding.hpp"
#include "mast/dynamics/integrators/scalar_value.hpp"

namespace mast::dynamics {
namespace {

using Edges = std::vector<std::pair<int, int>>;

[[noreturn]] void bad(const std::string& what, double value, const char* limit) {
  std::ostringstream msg;
  msg << "range switching consensus: " << what << " = " << value << " must be " << limit;
  throw std::invalid_argument(msg.str());
}

void require_positive(const char* name, double value, const char* unit) {
  if (!(std::isfinite(value) && value > 0))
    bad(std::string(name) + " (" + unit + ")", value, "finite and > 0");
}

void validate(const SwarmState& s, double horizon, const RangeSwitchingOptions& o) {
  require_positive("range", o.range, "m");
  require_positive("damping gamma", o.damping, "1/s");
  require_positive("step", o.step, "s");
  require_positive("output_interval", o.output_interval, "s");
  require_positive("event_time_tolerance", o.event_time_tolerance, "s");
  require_positive("simultaneity_tolerance", o.simultaneity_tolerance, "s");
  if (!(std::isfinite(o.hysteresis) && o.hysteresis >= 0))
    bad("hysteresis", o.hysteresis, "finite and >= 0");
  if (!(o.max_speed > 0)) bad("max_speed (m/s)", o.max_speed, "> 0 (infinity: no limit)");
  if (!(std::isfinite(horizon) && horizon >= 0)) bad("horizon (s)", horizon, "finite and >= 0");
  if (o.max_switches < 1) bad("max_switches", o.max_switches, ">= 1");
  const Eigen::Index n = s.position.rows();
  if (n < 1) bad("number of agents (position rows)", static_cast<double>(n), ">= 1");
  if (s.velocity.rows() != n)
    bad("velocity rows", static_cast<double>(s.velocity.rows()),
        ("equal to the position rows (" + std::to_string(n) + ")").c_str());
  for (Eigen::Index i = 0; i < n; ++i)
    for (int a = 0; a < 2; ++a) {
      const char* axis = a == 0 ? "x" : "y";
      if (!std::isfinite(s.position(i, a)))
        bad("initial position " + std::string(axis) + " of agent " + std::to_string(i),
            s.position(i, a), "finite");
      if (!std::isfinite(s.velocity(i, a)))
        bad("initial velocity " + std::string(axis) + " of agent " + std::to_string(i),
            s.velocity(i, a), "finite");
    }
}

// The integrated state is x = [p_x; p_y; v_x; v_y] (4n).
Eigen::VectorXd pack(const SwarmState& s) {
  const Eigen::Index n = s.position.rows();
  Eigen::VectorXd x(4 * n);
  x << s.position.col(0), s.position.col(1), s.velocity.col(0), s.velocity.col(1);
  return x;
}

SwarmState unpack(const Eigen::VectorXd& x, Eigen::Index n) {
  SwarmState s{Eigen::MatrixX2d(n, 2), Eigen::MatrixX2d(n, 2)};
  s.position << x.segment(0, n), x.segment(n, n);
  s.velocity << x.segment(2 * n, n), x.segment(3 * n, n);
  return s;
}

double distance(const Eigen::VectorXd& x, Eigen::Index n, int i, int j) {
  return std::hypot(x(i) - x(j), x(n + i) - x(n + j));
}

/// v' = gamma (sat(c) - v) with the commanded velocity c = -L p / gamma (see the header).
struct SaturatedConsensus {
  const Eigen::MatrixXd& L;
  double gamma, max_speed;
  Eigen::Index n;

  Eigen::VectorXd operator()(double, const Eigen::VectorXd& x) const {
    Eigen::VectorXd d(4 * n);  // the only allocation: RK4 calls this 4 times a step
    d.head(2 * n) = x.tail(2 * n);
    auto cx = d.segment(2 * n, n), cy = d.segment(3 * n, n);
    cx.noalias() = L * x.segment(0, n);
    cy.noalias() = L * x.segment(n, n);
    cx /= -gamma;
    cy /= -gamma;
    if (std::isfinite(max_speed))
      for (Eigen::Index i = 0; i < n; ++i) {
        const double speed = std::hypot(cx(i), cy(i));
        if (speed > max_speed) {
          cx(i) *= max_speed / speed;
          cy(i) *= max_speed / speed;
        }
      }
    cx = gamma * (cx - x.segment(2 * n, n));
    cy = gamma * (cy - x.segment(3 * n, n));
    return d;
  }
};

std::vector<double> sample_times(double horizon, double dt) {
  std::vector<double> out;
  for (long k = 0;; ++k) {
    const double t = static_cast<double>(k) * dt;
    if (t > horizon - 1e-12 * std::max(1.0, horizon)) break;
    out.push_back(t);
  }
  out.push_back(horizon);  // the end, also when it is (within rounding) a multiple of dt
  return out;
}

}  // namespace

std::vector<double> RangeSwitchingTrace::switching_times() const {
  std::vector<double> out;
  for (const GraphSwitch& s : switches) out.push_back(s.t);
  return out;
}

std::vector<double> RangeSwitchingTrace::dwell_times() const {
  std::vector<double> out;
  for (const GraphInterval& i : intervals) out.push_back(i.dwell());
  return out;
}

CommunicationGraph range_graph(const Eigen::MatrixX2d& positions, double range) {
  std::vector<Eigen::Vector2d> p(static_cast<std::size_t>(positions.rows()));
  for (Eigen::Index i = 0; i < positions.rows(); ++i) p[i] = positions.row(i).transpose();
  return communication_graph(p, range);
}

CommunicationGraph range_graph(const Eigen::MatrixX2d& positions, double range, double hysteresis,
                               const CommunicationGraph& previous) {
  if (!(std::isfinite(hysteresis) && hysteresis >= 0))
    bad("hysteresis", hysteresis, "finite and >= 0");
  if (previous.size() != positions.rows())
    bad("agents in the previous graph", previous.size(),
        ("equal to the position rows (" + std::to_string(positions.rows()) + ")").c_str());
  CommunicationGraph g = range_graph(positions, range);  // validates range and positions
  const double keep = range * (1 + hysteresis);
  const int n = g.size();
  Edges edges = edge_list(g);
  for (int i = 0; i < n; ++i)
    for (int j : previous.neighbours[i])
      if (i < j && !g.adjacent(i, j) && (positions.row(i) - positions.row(j)).norm() <= keep)
        edges.emplace_back(i, j);
  return graph_from_edges(n, edges);
}

Edges edge_list(const CommunicationGraph& graph) {
  Edges out;
  for (int i = 0; i < graph.size(); ++i)
    for (int j : graph.neighbours[i])
      if (i < j) out.emplace_back(i, j);
  return out;  // ascending: i increases, each list is sorted
}

Eigen::MatrixX2d predicted_limits(const Eigen::MatrixXd& L, const SwarmState& state,
                                  double damping) {
  const Eigen::Index n = L.rows();
  if (L.cols() != n || state.position.rows() != n || state.velocity.rows() != n)
    throw std::invalid_argument("predicted_limits: L (" + std::to_string(L.rows()) + " x " +
                                std::to_string(L.cols()) + ") and the state (" +
                                std::to_string(state.position.rows()) + " agents) do not match");
  // Connected components of the graph behind L; L is block diagonal over them and each block is
  // the component's own interaction matrix (degrees count neighbours inside the component).
  std::vector<int> component(n, -1);
  Eigen::MatrixX2d out(n, 2);
  for (Eigen::Index root = 0; root < n; ++root) {
    if (component[root] >= 0) continue;
    std::vector<int> members{static_cast<int>(root)};
    component[root] = static_cast<int>(root);
    for (std::size_t k = 0; k < members.size(); ++k)
      for (Eigen::Index j = 0; j < n; ++j)
        if (component[j] < 0 && (L(members[k], j) != 0 || L(j, members[k]) != 0)) {
          component[j] = static_cast<int>(root);
          members.push_back(static_cast<int>(j));
        }
    std::sort(members.begin(), members.end());
    const Eigen::MatrixXd block = L(members, members);
    for (int a = 0; a < 2; ++a) {
      const double limit = consensus_point(block, state.position.col(a)(members),
                                           state.velocity.col(a)(members), damping);
      for (int i : members) out(i, a) = limit;
    }
  }
  return out;
}

RangeSwitchingTrace simulate_range_switching_consensus(const SwarmState& initial, double horizon,
                                                       const RangeSwitchingOptions& o) {
  validate(initial, horizon, o);
  const Eigen::Index n = initial.position.rows();
  const double make_at = o.range, break_at = o.range * (1 + o.hysteresis);
  RangeSwitchingTrace trace;

  CommunicationGraph graph = range_graph(initial.position, o.range);
  Eigen::MatrixXd L = interaction_matrix(graph, o.form);
  const SaturatedConsensus f{L, o.damping, o.max_speed, n};  // holds L by reference

  // g of pair (i, j) changes sign when the pair switches: an unlinked pair (d > range, g < 0)
  // links at g >= 0; a linked pair (d <= range (1 + h), g <= 0) breaks at g > 0. Every step
  // starts with each pair on its own side (the switch handling below keeps that true), so
  // Brent's bracket [g(start), g(end)] is valid whenever `switched` holds at the step's end.
  auto g = [&](const Eigen::VectorXd& x, int i, int j) {
    const double d = distance(x, n, i, j);
    return graph.adjacent(i, j) ? d - break_at : make_at - d;
  };
  auto switched = [&](const Eigen::VectorXd& x, int i, int j) {
    const double v = g(x, i, j);
    return graph.adjacent(i, j) ? v > 0 : v >= 0;  // broken beyond break_at, made at make_at
  };
  auto visit = [&]() {
    Edges edges = edge_list(graph);
    for (std::size_t k = 0; k < trace.graphs.size(); ++k)
      if (trace.graphs[k].edges == edges) return static_cast<int>(k);
    bool connected = true;
    try {
      consensus_weights(L);
    } catch (const std::invalid_argument&) {
      connected = false;
    }
    trace.graphs.push_back({std::move(edges), graph, L, connected});
    return static_cast<int>(trace.graphs.size() - 1);
  };
  auto open_interval = [&](double t, const Eigen::VectorXd& x) {
    trace.intervals.push_back({t, t, visit(), predicted_limits(L, unpack(x, n), o.damping)});
  };

  const std::vector<double> times = sample_times(horizon, o.output_interval);
  std::size_t next_sample = 0;
  // Emits the samples in (t, t + s_end] of the step from (t, x); the last one is x_end.
  auto emit = [&](double t, const Eigen::VectorXd& x, double t_end, const Eigen::VectorXd& x_end) {
    for (; next_sample < times.size() && times[next_sample] <= t_end; ++next_sample) {
      const double ts = times[next_sample];
      trace.t.push_back(ts);
      trace.samples.push_back(unpack(ts == t_end ? x_end : rk4_step(f, t, x, ts - t), n));
    }
  };

  Eigen::VectorXd x = pack(initial);
  open_interval(0.0, x);
  emit(0.0, x, 0.0, x);
  double t_start = 0, t = 0;  // the step grid restarts at every switch
  long k = 0;
  while (t < horizon) {
    const double t_next = std::min(t_start + static_cast<double>(k + 1) * o.step, horizon);
    const double s_end = t_next - t;
    const Eigen::VectorXd x_end = rk4_step(f, t, x, s_end);
    // Unreachable for finite data; kept so that a NaN never passes for a result.
    if (!all_finite(x_end)) {
      trace.completed = false;
      trace.message = "the state is not finite at t = " + std::to_string(t_next) + " s";
      break;
    }
    std::vector<double> roots;
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j)
        if (switched(x_end, i, j)) {
          auto g_of_s = [&](double s) { return g(rk4_step(f, t, x, s), i, j); };
          roots.push_back(
              brent_root(g_of_s, 0.0, s_end, g(x, i, j), g(x_end, i, j), o.event_time_tolerance));
        }
    if (roots.empty()) {
      emit(t, x, t_next, x_end);
      x = x_end;
      t = t_next;
      ++k;
      continue;
    }
    // The first crossing, with any within simultaneity_tolerance of it; then moved forward (by
    // at most a few Brent brackets) until each of them is on its new side, so no crossing is
    // lost or found twice after the restart.
    const double first = *std::min_element(roots.begin(), roots.end());
    double s = first;
    for (double r : roots)
      if (r <= first + o.simultaneity_tolerance) s = std::max(s, r);
    Eigen::VectorXd x_sw = rk4_step(f, t, x, s);
    auto all_switched = [&](const Eigen::VectorXd& y) {
      std::size_t r = 0;
      for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j)
          if (switched(x_end, i, j) && roots[r++] <= s && !switched(y, i, j)) return false;
      return true;
    };
    for (double nudge = o.event_time_tolerance; !all_switched(x_sw) && s < s_end; nudge *= 2) {
      s = std::min(s_end, s + nudge);
      x_sw = s == s_end ? x_end : rk4_step(f, t, x, s);
    }
    const double t_sw = s == s_end ? t_next : t + s;
    emit(t, x, t_sw, x_sw);

    GraphSwitch sw;
    sw.t = t_sw;
    sw.position = unpack(x_sw, n).position;
    Edges edges;
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) {
        const bool linked = graph.adjacent(i, j), flips = switched(x_sw, i, j);
        if (flips) (linked ? sw.broken : sw.made).emplace_back(i, j);
        if (linked != flips) edges.emplace_back(i, j);
      }
    graph = graph_from_edges(static_cast<int>(n), edges);
    L = interaction_matrix(graph, o.form);
    trace.intervals.back().end = t_sw;
    trace.switches.push_back(std::move(sw));
    open_interval(t_sw, x_sw);
    x = x_sw;
    t = t_start = t_sw;
    k = 0;
    if (static_cast<int>(trace.switches.size()) >= o.max_switches && t < horizon) {
      trace.completed = false;
      trace.message = "max_switches = " + std::to_string(o.max_switches) +
                      " reached at t = " + std::to_string(t) + " s (chattering? add hysteresis)";
      break;
    }
  }
  trace.t_final = t;
  trace.final_state = unpack(x, n);
  trace.intervals.back().end = t;
  if (trace.t.empty() || trace.t.back() < t) {  // stopped early: end on the final state
    trace.t.push_back(t);
    trace.samples.push_back(trace.final_state);
  }
  return trace;
}

}  // namespace mast::dynamics
