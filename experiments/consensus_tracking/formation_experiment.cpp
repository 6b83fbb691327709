// Experiment 2 (thesis 5.6.4, Tables 5.1-5.3, Figs. 5.5-5.9): one leader and three followers in
// the plane, each axis an independent sampled min-max loop with the PID hand-off (thesis 5.6.1:
// the X and Y motions decouple into double integrators). Several cases per config, each with
// its own tree, start, offsets and leader input; the thesis's numbers sit beside each agent in
// the config and are printed next to the run's.
#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <vector>

#include "mast/experiments/consensus_tracking/consensus_config.hpp"
#include "mast/experiments/consensus_tracking/consensus_kinds.hpp"
#include "mast/solvers/closed_form/min_max_pursuit.hpp"
#include "mast/common/text.hpp"
#include "mast/experiments/results/json_number.hpp"

namespace mast::experiments {
using common::fixed;
namespace {

using namespace consensus_tracking;

constexpr int kAxes = 2;
const char* const kAxisName[kAxes] = {"x", "y"};

struct AgentConfig {
  int parent = -1;
  double pitch_limit_deg = 0;
  std::array<double, kAxes> initial{}, initial_velocity{}, offset{};
  // Thesis table values; NaN where the table prints "-" (negative in the config) or is absent.
  std::array<double, kAxes> thesis_final{NAN, NAN}, thesis_time{NAN, NAN}, thesis_distance{NAN, NAN};
};

struct CaseConfig {
  std::string name, title, thesis_table;
  std::vector<AgentConfig> agents;
  std::array<dynamics::PiecewiseConstantInput, kAxes> leader_input;

  problems::SampledTreeSetup axis_setup(int axis, double k_theta) const {
    problems::SampledTreeSetup s;
    const int n = static_cast<int>(agents.size());
    s.tree.leader = 0;
    for (int i = 0; i < n; ++i) {
      s.tree.parent.push_back(agents[i].parent);
      s.tree.accel_bound.push_back(k_theta * agents[i].pitch_limit_deg);
      s.initial.push_back({agents[i].initial[axis], agents[i].initial_velocity[axis]});
      s.offset.push_back(agents[i].offset[axis]);
    }
    s.leader_input = leader_input[axis];
    return s;
  }
};

struct FormationSetup {
  double k_theta = 0;
  problems::SampledTreeOptions loop;
  std::vector<CaseConfig> cases;
};

std::string pair_text(double a, double b, int digits = 2) {
  return "(" + fixed(a, digits) + ", " + fixed(b, digits) + ")";
}

class FormationExperiment : public Experiment {
 public:
  explicit FormationExperiment(FormationSetup s) : s_(std::move(s)) {}

  nlohmann::json inputs() const override {
    nlohmann::json cases = nlohmann::json::array();
    for (const auto& c : s_.cases) {
      nlohmann::json agents = nlohmann::json::array();
      for (const auto& a : c.agents)
        agents.push_back({{"parent", a.parent},
                          {"pitch_limit_deg", a.pitch_limit_deg},
                          {"accel_bound_mps2", s_.k_theta * a.pitch_limit_deg},
                          {"initial_m", a.initial},
                          {"initial_velocity_mps", a.initial_velocity},
                          {"offset_m", a.offset}});
      cases.push_back({{"name", c.name},
                       {"title", c.title},
                       {"thesis_table", c.thesis_table},
                       {"agents", agents},
                       {"leader_input", {{"x", input_json(c.leader_input[0])},
                                         {"y", input_json(c.leader_input[1])}}}});
    }
    return {{"vehicle", {{"k_theta_mps2_per_deg", s_.k_theta}}},
            {"loop", loop_inputs(s_.loop)},
            {"cases", cases}};
  }

