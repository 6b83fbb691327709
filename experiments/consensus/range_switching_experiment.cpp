// Experiment 3 (thesis 6.3.2, Table 6.6, Figs. 6.12-6.14): consensus (6.1) in 2-D over the graph
// of pairs within the communication range (50 m), with the commanded speed limited (5 m/s), by
// simulate_range_switching_consensus (dynamics/consensus/range_switching_consensus.hpp). Records
// the switching times with the links made and broken, the graphs visited, the dwell time of
// each, and per interval the consensus point Theorem 4 (errata 6, docs/errata.md) predicts from the
// state at its start: its jump at a switch is the kink of Fig. 6.13. The distinct connected graphs
// visited form a family of disagreement modes (problems/dwell_time/consensus_family.hpp) whose
// dwell-time certificate (Theorem 5; certify_dwell_time) is written to summary.json beside the
// measured dwell times.
#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "mast/dynamics/consensus/range_switching_consensus.hpp"
#include "mast/experiments/results/certificate_json.hpp"
#include "mast/experiments/consensus/consensus_ch6_kinds.hpp"
#include "mast/experiments/consensus/mode_family_config.hpp"
#include "mast/experiments/consensus/network_config.hpp"
#include "mast/problems/dwell_time/consensus_family.hpp"
#include "mast/problems/dwell_time/dwell_time_certificate.hpp"
#include "mast/common/text.hpp"
#include "mast/experiments/results/json_number.hpp"

namespace mast::experiments {
namespace {

using common::fixed;

struct SwitchingSetup {
  consensus::NetworkConfig net;
  dynamics::RangeSwitchingOptions options;
  double duration = 40, consensus_distance = 5;
  problems::DwellTimeCertificateOptions certificate;
  bool has_thesis = false;  // the [thesis] table is optional: without it, no thesis fields
  Eigen::MatrixX2d thesis_final;
  double thesis_time = 0;
};

std::string edges_text(const std::vector<std::pair<int, int>>& e) {
  std::ostringstream s;
  for (std::size_t k = 0; k < e.size(); ++k)
    s << (k ? " " : "") << e[k].first + 1 << "-" << e[k].second + 1;  // thesis's node numbers
  return e.empty() ? "none" : s.str();
}

class RangeSwitchingExperiment : public Experiment {
 public:
  explicit RangeSwitchingExperiment(SwitchingSetup s) : s_(std::move(s)) {}

  nlohmann::json inputs() const override {
    const auto& o = s_.options;
    nlohmann::json j = {{"network", s_.net.inputs()},
            {"switching",
             {{"range_m", o.range},
              {"hysteresis", o.hysteresis},
              {"max_speed_mps", number_or_null(o.max_speed)},
              {"duration_s", s_.duration},
              {"step_s", o.step},
              {"output_interval_s", o.output_interval},
              {"consensus_distance_m", s_.consensus_distance}}},
            {"certificate",
             {{"lyapunov", s_.certificate.lyapunov},
              {"lmi", s_.certificate.lmi},
              {"lower_bound", s_.certificate.lower_bound}}}};
    if (s_.has_thesis) {
      j["thesis"] = {{"table", "6.6"},
                     {"final_m", consensus::points_json(s_.thesis_final)},
                     {"consensus_time_s", s_.thesis_time}};
    }
    return j;
  }

