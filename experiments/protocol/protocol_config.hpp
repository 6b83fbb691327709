#pragma once
// Config pieces shared by the protocol experiments (thesis 6.2-6.3.1):
//   [clocks]                      # the agents' crystals, drawn per run from the seed
//   offset_s = 2.0                # offsets uniform in +-offset_s
//   drift_ppm = 50.0              # drifts uniform in +-drift_ppm (crystals: tens of ppm)
//   jitter_s = 2e-4               # standard deviation of a reception timestamp
//   [tdma]                        # optional; every key optional (defaults: the thesis's)
//   slot_s = 0.02, frame_bytes = 20, sync_broadcasts = 10, sync_spacing_s = 0.23,
//   sync_spacing_jitter_s = 0.004, allotment_s = 1.03, resync_phase_s = 0.2, resync = true,
//   reference_timeout_s = 1.0, complete_loss_timeout_s = 15.0
//   [channel]                     # optional
//   range_m = 100.0, bit_rate_bps = 115200.0
//   walls_m = [[x1, y1, x2, y2], ...]   # segments that cut the line of sight
//   [channel.loss]                # Gilbert-Elliott per directed link, per packet; optional
//   good_to_bad = 0.0, bad_to_good = 1.0, loss_good = 0.0, loss_bad = 1.0
//   [csma]                        # optional, the CSMA/CA baseline (csma_ca.hpp)
#include <cstdint>
#include <nlohmann/json.hpp>
#include <vector>

#include "mast/dynamics/protocol/csma_ca.hpp"
#include "mast/dynamics/protocol/node_clock.hpp"
#include "mast/dynamics/protocol/radio_channel.hpp"
#include "mast/dynamics/protocol/tdma_protocol.hpp"
#include "mast/experiments/config/config_table.hpp"

namespace mast::experiments::protocol {

struct ClockSpread {
  double offset = 2.0, drift_ppm = 50.0, jitter = 2e-4;
  /// n clocks drawn from the spread; the same seed gives the same clocks.
  std::vector<dynamics::protocol::ClockParameters> draw(int n, std::uint64_t seed) const;
  nlohmann::json inputs() const;
};

ClockSpread read_clocks(const ConfigTable& root);  // [clocks], optional: defaults above
dynamics::protocol::TdmaProtocolOptions read_tdma(const ConfigTable& root);
dynamics::protocol::ChannelOptions read_channel(const ConfigTable& root);
/// A loss table: good_to_bad, bad_to_good, loss_good, loss_bad (each optional, in [0, 1]).
dynamics::protocol::GilbertElliott read_loss(const ConfigTable& loss);

/// [csma], optional: the CSMA/CA MAC (frame_bytes defaults to TDMA's); rate_hz is not read here.
dynamics::protocol::CsmaOptions read_csma(const ConfigTable& root, int default_frame_bytes);
nlohmann::json csma_inputs(const dynamics::protocol::CsmaOptions& o);
nlohmann::json tdma_inputs(const dynamics::protocol::TdmaProtocolOptions& o);
nlohmann::json channel_inputs(const dynamics::protocol::ChannelOptions& o);

/// n agents placed uniformly at random in [0, width] x [0, height] m (the thesis's test areas).
Eigen::MatrixX2d random_positions(int n, double width, double height, std::uint64_t seed);

}  // namespace mast::experiments::protocol

namespace mast::experiments::protocol {

/// Advances a network to `until` in windows of `window` s with the positions held fixed.
void advance_static(dynamics::protocol::PacketNetwork& net, double until, const Eigen::MatrixX2d& positions,
                    double window);

/// Mean and sample standard deviation (0 for one value); NaN mean for none.
struct MeanSd {
  double mean = 0, sd = 0, min = 0, max = 0;
};
MeanSd mean_sd(const std::vector<double>& v);

}  // namespace mast::experiments::protocol
