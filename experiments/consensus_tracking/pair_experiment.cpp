// Experiment 1 (thesis 5.6.3, Figs. 5.3-5.4): one leader, one follower. The difference
// trajectory e = x_1 - x_0 - offset in the (e, e') plane over the switching curve S^0 of (5.5)
// (errata 1, docs/errata.md), for an "ideal" loop (T_s -> tiny, 0.1 ms by default) and the thesis's
// 100 Hz loop, with the PID hand-off region |e| <= handoff_radius. Point A is the start, B the
// ideal switch (u = -beta_i -> +beta_i on reaching S^0), B' the sampled one.
#include <algorithm>
#include <cmath>
#include <vector>
#include <sstream>

#include "mast/experiments/consensus_tracking/consensus_config.hpp"
#include "mast/experiments/consensus_tracking/consensus_kinds.hpp"
#include "mast/solvers/closed_form/min_max_pursuit.hpp"
#include "mast/common/text.hpp"
#include "mast/experiments/results/json_number.hpp"

namespace mast::experiments {
using common::fixed;
namespace {

using namespace consensus_tracking;

struct PairSetup {
  PairConfig pair;
  double ideal_sample_period = 1e-4;  // s
  bool has_thesis = false;  // the [thesis] table is optional: without it, no thesis column
  double thesis_z0 = 0, thesis_zdot0 = 0, thesis_consensus_time = 0;  // Table 5.4, 10 ms row
};

struct SwitchPoint {
  double t = NAN, e = NAN, e_rate = NAN;
};

// The first sample at which the input leaves its first bang value before the hand-off.
SwitchPoint first_switch(const problems::SampledTreeResult& r) {
  const auto& rec = r.record;
  const double u0 = rec.at(rec.u, 0, 1);
  for (std::size_t j = 1; j < rec.samples(); ++j) {
    if (rec.t[j] >= r.agents[1].handoff_time) break;
    if (rec.at(rec.u, j, 1) != u0) return {rec.t[j], rec.at(rec.e, j, 1), rec.at(rec.e_rate, j, 1)};
  }
  return {};
}

class PairExperiment : public Experiment {
 public:
  explicit PairExperiment(PairSetup s) : s_(std::move(s)) {}

  nlohmann::json inputs() const override {
    auto j = s_.pair.inputs();
    j["ideal"] = {{"sample_period_s", s_.ideal_sample_period}};
    if (s_.has_thesis) {
      j["thesis"] = {{"table", "5.4, T_s = 10 ms"},
                     {"z0_m", s_.thesis_z0},
                     {"zdot0_mps", s_.thesis_zdot0},
                     {"consensus_time_s", s_.thesis_consensus_time}};
    }
    return j;
  }