  ExperimentResult run() const override {
    const dynamics::SwarmState initial{s_.net.p0, s_.net.v0};
    const auto tr = dynamics::simulate_range_switching_consensus(initial, s_.duration, s_.options);
    const int n = s_.net.agents();

    common::CsvTable traj({"t_s", "agent", "x_m", "y_m", "vx_mps", "vy_mps", "graph",
                            "predicted_x_m", "predicted_y_m"});
    common::CsvTable intervals({"interval", "start_s", "end_s", "dwell_s", "graph", "connected",
                                 "agent", "predicted_x_m", "predicted_y_m"});
    common::CsvTable switches({"t_s", "links_made", "links_broken"});
    std::size_t iv = 0;
    double t_consensus = NAN, max_speed = 0;
    for (std::size_t k = 0; k < tr.t.size(); ++k) {
      while (iv + 1 < tr.intervals.size() && tr.t[k] >= tr.intervals[iv].end) ++iv;
      const auto& st = tr.samples[k];
      const auto& in = tr.intervals[iv];
      for (int i = 0; i < n; ++i) {
        traj.add_row({tr.t[k], static_cast<double>(i), st.position(i, 0), st.position(i, 1),
                      st.velocity(i, 0), st.velocity(i, 1), static_cast<double>(in.graph),
                      in.predicted_limit(i, 0), in.predicted_limit(i, 1)});
        max_speed = std::max(max_speed, st.velocity.row(i).norm());
      }
      if (consensus::diameter(st.position) <= s_.consensus_distance) {
        if (std::isnan(t_consensus)) t_consensus = tr.t[k];
      } else {
        t_consensus = NAN;
      }
    }
    for (const auto& sw : tr.switches)
      switches.add_row({sw.t, static_cast<double>(sw.made.size()), static_cast<double>(sw.broken.size())});

    std::ostringstream md;
    md << "| interval | start (s) | end (s) | dwell (s) | graph (links) | connected | predicted "
          "consensus point of node 1 (m) |\n|---|---|---|---|---|---|---|\n";
    nlohmann::json ivs = nlohmann::json::array();
    double dwell_sum = 0, min_connected_dwell = INFINITY;
    for (std::size_t k = 0; k < tr.intervals.size(); ++k) {
      const auto& in = tr.intervals[k];
      const auto& g = tr.graphs[in.graph];
      dwell_sum += in.dwell();
      // The last interval is cut by the horizon, not ended by a switch.
      if (g.connected && k + 1 < tr.intervals.size()) min_connected_dwell = std::min(min_connected_dwell, in.dwell());
      for (int i = 0; i < n; ++i)
        intervals.add_row({static_cast<double>(k), in.start, in.end, in.dwell(),
                           static_cast<double>(in.graph), g.connected ? 1.0 : 0.0,
                           static_cast<double>(i), in.predicted_limit(i, 0), in.predicted_limit(i, 1)});
      md << "| " << k << " | " << fixed(in.start, 3) << " | " << fixed(in.end, 3) << " | "
         << fixed(in.dwell(), 3) << " | " << edges_text(g.edges) << " | " << (g.connected ? "yes" : "no")
         << " | (" << fixed(in.predicted_limit(0, 0)) << ", " << fixed(in.predicted_limit(0, 1)) << ") |\n";
      ivs.push_back({{"start_s", in.start},
                     {"end_s", in.end},
                     {"dwell_s", in.dwell()},
                     {"graph", in.graph},
                     {"predicted_limit_m", consensus::points_json(in.predicted_limit)}});
    }
    nlohmann::json graphs = nlohmann::json::array();
    std::vector<dynamics::CommunicationGraph> connected;
    std::vector<std::string> names;
    for (std::size_t k = 0; k < tr.graphs.size(); ++k) {
      const auto& g = tr.graphs[k];
      graphs.push_back({{"index", k}, {"edges", g.edges}, {"links", edges_text(g.edges)},
                        {"connected", g.connected}});
      if (g.connected) {
        connected.push_back(g.graph);
        names.push_back("graph " + std::to_string(k) + " (" + edges_text(g.edges) + ")");
      }
    }
    nlohmann::json sw_json = nlohmann::json::array();
    for (const auto& sw : tr.switches)
      sw_json.push_back({{"t_s", sw.t}, {"made", sw.made}, {"broken", sw.broken},
                         {"position_m", consensus::points_json(sw.position)}});

    nlohmann::json cert_json = nullptr;
    double certified = NAN, morse = NAN, lyapunov = NAN;
    std::string cert_status = "no connected graph visited";
    if (!connected.empty()) {
      const auto family = problems::consensus_family(connected, s_.net.form, s_.net.damping, names);
      const auto cert = problems::certify_dwell_time(family, s_.certificate);
      cert_json = certificate_json(family, cert);
      certified = cert.dwell_time;
      morse = cert.morse.dwell_time;
      if (cert.lyapunov) lyapunov = cert.lyapunov->dwell_time;
      cert_status = cert.status;
    }
    // Kink of Fig. 6.13: the jump of node 1's predicted consensus point at each switch.
    nlohmann::json kinks = nlohmann::json::array();
    for (std::size_t k = 1; k < tr.intervals.size(); ++k)
      kinks.push_back({{"t_s", tr.intervals[k].start},
                       {"from_m", {tr.intervals[k - 1].predicted_limit(0, 0), tr.intervals[k - 1].predicted_limit(0, 1)}},
                       {"to_m", {tr.intervals[k].predicted_limit(0, 0), tr.intervals[k].predicted_limit(0, 1)}},
                       {"jump_m", (tr.intervals[k].predicted_limit.row(0) - tr.intervals[k - 1].predicted_limit.row(0)).norm()}});
    const Eigen::MatrixX2d& pf = tr.final_state.position;
    // True when no switch between connected graphs happened, or the shortest such dwell is at
    // least the certified dwell time.
    const bool dwell_ok = !std::isfinite(min_connected_dwell) || !std::isfinite(certified) ||
                          min_connected_dwell >= certified;
    const double final_gap =
        (tr.final_state.position.rowwise() - tr.intervals.back().predicted_limit.row(0)).rowwise().norm().maxCoeff();
    md << "\nSwitching times (s):";
    for (double t : tr.switching_times()) md << " " << fixed(t, 3);
    md << "\nCertified dwell time (Theorem 5, " << cert_status << "): " << fixed(certified, 3)
       << " s (Morse bound " << fixed(morse, 3) << " s, Lyapunov bound " << fixed(lyapunov, 3)
       << " s); shortest measured dwell between switches on a connected graph: "
       << fixed(min_connected_dwell, 3) << " s.\nTime to consensus (every pair within "
       << fixed(s_.consensus_distance, 1) << " m): " << fixed(t_consensus) << " s";
    if (s_.has_thesis) md << " (thesis " << fixed(s_.thesis_time) << " s)";
    md << ".\n\n| node | initial (m) | final (m) |"
       << (s_.has_thesis ? " thesis final (m) |\n|---|---|---|---|\n" : "\n|---|---|---|\n");
    for (int i = 0; i < n; ++i) {
      md << "| " << i + 1 << " | (" << fixed(s_.net.p0(i, 0)) << ", " << fixed(s_.net.p0(i, 1)) << ") | ("
         << fixed(pf(i, 0)) << ", " << fixed(pf(i, 1)) << ") |";
      if (s_.has_thesis) {
        md << " ";
        if (i < s_.thesis_final.rows()) md << "(" << fixed(s_.thesis_final(i, 0)) << ", " << fixed(s_.thesis_final(i, 1)) << ")";
        md << " |";
      }
      md << "\n";
    }

    ExperimentResult result;
    result.tables = {{"trajectories.csv", traj}, {"intervals.csv", intervals}, {"switches.csv", switches}};
    result.texts = {{"switching.md", md.str()},
                    {"plot_parameters.json",
                     nlohmann::json{{"switching_times_s", tr.switching_times()}}.dump(2) + "\n"}};
    result.outputs = {{"completed", tr.completed},
                      {"message", tr.message},
                      {"t_final_s", tr.t_final},
                      {"switching_times_s", tr.switching_times()},
                      {"dwell_times_s", tr.dwell_times()},
                      {"dwell_time_sum_s", dwell_sum},
                      {"switches", sw_json},
                      {"intervals", ivs},
                      {"graphs_visited", graphs},
                      {"consensus_point_kinks", kinks},
                      {"final_m", consensus::points_json(pf)},
                      {"final_diameter_m", consensus::diameter(pf)},
                      {"consensus_time_s", number_or_null(t_consensus)},
                      {"max_speed_mps", max_speed},
                      {"certificate", cert_json},
                      {"certified_dwell_time_s", number_or_null(certified)},
                      {"morse_dwell_time_s", number_or_null(morse)},
                      {"lyapunov_dwell_time_s", number_or_null(lyapunov)},
                      {"final_minus_last_prediction_m", final_gap},
                      {"shortest_measured_connected_dwell_s", number_or_null(std::isfinite(min_connected_dwell) ? min_connected_dwell : NAN)},
                      {"measured_dwell_respects_certificate", dwell_ok}};
    if (s_.has_thesis) {
      const Eigen::Vector2d thesis_mean = s_.thesis_final.colwise().mean().transpose();
      result.outputs["thesis_final_m"] = consensus::points_json(s_.thesis_final);
      result.outputs["thesis_final_mean_m"] = {thesis_mean(0), thesis_mean(1)};
      result.outputs["thesis_consensus_time_s"] = s_.thesis_time;
    }
    result.success = tr.completed && consensus::diameter(pf) <= s_.consensus_distance;
    result.status = result.success ? "consensus reached over the switching graph"
                                   : (tr.completed ? "no consensus within the horizon" : tr.message);
    return result;
  }

