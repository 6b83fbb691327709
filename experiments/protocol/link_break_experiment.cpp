// Fig. 6.6 (thesis 6.3.1, Experiment 1(c)): six nodes; from frame `break_frame` on (the
// thesis's "slot number 260", read as the frame count on the figure's x-axis) node 3 hears
// neither node 0 nor node 1. It keeps its slot from the packets of the nodes it still hears
// (6.2.2, link break). Per frame: what node 3 sent and in which mode, and from whom it received.
#include <cmath>
#include <sstream>

#include "mast/experiments/protocol/protocol_config.hpp"
#include "mast/experiments/protocol/protocol_kinds.hpp"
#include "mast/common/text.hpp"

namespace mast::experiments {
namespace {

namespace dp = dynamics::protocol;
using common::fixed;

struct LinkBreakConfig {
  int agents = 6, node = 3, break_frame = 260, frames = 400;
  std::uint64_t seed = 1;
  protocol::ClockSpread clocks;
  dp::TdmaProtocolOptions tdma;
  dp::ChannelOptions channel;
};

class LinkBreakExperiment : public Experiment {
 public:
  explicit LinkBreakExperiment(LinkBreakConfig c) : c_(std::move(c)) {}
  nlohmann::json inputs() const override {
    return {{"link_break", {{"agents", c_.agents}, {"node", c_.node}, {"break_frame", c_.break_frame},
                            {"frames", c_.frames}, {"seed", c_.seed}}},
            {"clocks", c_.clocks.inputs()},
            {"tdma", protocol::tdma_inputs(c_.tdma)},
            {"channel", protocol::channel_inputs(c_.channel)}};
  }

