// Table 6.1 (thesis 6.3.1, Experiment 1(a)): node 0's ten sync broadcasts and the slot start
// packet, side by side with the thesis's sample; over seeded runs, the setup time (the slot
// start packet), the time at which every node has sent its first data packet, and the largest
// synchronisation error of the first frames (the thesis: below 2 ms).
#include <algorithm>
#include <cmath>
#include <sstream>

#include "mast/experiments/protocol/protocol_config.hpp"
#include "mast/experiments/protocol/protocol_kinds.hpp"
#include "mast/common/text.hpp"

namespace mast::experiments {
namespace {

namespace dp = dynamics::protocol;
using common::fixed;

struct SetupConfig {
  int agents = 6, runs = 50, frames = 20;
  std::uint64_t seed = 0;
  protocol::ClockSpread clocks;
  dp::TdmaProtocolOptions tdma;
  dp::ChannelOptions channel;
  bool has_thesis = false;  // the [thesis] table (Table 6.1) is optional: without it, no thesis column
  std::vector<double> thesis_sync;
  double thesis_slot_start = 0;
};

class SetupExperiment : public Experiment {
 public:
  explicit SetupExperiment(SetupConfig c) : c_(std::move(c)) {}
  nlohmann::json inputs() const override {
    nlohmann::json j = {{"setup", {{"agents", c_.agents}, {"runs", c_.runs}, {"frames", c_.frames}, {"first_seed", c_.seed}}},
                        {"clocks", c_.clocks.inputs()},
                        {"tdma", protocol::tdma_inputs(c_.tdma)},
                        {"channel", protocol::channel_inputs(c_.channel)}};
    if (c_.has_thesis)
      j["thesis"] = {{"table", "6.1"}, {"sync_times_s", c_.thesis_sync}, {"slot_start_s", c_.thesis_slot_start}};
    return j;
  }

