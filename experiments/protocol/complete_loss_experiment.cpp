// 6.2.2, complete loss of reception: node `node` hears nothing during [loss_at, loss_at +
// loss_duration) but is still heard. It keeps its slot on its own clock for the 15 s of the
// thesis, then only listens, and re-synchronises when reception returns. Swept over a change of
// its clock's drift at the moment of the loss: its slot error grows as drift x time, so it
// collides with its neighbour's slot at guard / drift seconds, before the 15 s are over exactly
// when the drift exceeds guard / 15 s (the thesis: "acceptable synchronization of up to 20 ms ...
// after which data packet collisions tend to occur").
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

struct CompleteLossConfig {
  int agents = 6, node = 3;
  double loss_at = 20, loss_duration = 40, duration = 90;
  std::vector<double> drift_change_ppm;
  std::uint64_t seed = 1;
  protocol::ClockSpread clocks;
  dp::TdmaProtocolOptions tdma;
  dp::ChannelOptions channel;
};

class CompleteLossExperiment : public Experiment {
 public:
  explicit CompleteLossExperiment(CompleteLossConfig c) : c_(std::move(c)) {}
  nlohmann::json inputs() const override {
    return {{"complete_loss", {{"agents", c_.agents}, {"node", c_.node}, {"loss_at_s", c_.loss_at},
                               {"loss_duration_s", c_.loss_duration}, {"duration_s", c_.duration},
                               {"drift_change_ppm", c_.drift_change_ppm}, {"seed", c_.seed}}},
            {"clocks", c_.clocks.inputs()},
            {"tdma", protocol::tdma_inputs(c_.tdma)},
            {"channel", protocol::channel_inputs(c_.channel)}};
  }