 private:
  SwitchingSetup s_;
};

std::unique_ptr<Experiment> parse(const ConfigTable& root) {
  SwitchingSetup s;
  s.net = consensus::read_network(root.table("network"), false);
  const ConfigTable sw = root.table("switching");
  auto& o = s.options;
  o.form = s.net.form;
  o.damping = s.net.damping;
  o.range = sw.number("range_m", Range{0.0, 1e6, false, true});
  o.hysteresis = sw.number_or("hysteresis", 0.0, Range::between(0.0, 10.0));
  o.max_speed = sw.number_or("max_speed_mps", INFINITY, Range{0.0, INFINITY, false, true});
  s.duration = sw.number("duration_s", Range{0.0, 1e4, false, true});
  o.step = sw.number_or("step_s", 1e-2, Range{0.0, 1.0, false, true});
  o.output_interval = sw.number_or("output_interval_s", 0.1, Range{0.0, 100.0, false, true});
  if (s.duration / o.step > 1e7) sw.fail("step_s", "gives more than 1e7 RK4 steps");
  if (s.duration / o.output_interval > 1e5) sw.fail("output_interval_s", "gives more than 1e5 samples");
  s.consensus_distance = sw.number_or("consensus_distance_m", 5.0, Range::positive());
  if (auto c = root.optional_table("certificate")) s.certificate = read_certificate_options(*c);
  if (const auto th = root.optional_table("thesis")) {
    s.has_thesis = true;
    s.thesis_final = consensus::read_points(*th, "final_m", s.net.agents());
    s.thesis_time = th->number("consensus_time_s", Range::non_negative());
  }
  return std::make_unique<RangeSwitchingExperiment>(std::move(s));
}

}  // namespace

ExperimentKind consensus_range_switching_kind() {
  return {"consensus_range_switching",
          "Thesis 6.3.2, Experiment 3 (Table 6.6, Fig. 6.13): 50 m range switching graph, dwell "
          "times, consensus-point kink, Theorem 5 certificate",
          parse, "consensus_range_switching.py"};
}

}  // namespace mast::experiments
