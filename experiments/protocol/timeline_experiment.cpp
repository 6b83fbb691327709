// Fig. 6.7 (thesis 6.3.1, Experiment 1(d)): nine complete frames of the protocol, every packet
// at its true time: the four packets of the resync phase (node 1's request, node 0's sync,
// node 1's timestamp, node 0's marker) and the data slots of nodes 1..n. Checks what the thesis
// says one can verify on the figure: each node transmits inside its 20 ms slot and nothing
// collides.
#include <cmath>
#include <sstream>

#include "mast/experiments/protocol/protocol_config.hpp"
#include "mast/experiments/protocol/protocol_kinds.hpp"
#include "mast/common/text.hpp"

namespace mast::experiments {
namespace {

namespace dp = dynamics::protocol;
using common::fixed;

struct TimelineConfig {
  int agents = 6, first_frame = 50, frames = 9;
  std::uint64_t seed = 1;
  protocol::ClockSpread clocks;
  dp::TdmaProtocolOptions tdma;
  dp::ChannelOptions channel;
};

class TimelineExperiment : public Experiment {
 public:
  explicit TimelineExperiment(TimelineConfig c) : c_(std::move(c)) {}
  nlohmann::json inputs() const override {
    return {{"timeline", {{"agents", c_.agents}, {"first_frame", c_.first_frame}, {"frames", c_.frames}, {"seed", c_.seed}}},
            {"clocks", c_.clocks.inputs()},
            {"tdma", protocol::tdma_inputs(c_.tdma)},
            {"channel", protocol::channel_inputs(c_.channel)}};
  }

  ExperimentResult run() const override {
    dp::TdmaProtocol p(c_.clocks.draw(c_.agents, c_.seed), c_.tdma, c_.channel, c_.seed);
    const Eigen::MatrixX2d pos = protocol::random_positions(c_.agents, 10, 10, c_.seed);
    const long f0 = c_.first_frame, f1 = c_.first_frame + c_.frames;
    protocol::advance_static(p, p.frame_start(f1) + 1e-3, pos, p.frame_length());
    // Rows of the figure: 0-3 the resync phase, 4.. nodes 1..n (as Fig. 6.7's y-axis).
    common::CsvTable table({"row", "node", "kind", "frame", "t_s", "t_in_frame_s", "slot_error_s", "in_slot"});
    const double t0 = p.frame_start(f0), T = p.frame_length();
    long data = 0, outside = 0;
    double worst = 0;
    for (const auto& tx : p.transmissions()) {
      if (tx.start < t0 - (p.frame_length() - c_.agents * c_.tdma.slot) || tx.start >= p.frame_start(f1)) continue;
      int row = 0;
      switch (tx.kind) {
        case dp::PacketKind::request: row = 0; break;
        case dp::PacketKind::sync: row = 1; break;
        case dp::PacketKind::timestamp: row = 2; break;
        case dp::PacketKind::marker: row = 3; break;
        case dp::PacketKind::data: row = 3 + tx.node; break;
      }
      const bool inside = tx.kind != dp::PacketKind::data || std::abs(tx.error) < p.guard();
      if (tx.kind == dp::PacketKind::data) {
        ++data;
        outside += inside ? 0 : 1;
        worst = std::max(worst, std::abs(tx.error));
      }
      const double in_frame = std::fmod(tx.start - t0 + 10 * T, T);
      table.add_row({static_cast<double>(row), static_cast<double>(tx.node), static_cast<double>(static_cast<int>(tx.kind)),
                     static_cast<double>(tx.frame), tx.start, in_frame, tx.error, inside ? 1.0 : 0.0});
    }
    std::ostringstream md;
    md << c_.frames << " frames of " << fixed(T * 1e3, 1) << " ms (" << c_.agents << " slots of "
       << fixed(c_.tdma.slot * 1e3, 1) << " ms and a " << fixed(c_.tdma.resync_phase * 1e3, 1)
       << " ms resync phase): " << data << " data packets, " << outside << " outside their slot, worst slot error "
       << fixed(worst * 1e3, 3) << " ms against a guard of " << fixed(p.guard() * 1e3, 2) << " ms; "
       << p.channel_collisions() << " collided receptions.\n";
    const nlohmann::json plot = {{"agents", c_.agents}, {"frame_s", T}, {"slot_s", c_.tdma.slot},
                                 {"first_frame_start_s", t0}, {"frames", c_.frames},
                                 {"rows", {"request (node 1)", "sync (node 0)", "timestamp (node 1)", "marker (node 0)"}}};
    ExperimentResult result;
    result.tables = {{"timeline.csv", table}};
    result.texts = {{"timeline.md", md.str()}, {"plot_parameters.json", plot.dump(2) + "\n"}};
    result.outputs = {{"data_packets", data}, {"outside_slot", outside}, {"worst_slot_error_s", worst},
                      {"guard_s", p.guard()}, {"collided_receptions", p.channel_collisions()}, {"frame_s", T}};
    result.success = data == static_cast<long>(c_.frames) * c_.agents && outside == 0 && p.channel_collisions() == 0;
    result.status = result.success ? "every node in its slot in every frame, no collision"
                                   : "a node missed or left its slot, or packets collided";
    return result;
  }

 private:
  TimelineConfig c_;
};

std::unique_ptr<Experiment> parse(const ConfigTable& root) {
  TimelineConfig c;
  const ConfigTable s = root.table("timeline");
  c.agents = static_cast<int>(s.integer("agents", Range::between(2, 200)));
  c.first_frame = static_cast<int>(s.integer_or("first_frame", 50, Range::between(0, 1e6)));
  c.frames = static_cast<int>(s.integer_or("frames", 9, Range::between(1, 1000)));
  c.seed = static_cast<std::uint64_t>(s.integer_or("seed", 1, Range::between(0, 1e15)));
  c.clocks = protocol::read_clocks(root);
  c.tdma = protocol::read_tdma(root);
  c.channel = protocol::read_channel(root);
  return std::make_unique<TimelineExperiment>(std::move(c));
}

}  // namespace

ExperimentKind protocol_timeline_kind() {
  return {"protocol_timeline", "Thesis Fig. 6.7: nine TDMA frames, every packet against its slot", parse,
          "protocol_timeline.py"};
}

}  // namespace mast::experiments