  ExperimentResult run() const override {
    const auto setup = s_.pair.setup();
    problems::SampledTreeOptions ideal = s_.pair.loop, sampled = s_.pair.loop;
    ideal.sample_period = s_.ideal_sample_period;
    ideal.record_every = std::max(1, static_cast<int>(std::lround(1e-3 / s_.ideal_sample_period)));
    const std::vector<problems::SampledTreeResult> runs{
        problems::simulate_sampled_tree(setup, ideal), problems::simulate_sampled_tree(setup, sampled)};
    const double b = s_.pair.follower_bound() - s_.pair.leader_bound();
    const problems::AxisState e0{s_.pair.follower.position - s_.pair.leader.position - s_.pair.offset,
                                 s_.pair.follower.velocity - s_.pair.leader.velocity};
    const solvers::PursuitLink link{1, 0, s_.pair.follower_bound(), s_.pair.leader_bound()};
    const double worst = solvers::worst_case_capture(link, e0.position, e0.velocity).duration;

    common::CsvTable traj({"run", "t_s", "e_m", "e_rate_mps", "u_mps2", "pid"});
    common::CsvTable points({"point", "run", "t_s", "e_m", "e_rate_mps"});
    points.add_row({0, -1, 0, e0.position, e0.velocity});  // A
    std::vector<SwitchPoint> switches;
    std::vector<problems::AgentOutcome> outcomes;
    double max_speed = std::abs(e0.velocity);
    int run_index = 0;
    for (const auto& r : runs) {
      const auto& rec = r.record;
      for (std::size_t j = 0; j < rec.samples(); ++j) {
        const double t = rec.t[j];
        const bool pid = r.agents[1].handed_off() && t >= r.agents[1].handoff_time;
        traj.add_row({double(run_index), t, rec.at(rec.e, j, 1), rec.at(rec.e_rate, j, 1),
                      rec.at(rec.u, j, 1), pid ? 1.0 : 0.0});
        max_speed = std::max(max_speed, std::abs(rec.at(rec.e_rate, j, 1)));
      }
      switches.push_back(first_switch(r));
      points.add_row({double(run_index + 1), double(run_index), switches.back().t, switches.back().e,
                      switches.back().e_rate});  // B (ideal), B' (sampled)
      outcomes.push_back(r.agents[1]);
      ++run_index;
    }
    // S^0 of (5.5) with errata 1: e = -e'|e'| / (2 b); branch -1 is S^{0,-} (e' <= 0).
    common::CsvTable curve({"branch", "e_rate_mps", "e_m"});
    const double vmax = 1.2 * std::max(max_speed, 0.1);
    for (int branch : {-1, 1})
      for (int j = 0; j <= 200; ++j) {
        const double v = branch * vmax * j / 200.0;
        curve.add_row({double(branch), v, -v * std::abs(v) / (2 * b)});
      }

    const auto& id = outcomes[0];
    const auto& sm = outcomes[1];
    // The thesis column, when the config has a [thesis] table: " | cell |", else " |".
    const auto end = [&](const std::string& cell) { return s_.has_thesis ? " | " + cell + " |\n" : " |\n"; };
    std::ostringstream md;
    md << "| quantity | ideal (T_s = " << fixed(1e3 * ideal.sample_period, 1) << " ms) | sampled (T_s = "
       << fixed(1e3 * sampled.sample_period, 1) << " ms)"
       << (s_.has_thesis ? " | thesis |\n|---|---|---|---|\n" : " |\n|---|---|---|\n")
       << "| e(0) (m), e'(0) (m/s) | " << fixed(e0.position) << ", " << fixed(e0.velocity) << " | "
       << fixed(e0.position) << ", " << fixed(e0.velocity)
       << end(fixed(s_.thesis_z0) + ", " + fixed(s_.thesis_zdot0) + " (Table 5.4, 10 ms)")
       << "| switch point (e m, e' m/s) | B = (" << fixed(switches[0].e, 3) << ", "
       << fixed(switches[0].e_rate, 3) << ") at " << fixed(switches[0].t) << " s | B' = ("
       << fixed(switches[1].e, 3) << ", " << fixed(switches[1].e_rate, 3) << ") at "
       << fixed(switches[1].t) << " s" << end("Fig. 5.3 (no numbers)")
       << "| hand-off time, abs(e) <= " << fixed(s_.pair.loop.handoff_radius) << " m (s) | "
       << fixed(id.handoff_time) << " | " << fixed(sm.handoff_time) << end("-")
       << "| consensus time (s) | " << fixed(id.consensus_time) << " | " << fixed(sm.consensus_time)
       << end(fixed(s_.thesis_consensus_time))
       << "| overshoot of e past 0 (m) | " << fixed(id.overshoot, 4) << " | " << fixed(sm.overshoot, 4)
       << end("-")
       << "| distance covered (m) | " << fixed(id.distance) << " | " << fixed(sm.distance) << end("-")
       << "| worst-case capture time T_i of the link, closed form (s) | " << fixed(worst) << " | "
       << fixed(worst) << end("-");

    ExperimentResult result;
    result.tables = {{"trajectories.csv", traj}, {"switching_curve.csv", curve}, {"points.csv", points}};
    // The plotting step runs before summary.json exists; it reads its parameters from here.
    const nlohmann::json plot = {{"handoff_radius_m", s_.pair.loop.handoff_radius},
                                 {"ideal_sample_period_s", ideal.sample_period},
                                 {"sample_period_s", sampled.sample_period}};
    result.texts = {{"pair.md", md.str()}, {"plot_parameters.json", plot.dump(2) + "\n"}};
    auto outcome_json = [](const problems::AgentOutcome& a, const SwitchPoint& sw) {
      return nlohmann::json{{"handoff_time_s", number_or_null(a.handoff_time)},
                            {"consensus_time_s", number_or_null(a.consensus_time)},
                            {"overshoot_m", a.overshoot},
                            {"distance_m", a.distance},
                            {"max_separation_m", a.max_separation},
                            {"final_error_m", a.final_error},
                            {"switch_point", {{"t_s", number_or_null(sw.t)},
                                              {"e_m", number_or_null(sw.e)},
                                              {"e_rate_mps", number_or_null(sw.e_rate)}}}};
    };
    result.outputs = {{"initial_error_m", e0.position},
                      {"initial_error_rate_mps", e0.velocity},
                      {"relative_accel_bound_mps2", b},
                      {"worst_case_capture_time_s", worst},
                      {"ideal", outcome_json(id, switches[0])},
                      {"sampled", outcome_json(sm, switches[1])}};
    result.success = id.reached_consensus() && sm.reached_consensus();
    result.status = result.success ? "the follower reached consensus in both runs"
                                   : "the follower did not reach consensus within duration_s";
    return result;
  }

 private:
  PairSetup s_;
};

std::unique_ptr<Experiment> parse(const ConfigTable& root) {
  PairSetup s;
  s.pair = read_pair(root);
  if (auto ideal = root.optional_table("ideal"))
    s.ideal_sample_period = ideal->number_or("sample_period_s", 1e-4, Range{0.0, 1e-2, false, true});
  if (s.pair.loop.duration / s.ideal_sample_period > 1e7)
    root.table("loop").fail("duration_s", "gives more than 1e7 samples at ideal.sample_period_s");
  if (const auto thesis = root.optional_table("thesis")) {
    s.has_thesis = true;
    s.thesis_z0 = thesis->number("z0_m", Range::any());
    s.thesis_zdot0 = thesis->number("zdot0_mps", Range::any());
    s.thesis_consensus_time = thesis->number("consensus_time_s", Range::non_negative());
  }
  return std::make_unique<PairExperiment>(std::move(s));
}

}  // namespace

ExperimentKind consensus_pair_kind() {
  return {"consensus_pair_phase_plane",
          "Thesis 5.6.3, Fig. 5.3: leader-follower difference trajectory over the switching curve, "
          "ideal and sampled",
          parse, "consensus_pair.py"};
}

}  // namespace mast::experiments