  ExperimentResult run() const override {
    const Eigen::MatrixX2d pos = protocol::random_positions(c_.agents, 10, 10, c_.seed);
    std::vector<double> setup, all_sending, errors;
    std::vector<std::vector<double>> sync_by_packet(static_cast<std::size_t>(c_.tdma.sync_broadcasts));
    std::vector<double> first_run;
    for (int r = 0; r < c_.runs; ++r) {
      const std::uint64_t seed = c_.seed + static_cast<std::uint64_t>(r);
      dp::TdmaProtocol p(c_.clocks.draw(c_.agents, seed), c_.tdma, c_.channel, seed);
      protocol::advance_static(p, p.frame_start(c_.frames), pos, p.frame_length());
      setup.push_back(p.setup_time());
      for (std::size_t k = 0; k < p.sync_times().size(); ++k) sync_by_packet[k].push_back(p.sync_times()[k]);
      if (r == 0) first_run = p.sync_times();
      std::vector<double> first(static_cast<std::size_t>(c_.agents + 1), NAN);
      for (const auto& tx : p.transmissions())
        if (tx.kind == dp::PacketKind::data && std::isnan(first[static_cast<std::size_t>(tx.node)])) first[static_cast<std::size_t>(tx.node)] = tx.start;
      double last = 0;
      for (int k = 1; k <= c_.agents; ++k) last = std::max(last, first[static_cast<std::size_t>(k)]);
      all_sending.push_back(last);
      errors.push_back(p.max_sync_error());
    }
    const bool th = c_.has_thesis;
    std::vector<std::string> columns = {"packet", "is_slot_start", "mast_run0_s", "mast_mean_s", "mast_sd_s"};
    if (th) columns.insert(columns.begin() + 2, "thesis_s");
    common::CsvTable table(columns);
    // A row of the table, with the thesis's value in the third column when there is a [thesis].
    const auto add = [&](std::vector<double> row, double thesis) {
      if (th) row.insert(row.begin() + 2, thesis);
      table.add_row(row);
    };
    std::ostringstream md;
    md << "| packet | " << (th ? "thesis (s) | " : "") << "mast, run 0 (s) | mast, mean +- sd over " << c_.runs
       << " runs (s) |\n" << (th ? "|---|---|---|---|\n" : "|---|---|---|\n");
    for (std::size_t k = 0; k < sync_by_packet.size(); ++k) {
      const auto s = protocol::mean_sd(sync_by_packet[k]);
      const double thesis = k < c_.thesis_sync.size() ? c_.thesis_sync[k] : NAN;
      add({static_cast<double>(k + 1), 0, first_run[k], s.mean, s.sd}, thesis);
      md << "| sync " << k + 1 << " | ";
      if (th) md << fixed(thesis, 6) << " | ";
      md << fixed(first_run[k], 6) << " | " << fixed(s.mean, 4) << " +- " << fixed(s.sd, 4) << " |\n";
    }
    const auto st = protocol::mean_sd(setup), all = protocol::mean_sd(all_sending), err = protocol::mean_sd(errors);
    add({1, 1, setup.front(), st.mean, st.sd}, c_.thesis_slot_start);
    md << "| slot start | ";
    if (th) md << fixed(c_.thesis_slot_start, 6) << " | ";
    md << fixed(setup.front(), 6) << " | " << fixed(st.mean, 4) << " +- " << fixed(st.sd, 4) << " |\n\n"
       << "Every node sending by " << fixed(all.mean, 3) << " +- " << fixed(all.sd, 3) << " s (max "
       << fixed(all.max, 3) << " s); largest synchronisation error in the first " << c_.frames
       << " frames " << fixed(err.max * 1e3, 3) << " ms (" << (th ? "thesis: " : "required: ") << "below 2 ms).\n";
    common::CsvTable runs({"run", "setup_s", "all_sending_s", "max_sync_error_s"});
    for (int r = 0; r < c_.runs; ++r)
      runs.add_row({static_cast<double>(r), setup[static_cast<std::size_t>(r)], all_sending[static_cast<std::size_t>(r)], errors[static_cast<std::size_t>(r)]});
    ExperimentResult result;
    result.tables = {{"setup_packets.csv", table}, {"setup_runs.csv", runs}};
    result.texts = {{"setup.md", md.str()}};
    result.outputs = {{"setup_time_s", {{"mean", st.mean}, {"sd", st.sd}, {"min", st.min}, {"max", st.max}}},
                      {"all_nodes_sending_s", {{"mean", all.mean}, {"sd", all.sd}, {"max", all.max}}},
                      {"max_sync_error_s", err.max}};
    if (th) {
      result.outputs["thesis_setup_time_s"] = c_.thesis_slot_start;
      result.outputs["thesis_max_sync_error_s"] = 2e-3;
    }
    result.success = std::isfinite(all.max) && err.max < 2e-3;
    result.status = result.success ? "every node synchronised and sending; synchronisation error below 2 ms"
                                   : "a node never sent, or a synchronisation error reached 2 ms";
    return result;
  }

 private:
  SetupConfig c_;
};

std::unique_ptr<Experiment> parse(const ConfigTable& root) {
  SetupConfig c;
  const ConfigTable s = root.table("setup");
  c.agents = static_cast<int>(s.integer("agents", Range::between(2, 200)));
  c.runs = static_cast<int>(s.integer("runs", Range::between(1, 10000)));
  c.frames = static_cast<int>(s.integer_or("frames", 20, Range::between(1, 100000)));
  c.seed = static_cast<std::uint64_t>(s.integer_or("first_seed", 1, Range::between(0, 1e15)));
  c.clocks = protocol::read_clocks(root);
  c.tdma = protocol::read_tdma(root);
  c.channel = protocol::read_channel(root);
  if (const auto th = root.optional_table("thesis")) {
    c.has_thesis = true;
    c.thesis_sync = th->numbers("sync_times_s", Range::non_negative(), 1, 1000);
    c.thesis_slot_start = th->number("slot_start_s", Range::non_negative());
  }
  return std::make_unique<SetupExperiment>(std::move(c));
}

}  // namespace

ExperimentKind protocol_setup_kind() {
  return {"protocol_setup", "Thesis Table 6.1: TDMA setup broadcasts, slot start and setup time", parse,
          "protocol_setup.py"};
}

}  // namespace mast::experiments