  ExperimentResult run() const override {
    common::CsvTable agents_csv(
        {"case", "agent", "parent", "depth", "x0_m", "y0_m", "xf_m", "yf_m", "thesis_xf_m",
         "thesis_yf_m", "offset_x_m", "offset_y_m", "handoff_x_s", "handoff_y_s", "consensus_x_s",
         "consensus_y_s", "thesis_consensus_x_s", "thesis_consensus_y_s", "distance_x_m",
         "distance_y_m", "thesis_distance_x_m", "thesis_distance_y_m", "overshoot_x_m",
         "overshoot_y_m", "formation_overshoot_x_m", "formation_overshoot_y_m",
         "max_separation_x_m", "max_separation_y_m"});
    common::CsvTable traj({"case", "agent", "t_s", "x_m", "y_m", "vx_mps", "vy_mps", "ux_mps2",
                            "uy_mps2", "ex_m", "ey_m"});
    std::ostringstream md;
    nlohmann::json cases_out = nlohmann::json::array();
    nlohmann::json names = nlohmann::json::array();
    bool all_ok = true;
    for (std::size_t ci = 0; ci < s_.cases.size(); ++ci) {
      const CaseConfig& c = s_.cases[ci];
      std::array<problems::SampledTreeResult, kAxes> r;
      nlohmann::json existence = nlohmann::json::array();
      for (int ax = 0; ax < kAxes; ++ax) {
        const auto setup = c.axis_setup(ax, s_.k_theta);
        r[ax] = problems::simulate_sampled_tree(setup, s_.loop);
        if (std::isfinite(s_.loop.communication_radius))
          for (int i = 1; i < static_cast<int>(c.agents.size()); ++i) {
            const auto z = problems::link_difference(setup.tree, setup.initial, i);
            const auto check = solvers::check_pursuit_existence(
                problems::tree_link(setup.tree, i), z.position, z.velocity, s_.loop.communication_radius);
            existence.push_back({{"axis", kAxisName[ax]}, {"agent", i}, {"holds", check.holds()},
                                 {"message", check.message}});
          }
      }
      const int n = static_cast<int>(c.agents.size());
      const auto& rx = r[0].record;
      const auto& ry = r[1].record;
      for (std::size_t j = 0; j < rx.samples(); ++j)
        for (int i = 0; i < n; ++i)
          traj.add_row({double(ci), double(i), rx.t[j], rx.at(rx.x, j, i), ry.at(ry.x, j, i),
                        rx.at(rx.v, j, i), ry.at(ry.v, j, i), rx.at(rx.u, j, i), ry.at(ry.u, j, i),
                        rx.at(rx.e, j, i), ry.at(ry.e, j, i)});
      md << "### " << c.title << "\n\n"
         << "| agent | parent | initial (m) | final (m) | thesis final (m) | offset x, y (m) | "
            "consensus time x, y (s) | thesis x, y (s) | hand-off x, y (s) | distance x, y (m) | "
            "thesis x, y (m) | formation overshoot x, y (m) |\n"
         << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
      nlohmann::json agents_out = nlohmann::json::array();
      std::vector<double> overshoot_by_depth;
      bool case_ok = r[0].all_handed_off && r[1].all_handed_off && r[0].all_consensus &&
                     r[1].all_consensus;
      for (int i = 0; i < n; ++i) {
        const AgentConfig& a = c.agents[i];
        const auto& ox = r[0].agents[i];
        const auto& oy = r[1].agents[i];
        agents_csv.add_row({double(ci), double(i), double(a.parent), double(ox.depth), a.initial[0],
                            a.initial[1], ox.final_position, oy.final_position, a.thesis_final[0],
                            a.thesis_final[1], a.offset[0], a.offset[1], ox.handoff_time,
                            oy.handoff_time, ox.consensus_time, oy.consensus_time, a.thesis_time[0],
                            a.thesis_time[1], ox.distance, oy.distance, a.thesis_distance[0],
                            a.thesis_distance[1], ox.overshoot, oy.overshoot, ox.formation_overshoot,
                            oy.formation_overshoot, ox.max_separation, oy.max_separation});
        const bool leader = i == 0;
        md << "| a_" << i << " | " << (leader ? "-" : "a_" + std::to_string(a.parent)) << " | "
           << pair_text(a.initial[0], a.initial[1]) << " | "
           << pair_text(ox.final_position, oy.final_position) << " | "
           << pair_text(a.thesis_final[0], a.thesis_final[1]) << " | "
           << (leader ? "-" : pair_text(a.offset[0], a.offset[1])) << " | "
           << (leader ? "-" : pair_text(ox.consensus_time, oy.consensus_time)) << " | "
           << (leader ? "-" : pair_text(a.thesis_time[0], a.thesis_time[1])) << " | "
           << (leader ? "-" : pair_text(ox.handoff_time, oy.handoff_time)) << " | "
           << pair_text(ox.distance, oy.distance) << " | "
           << pair_text(a.thesis_distance[0], a.thesis_distance[1]) << " | "
           << (leader ? "-" : pair_text(ox.formation_overshoot, oy.formation_overshoot, 3)) << " |\n";
        if (!leader) {
          if (static_cast<int>(overshoot_by_depth.size()) < ox.depth) overshoot_by_depth.resize(ox.depth, 0.0);
          double& d = overshoot_by_depth[ox.depth - 1];
          d = std::max({d, ox.formation_overshoot, oy.formation_overshoot});
        }
        agents_out.push_back(
            {{"agent", i},
             {"parent", a.parent},
             {"depth", ox.depth},
             {"final_m", {ox.final_position, oy.final_position}},
             {"handoff_time_s", {number_or_null(ox.handoff_time), number_or_null(oy.handoff_time)}},
             {"consensus_time_s", {number_or_null(ox.consensus_time), number_or_null(oy.consensus_time)}},
             {"distance_m", {ox.distance, oy.distance}},
             {"overshoot_m", {ox.overshoot, oy.overshoot}},
             {"formation_overshoot_m", {ox.formation_overshoot, oy.formation_overshoot}},
             {"max_separation_m", {ox.max_separation, oy.max_separation}}});
      }
      md << "\n";
      all_ok = all_ok && case_ok;
      names.push_back({{"case", ci}, {"name", c.name}, {"title", c.title}});
      cases_out.push_back({{"name", c.name},
                           {"thesis_table", c.thesis_table},
                           {"all_handed_off", r[0].all_handed_off && r[1].all_handed_off},
                           {"all_consensus", r[0].all_consensus && r[1].all_consensus},
                           {"consensus_time_s", {number_or_null(r[0].consensus_time),
                                                 number_or_null(r[1].consensus_time)}},
                           {"max_formation_overshoot_by_depth_m", overshoot_by_depth},
                           {"existence_5_8", existence},
                           {"agents", agents_out}});
    }
    ExperimentResult result;
    result.tables = {{"agents.csv", agents_csv}, {"trajectories.csv", traj}};
    result.texts = {{"formation.md", md.str()}, {"cases.json", names.dump(2) + "\n"}};
    result.outputs = {{"cases", cases_out}, {"all_followers_reached_consensus", all_ok}};
    result.success = all_ok;
    result.status = all_ok ? "every follower handed off and reached consensus on both axes"
                           : "some follower did not reach consensus within duration_s";
    return result;
  }

