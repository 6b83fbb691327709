// Tables 6.2-6.3 (thesis 6.3.1, Experiment 1(b)): transmission and reception efficiency
// (6.5)-(6.8), (6.6) with errata 10 (docs/errata.md), per scenario (node count, test area, channel
// loss) over seeded runs of the thesis's 300 s, with their spread; beside them the collisions, the
// worst outage of any link against the TDMA bound (one frame per lost packet in a row) and the mean
// delivery latency. The loss of each scenario is an input: the thesis does not measure its
// channel, so it is chosen per scenario and stated in the config.
#include <cmath>
#include <sstream>

#include "mast/experiments/protocol/protocol_config.hpp"
#include "mast/experiments/protocol/protocol_kinds.hpp"
#include "mast/common/text.hpp"
#include "mast/experiments/results/json_number.hpp"

namespace mast::experiments {
namespace {

namespace dp = dynamics::protocol;
using common::fixed;

struct Scenario {
  std::string name;
  int agents = 6, runs = 3;
  double duration = 300, width = 10, height = 10;
  dp::ChannelOptions channel;
  double thesis_eta_t = NAN, thesis_eta_r = NAN;
  int thesis_runs = 0;
};

struct EfficiencyConfig {
  std::uint64_t seed = 1;
  protocol::ClockSpread clocks;
  dp::TdmaProtocolOptions tdma;
  std::vector<Scenario> scenarios;
  // The thesis's comparison numbers are optional: the [thesis] table (over all 18 runs) and the
  // scenarios' thesis_* keys. Without them the outputs and the report have no thesis fields.
  bool has_thesis = false;            // a [thesis] table
  bool has_scenario_thesis = false;   // some [[scenario]] gives thesis_eta_t or thesis_eta_r
  double thesis_eta_t = NAN, thesis_eta_r = NAN;  // over all 18 runs
};

class EfficiencyExperiment : public Experiment {
 public:
  explicit EfficiencyExperiment(EfficiencyConfig c) : c_(std::move(c)) { c_.tdma.record_timeline = false; }
  nlohmann::json inputs() const override {
    nlohmann::json sc = nlohmann::json::array();
    for (const auto& s : c_.scenarios) {
      nlohmann::json j = {{"name", s.name}, {"agents", s.agents}, {"runs", s.runs}, {"duration_s", s.duration},
                          {"area_m", {s.width, s.height}}, {"channel", protocol::channel_inputs(s.channel)}};
      if (c_.has_scenario_thesis) {
        j["thesis_eta_t"] = number_or_null(s.thesis_eta_t);
        j["thesis_eta_r"] = number_or_null(s.thesis_eta_r);
        j["thesis_runs"] = s.thesis_runs;
      }
      sc.push_back(j);
    }
    nlohmann::json j = {{"first_seed", c_.seed}, {"clocks", c_.clocks.inputs()},
                        {"tdma", protocol::tdma_inputs(c_.tdma)}, {"scenarios", sc}};
    if (c_.has_thesis) j["thesis"] = {{"eta_t_all_runs", c_.thesis_eta_t}, {"eta_r_all_runs", c_.thesis_eta_r}};
    return j;
  }