  ExperimentResult run() const override {
    common::CsvTable table({"drift_change_ppm", "sent_during_loss", "last_sent_after_loss_s", "first_collision_after_loss_s",
                             "predicted_collision_after_loss_s", "predicted_collides", "collides", "sent_after_return",
                             "worst_error_after_return_s"});
    common::CsvTable series({"drift_change_ppm", "t_after_loss_s", "slot_error_s"});
    std::ostringstream md;
    md << "| drift change (ppm) | sent while deaf | last sent (s after loss) | first collision (s after loss) | "
          "predicted guard / drift (s) | sent after return |\n|---|---|---|---|---|---|\n";
    nlohmann::json rows = nlohmann::json::array();
    bool all_agree = true;
    double guard = 0, timeout = c_.tdma.complete_loss_timeout;
    const Eigen::MatrixX2d pos = protocol::random_positions(c_.agents, 10, 10, c_.seed);
    for (double ppm : c_.drift_change_ppm) {
      auto clocks = c_.clocks.draw(c_.agents, c_.seed);
      clocks[static_cast<std::size_t>(c_.node - 1)].drift_change_ppm = ppm;
      clocks[static_cast<std::size_t>(c_.node - 1)].drift_change_at = c_.loss_at;
      dp::ChannelOptions ch = c_.channel;
      const double back = c_.loss_at + c_.loss_duration;
      ch.cuts.push_back({c_.node, -1, c_.loss_at, back, true});
      dp::TdmaProtocol p(clocks, c_.tdma, ch, c_.seed);
      protocol::advance_static(p, c_.duration, pos, p.frame_length());
      guard = p.guard();
      long during = 0, after = 0;
      double last = NAN, worst_after = 0;
      for (const auto& tx : p.transmissions()) {
        if (tx.node != c_.node || tx.kind != dp::PacketKind::data) continue;
        if (tx.start >= c_.loss_at && tx.start < back) {
          ++during;
          last = tx.start - c_.loss_at;
          series.add_row({ppm, tx.start - c_.loss_at, tx.error});
        } else if (tx.start >= back + 2 * p.frame_length()) {
          ++after;
          worst_after = std::max(worst_after, std::abs(tx.error));
        }
      }
      double first = NAN;
      for (const auto& c : p.collisions())
        if ((c.first == c_.node || c.second == c_.node) && c.time >= c_.loss_at) { first = c.time - c_.loss_at; break; }
      const double predicted = ppm > 0 ? guard / (ppm * 1e-6) : INFINITY;
      const bool predicted_collides = predicted < timeout, collides = !std::isnan(first);
      const bool stopped = std::isnan(last) || last <= timeout + p.frame_length();
      all_agree = all_agree && predicted_collides == collides && stopped && after > 0 && worst_after < guard;
      table.add_row({ppm, static_cast<double>(during), last, first, predicted, predicted_collides ? 1.0 : 0.0,
                     collides ? 1.0 : 0.0, static_cast<double>(after), worst_after});
      md << "| " << ppm << " | " << during << " | " << fixed(last, 2) << " | " << fixed(first, 2) << " | "
         << fixed(predicted, 2) << " | " << after << " |\n";
      rows.push_back({{"drift_change_ppm", ppm}, {"sent_during_loss", during}, {"last_sent_after_loss_s", number_or_null(last)},
                      {"first_collision_after_loss_s", number_or_null(first)},
                      {"predicted_collision_after_loss_s", number_or_null(predicted)}, {"collides", collides},
                      {"predicted_collides", predicted_collides}, {"sent_after_return", after}});
    }
    const double bound_ppm = guard / timeout * 1e6;
    md << "\nBound: a deaf node collides before its " << fixed(timeout, 1) << " s are over when its drift exceeds guard / "
       << fixed(timeout, 1) << " s = " << fixed(bound_ppm, 0) << " ppm (guard " << fixed(guard * 1e3, 2) << " ms).\n";
    const nlohmann::json plot = {{"guard_s", guard}, {"timeout_s", timeout}, {"bound_ppm", bound_ppm}};
    ExperimentResult result;
    result.tables = {{"complete_loss.csv", table}, {"slot_error.csv", series}};
    result.texts = {{"complete_loss.md", md.str()}, {"plot_parameters.json", plot.dump(2) + "\n"}};
    result.outputs = {{"drifts", rows}, {"guard_s", guard}, {"timeout_s", timeout}, {"drift_bound_ppm", bound_ppm},
                      {"all_agree", all_agree}};
    result.success = all_agree;
    result.status = all_agree ? "the node stops after the timeout, collides exactly past the drift bound, and returns"
                              : "a run disagrees with the drift bound, kept sending past the timeout, or did not return";
    return result;
  }

 private:
  CompleteLossConfig c_;
};

std::unique_ptr<Experiment> parse(const ConfigTable& root) {
  CompleteLossConfig c;
  const ConfigTable s = root.table("complete_loss");
  c.agents = static_cast<int>(s.integer("agents", Range::between(3, 200)));
  c.node = static_cast<int>(s.integer("node", Range::between(2, c.agents)));
  c.loss_at = s.number("loss_at_s", Range::positive());
  c.loss_duration = s.number("loss_duration_s", Range::positive());
  c.duration = s.number("duration_s", Range::positive());
  if (c.duration <= c.loss_at + c.loss_duration + 5) s.fail("duration_s", "must leave at least 5 s after the loss ends");
  c.drift_change_ppm = s.numbers("drift_change_ppm", Range::between(-1e5, 1e5), 1, 100);
  c.seed = static_cast<std::uint64_t>(s.integer_or("seed", 1, Range::between(0, 1e15)));
  c.clocks = protocol::read_clocks(root);
  c.tdma = protocol::read_tdma(root);
  c.channel = protocol::read_channel(root);
  return std::make_unique<CompleteLossExperiment>(std::move(c));
}

}  // namespace

ExperimentKind protocol_complete_loss_kind() {
  return {"protocol_complete_loss", "Thesis 6.2.2: a deaf node's 15 s on its own clock against drift", parse,
          "protocol_complete_loss.py"};
}

}  // namespace mast::experiments