 private:
  FormationSetup s_;
};

std::array<double, kAxes> read_pair_of(const ConfigTable& t, const std::string& key, const Range& range) {
  const auto v = t.numbers(key, range, kAxes, kAxes);
  return {v[0], v[1]};
}

// Thesis values: a negative time or distance stands for the table's "-".
std::array<double, kAxes> read_thesis(const ConfigTable& t, const std::string& key, bool dash_negative) {
  std::array<double, kAxes> out{NAN, NAN};
  if (!t.has(key)) return out;
  out = read_pair_of(t, key, Range::any());
  if (dash_negative)
    for (double& v : out)
      if (v < 0) v = NAN;
  return out;
}

CaseConfig read_case(const ConfigTable& c, double k_theta, double radius) {
  CaseConfig out;
  out.name = c.string("name");
  out.title = c.string_or("title", out.name);
  out.thesis_table = c.string_or("thesis_table", "");
  const auto agents = c.tables("agent");
  if (agents.size() < 2) c.fail("agent", "needs a leader and at least one follower");
  for (std::size_t i = 0; i < agents.size(); ++i) {
    const ConfigTable& t = agents[i];
    AgentConfig a;
    a.parent = static_cast<int>(t.integer("parent", Range::between(-1, 1e6)));
    if ((i == 0) != (a.parent == -1))
      t.fail("parent", i == 0 ? "must be -1: the first agent is the leader a_0"
                              : "must name an earlier or later agent (only a_0 has parent -1)");
    a.pitch_limit_deg = t.number("pitch_limit_deg", Range::between(0.0, 45.0));
    a.initial = read_pair_of(t, "initial_m", Range::any());
    if (t.has("initial_velocity_mps")) a.initial_velocity = read_pair_of(t, "initial_velocity_mps", Range::any());
    if (i > 0) a.offset = read_pair_of(t, "offset_m", Range::any());
    a.thesis_final = read_thesis(t, "thesis_final_m", false);
    a.thesis_time = read_thesis(t, "thesis_consensus_time_s", true);
    a.thesis_distance = read_thesis(t, "thesis_distance_m", true);
    out.agents.push_back(a);
  }
  // The tree checks, reported at the agent's own key (the simulation repeats them).
  const int n = static_cast<int>(out.agents.size());
  for (int i = 1; i < n; ++i) {
    const AgentConfig& a = out.agents[i];
    if (a.parent < 0 || a.parent >= n || a.parent == i)
      agents[i].fail("parent", "must be the index of another agent of this case (0.." +
                                   std::to_string(n - 1) + ")");
    const AgentConfig& p = out.agents[a.parent];
    if (!(a.pitch_limit_deg > p.pitch_limit_deg))
      agents[i].fail("pitch_limit_deg", "must exceed its parent a_" + std::to_string(a.parent) +
                                            "'s " + fixed(p.pitch_limit_deg, 3) +
                                            " deg: the law (5.5) needs beta_i > beta_p");
    for (int ax = 0; ax < kAxes; ++ax)
      if (std::abs(a.initial[ax] - p.initial[ax]) > radius)
        agents[i].fail("initial_m", std::string("puts a_") + std::to_string(i) + " " +
                                        fixed(std::abs(a.initial[ax] - p.initial[ax])) + " m from its parent a_" +
                                        std::to_string(a.parent) + " on " + kAxisName[ax] +
                                        ", beyond loop.communication_radius_m = " + fixed(radius));
  }
  const double beta0 = k_theta * out.agents[0].pitch_limit_deg;
  if (auto in = c.optional_table("leader_input")) {
    for (int ax = 0; ax < kAxes; ++ax)
      if (auto t = in->optional_table(kAxisName[ax])) out.leader_input[ax] = read_leader_input(*t, beta0);
  }
  for (auto& u : out.leader_input)
    if (u.values.empty()) u = dynamics::PiecewiseConstantInput::constant(0);
  return out;
}

std::unique_ptr<Experiment> parse(const ConfigTable& root) {
  FormationSetup s;
  s.k_theta = read_k_theta(root);
  s.loop = read_loop(root);
  const auto cases = root.tables("case");
  for (const auto& c : cases) {
    s.cases.push_back(read_case(c, s.k_theta, s.loop.communication_radius));
    for (int ax = 0; ax < kAxes; ++ax) {
      try {
        problems::SampledTreeSimulation check(s.cases.back().axis_setup(ax, s.k_theta), s.loop);
      } catch (const std::invalid_argument& e) {
        c.fail("name", std::string("names a case whose ") + kAxisName[ax] + "-axis tree is invalid: " + e.what());
      }
    }
  }
  return std::make_unique<FormationExperiment>(std::move(s));
}

}  // namespace

ExperimentKind consensus_formation_kind() {
  return {"consensus_formation",
          "Thesis 5.6.4, Tables 5.1-5.3: four-agent consensus tracking on graphs 1 and 2",
          parse, "consensus_formation.py"};
}

}  // namespace mast::experiments