  ExperimentResult run() const override {
    const bool th = c_.has_scenario_thesis;
    std::vector<std::string> columns = {"scenario", "agents", "runs", "eta_t", "eta_t_sd", "eta_r", "eta_r_sd"};
    if (th) columns.insert(columns.end(), {"thesis_eta_t", "thesis_eta_r"});
    columns.insert(columns.end(), {"channel_loss", "collided", "worst_outage_s", "outage_bound_s", "mean_latency_s",
                                   "frame_s"});
    common::CsvTable table(columns);
    common::CsvTable per_run({"scenario", "run", "eta_t", "eta_r"});
    std::ostringstream md;
    md << "| scenario | nodes | runs | eta_t (mast) | eta_r (mast) | " << (th ? "eta_t (thesis) | eta_r (thesis) | " : "")
       << "channel loss | collided | worst outage (s) | bound (s) |\n"
       << (th ? "|---|---|---|---|---|---|---|---|---|---|---|\n" : "|---|---|---|---|---|---|---|---|---|\n");
    nlohmann::json rows = nlohmann::json::array();
    std::vector<dp::TrafficLog> everything;
    bool bounded = true;
    long collided_total = 0;
    for (std::size_t k = 0; k < c_.scenarios.size(); ++k) {
      const Scenario& s = c_.scenarios[k];
      std::vector<dp::TrafficLog> logs;
      double worst = 0, bound = 0, latency = 0, frame = 0;
      long collided = 0, deliveries = 0;
      for (int r = 0; r < s.runs; ++r) {
        const std::uint64_t seed = c_.seed + 1000 * k + static_cast<std::uint64_t>(r);
        dp::TdmaProtocol p(c_.clocks.draw(s.agents, seed), c_.tdma, s.channel, seed);
        const Eigen::MatrixX2d pos = protocol::random_positions(s.agents, s.width, s.height, seed);
        // Whole frames, so that node 1 (6.5's denominator) has no extra packet at the end.
        const long frames = static_cast<long>(std::ceil(s.duration / p.frame_length()));
        protocol::advance_static(p, p.frame_start(frames), pos, 1.0);
        logs.push_back(p.log());
        frame = p.frame_length();
        worst = std::max(worst, p.log().worst_outage_until_end());
        bound = std::max(bound, p.outage_bound());
        collided += p.log().collided;
        for (double l : p.log().latency) latency += l;
        deliveries += static_cast<long>(p.log().latency.size());
        const auto et = dp::transmission_efficiency(p.log()), er = dp::reception_efficiency(p.log());
        double mt = 0, mr = 0;
        for (double x : et) mt += x / static_cast<double>(et.size());
        for (double x : er) mr += x / static_cast<double>(er.size());
        per_run.add_row({static_cast<double>(k), static_cast<double>(r), mt, mr});
      }
      const auto e = dp::summarise_efficiency(logs);
      everything.insert(everything.end(), logs.begin(), logs.end());
      bounded = bounded && worst <= bound;
      collided_total += collided;
      const double mean_latency = deliveries ? latency / static_cast<double>(deliveries) : NAN;
      std::vector<double> row = {static_cast<double>(k), static_cast<double>(s.agents), static_cast<double>(s.runs),
                                 e.eta_t, e.eta_t_sd, e.eta_r, e.eta_r_sd};
      if (th) row.insert(row.end(), {s.thesis_eta_t, s.thesis_eta_r});
      row.insert(row.end(), {s.channel.loss.mean_loss(), static_cast<double>(collided), worst, bound, mean_latency, frame});
      table.add_row(row);
      md << "| " << s.name << " | " << s.agents << " | " << s.runs << " | " << fixed(100 * e.eta_t, 2) << " +- "
         << fixed(100 * e.eta_t_sd, 2) << " % | " << fixed(100 * e.eta_r, 2) << " +- " << fixed(100 * e.eta_r_sd, 2)
         << " % | ";
      if (th) md << fixed(100 * s.thesis_eta_t, 2) << " % | " << fixed(100 * s.thesis_eta_r, 2) << " % | ";
      md << fixed(100 * s.channel.loss.mean_loss(), 2) << " % | " << collided << " | " << fixed(worst, 3) << " | "
         << fixed(bound, 3) << " |\n";
      nlohmann::json out_row = {{"name", s.name}, {"agents", s.agents}, {"runs", s.runs}, {"eta_t", e.eta_t},
                                {"eta_t_sd", e.eta_t_sd}, {"eta_r", e.eta_r}, {"eta_r_sd", e.eta_r_sd},
                                {"channel_loss", s.channel.loss.mean_loss()}, {"collided_receptions", collided},
                                {"worst_outage_s", worst}, {"outage_bound_s", bound},
                                {"mean_latency_s", number_or_null(mean_latency)}};
      if (th) {
        out_row["thesis_eta_t"] = number_or_null(s.thesis_eta_t);
        out_row["thesis_eta_r"] = number_or_null(s.thesis_eta_r);
      }
      rows.push_back(out_row);
    }
    const auto all = dp::summarise_efficiency(everything);
    md << "\nAll " << all.runs << " runs: eta_t " << fixed(100 * all.eta_t, 2) << " %, eta_r " << fixed(100 * all.eta_r, 2)
       << " %";
    if (c_.has_thesis)
      md << " (thesis, 18 runs: " << fixed(100 * c_.thesis_eta_t, 2) << " % and " << fixed(100 * c_.thesis_eta_r, 2) << " %)";
    md << ".\n";
    ExperimentResult result;
    result.tables = {{"efficiency.csv", table}, {"efficiency_runs.csv", per_run}};
    result.texts = {{"efficiency.md", md.str()}};
    result.outputs = {{"scenarios", rows},
                      {"all_runs", {{"runs", all.runs}, {"eta_t", all.eta_t}, {"eta_r", all.eta_r}}},
                      {"collided_receptions", collided_total},
                      {"outages_within_bound", bounded}};
    if (c_.has_thesis)
      result.outputs["thesis_all_runs"] = {{"runs", 18}, {"eta_t", c_.thesis_eta_t}, {"eta_r", c_.thesis_eta_r}};
    result.success = collided_total == 0 && bounded;
    result.status = result.success ? "no collision; every outage within one frame per packet lost in a row"
                                   : "packets collided or an outage exceeded its bound";
    return result;
  }