  ExperimentResult run() const override {
    const auto clocks = c_.clocks.draw(c_.agents, c_.seed);
    const double cut = dp::TdmaProtocol(clocks, c_.tdma, c_.channel, c_.seed).frame_start(c_.break_frame);
    dp::ChannelOptions ch = c_.channel;
    ch.cuts.push_back({c_.node, 0, cut, INFINITY});
    ch.cuts.push_back({c_.node, 1, cut, INFINITY});
    dp::TdmaProtocol p(clocks, c_.tdma, ch, c_.seed);
    const Eigen::MatrixX2d pos = protocol::random_positions(c_.agents, 10, 10, c_.seed);
    protocol::advance_static(p, p.frame_start(c_.frames), pos, p.frame_length());

    const int n = c_.agents;
    std::vector<int> mode(static_cast<std::size_t>(c_.frames), -1);
    std::vector<double> error(static_cast<std::size_t>(c_.frames), NAN);
    for (const auto& tx : p.transmissions())
      if (tx.node == c_.node && tx.kind == dp::PacketKind::data && tx.frame >= 0 && tx.frame < c_.frames) {
        mode[static_cast<std::size_t>(tx.frame)] = static_cast<int>(tx.mode);
        error[static_cast<std::size_t>(tx.frame)] = tx.error;
      }
    // Receptions by node 3, per frame (a packet belongs to the frame it ends in; the resync
    // phase closes a frame).
    Eigen::MatrixXi heard = Eigen::MatrixXi::Zero(c_.frames, n + 1);
    const double t0 = p.frame_start(0), T = p.frame_length();
    for (const auto& r : p.receptions()) {
      if (r.receiver != c_.node || r.outcome != dp::Outcome::delivered) continue;
      const long f = static_cast<long>(std::floor((r.time - t0) / T));
      if (f >= 0 && f < c_.frames) heard(f, r.sender) = 1;
    }
    std::vector<std::string> cols = {"frame", "sent", "mode", "slot_error_s"};
    for (int k = 0; k <= n; ++k) cols.push_back("heard_node_" + std::to_string(k));
    common::CsvTable table(cols);
    const int settle = c_.break_frame + static_cast<int>(std::ceil(c_.tdma.reference_timeout / T)) + 1;
    long after = 0, kept = 0, derived = 0, reference_after = 0;
    double worst = 0;
    for (int f = 0; f < c_.frames; ++f) {
      std::vector<double> row = {static_cast<double>(f), mode[static_cast<std::size_t>(f)] >= 0 ? 1.0 : 0.0,
                                 static_cast<double>(mode[static_cast<std::size_t>(f)]), error[static_cast<std::size_t>(f)]};
      for (int k = 0; k <= n; ++k) row.push_back(heard(f, k));
      table.add_row(row);
      if (f >= c_.break_frame) reference_after += heard(f, 0) + heard(f, 1);
      if (f < settle) continue;
      ++after;
      if (mode[static_cast<std::size_t>(f)] >= 0) {
        ++kept;
        derived += mode[static_cast<std::size_t>(f)] == static_cast<int>(dp::SlotMode::derived);
        worst = std::max(worst, std::abs(error[static_cast<std::size_t>(f)]));
      }
    }
    std::ostringstream md;
    md << "Node " << c_.node << " loses nodes 0 and 1 at frame " << c_.break_frame << " (t = " << fixed(cut, 3)
       << " s). From frame " << settle << " (after the " << fixed(c_.tdma.reference_timeout, 2)
       << " s reference timeout) it sent in " << kept << " of " << after << " frames, " << derived
       << " of them with the slot derived from its neighbours' packets; worst slot error " << fixed(worst * 1e3, 3)
       << " ms against a guard of " << fixed(p.guard() * 1e3, 2) << " ms; packets heard from nodes 0 and 1 after the break: "
       << reference_after << "; collided receptions: " << p.channel_collisions() << ".\n";
    const nlohmann::json plot = {{"node", c_.node}, {"agents", n}, {"break_frame", c_.break_frame},
                                 {"modes", {"reference", "synced", "derived", "free_running"}}};
    ExperimentResult result;
    result.tables = {{"link_break.csv", table}};
    result.texts = {{"link_break.md", md.str()}, {"plot_parameters.json", plot.dump(2) + "\n"}};
    result.outputs = {{"break_time_s", cut}, {"frames_after_break", after}, {"frames_sent", kept},
                      {"frames_derived", derived}, {"worst_slot_error_s", worst}, {"guard_s", p.guard()},
                      {"reference_packets_heard_after_break", reference_after},
                      {"collided_receptions", p.channel_collisions()}};
    result.success = after > 0 && kept == after && derived == after && worst < p.guard() &&
                     p.channel_collisions() == 0 && reference_after == 0;
    result.status = result.success ? "node keeps its slot from its neighbours' packets in every frame, no collision"
                                   : "node missed a frame, left its slot, or packets collided";
    return result;
  }

 private:
  LinkBreakConfig c_;
};

std::unique_ptr<Experiment> parse(const ConfigTable& root) {
  LinkBreakConfig c;
  const ConfigTable s = root.table("link_break");
  c.agents = static_cast<int>(s.integer("agents", Range::between(3, 200)));
  c.node = static_cast<int>(s.integer("node", Range::between(2, c.agents)));
  c.frames = static_cast<int>(s.integer("frames", Range::between(2, 1e6)));
  c.break_frame = static_cast<int>(s.integer("break_frame", Range::between(1, c.frames - 1)));
  c.seed = static_cast<std::uint64_t>(s.integer_or("seed", 1, Range::between(0, 1e15)));
  c.clocks = protocol::read_clocks(root);
  c.tdma = protocol::read_tdma(root);
  c.channel = protocol::read_channel(root);
  return std::make_unique<LinkBreakExperiment>(std::move(c));
}

}  // namespace

ExperimentKind protocol_link_break_kind() {
  return {"protocol_link_break", "Thesis Fig. 6.6: a node loses nodes 0 and 1 and keeps its slot from its neighbours",
          parse, "protocol_link_break.py"};
}

}  // namespace mast::experiments