 private:
  EfficiencyConfig c_;
};

std::unique_ptr<Experiment> parse(const ConfigTable& root) {
  EfficiencyConfig c;
  const ConfigTable e = root.table("efficiency");
  c.seed = static_cast<std::uint64_t>(e.integer_or("first_seed", 1, Range::between(0, 1e15)));
  c.clocks = protocol::read_clocks(root);
  c.tdma = protocol::read_tdma(root);
  const dp::ChannelOptions channel = protocol::read_channel(root);
  if (const auto th = root.optional_table("thesis")) {
    c.has_thesis = true;
    c.thesis_eta_t = th->number("eta_t_all_runs", Range::between(0, 1));
    c.thesis_eta_r = th->number("eta_r_all_runs", Range::between(0, 1));
  }
  for (const auto& t : root.tables("scenario")) {
    Scenario s;
    s.name = t.string("name");
    s.agents = static_cast<int>(t.integer("agents", Range::between(2, 200)));
    s.runs = static_cast<int>(t.integer("runs", Range::between(1, 1000)));
    s.duration = t.number("duration_s", Range{0.0, 1e5, false, true});
    const auto area = t.numbers("area_m", Range::positive(), 2, 2);
    s.width = area[0];
    s.height = area[1];
    s.channel = channel;
    if (t.has("loss")) s.channel.loss = protocol::read_loss(t.table("loss"));  // replaces [channel.loss]
    s.thesis_eta_t = t.number_or("thesis_eta_t", NAN, Range::any());
    s.thesis_eta_r = t.number_or("thesis_eta_r", NAN, Range::any());
    s.thesis_runs = static_cast<int>(t.integer_or("thesis_runs", 0, Range::between(0, 1000)));
    c.has_scenario_thesis = c.has_scenario_thesis || t.has("thesis_eta_t") || t.has("thesis_eta_r");
    c.scenarios.push_back(std::move(s));
  }
  if (c.scenarios.empty()) root.fail("scenario", "needs at least one [[scenario]]");
  return std::make_unique<EfficiencyExperiment>(std::move(c));
}

}  // namespace

ExperimentKind protocol_efficiency_kind() {
  return {"protocol_efficiency", "Thesis Tables 6.2-6.3: TDMA transmission and reception efficiency over runs",
          parse, "protocol_efficiency.py"};
}

}  // namespace mast::experiments
