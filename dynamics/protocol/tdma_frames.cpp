#include "mast/dynamics/protocol/tdma_frames.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace mast::dynamics::protocol {

TdmaRun simulate_tdma_frames(const std::vector<ClockParameters>& params, int frames,
                             const TdmaOptions& o, std::uint64_t seed) {
  const int n = static_cast<int>(params.size());
  TdmaRun run;
  run.transmission = o.frame_bytes * 10.0 / o.baud;
  run.guard = o.slot - run.transmission;
  run.frame = n * o.slot + o.resync_window;
  if (n < 2) throw std::invalid_argument("TDMA: needs at least 2 nodes, got " + std::to_string(n));
  if (!(o.slot > 0 && o.baud > 0 && o.sync_spacing > 0 && o.resync_window >= 0 && o.allotment >= 0) ||
      o.sync_broadcasts < 1 || frames < 0)
    throw std::invalid_argument("TDMA: slot, baud and spacings must be positive, counts >= 1");
  if (run.guard <= 0) {
    std::ostringstream m;
    m << "TDMA: a frame of " << o.frame_bytes << " bytes at " << o.baud << " baud takes "
      << run.transmission * 1e3 << " ms, longer than the " << o.slot * 1e3 << " ms slot";
    throw std::invalid_argument(m.str());
  }
  std::vector<LocalClock> clock;
  for (int i = 0; i < n; ++i) clock.emplace_back(params[static_cast<std::size_t>(i)], seed * 1000003ULL + static_cast<std::uint64_t>(i));
  std::vector<ReferenceSync> sync(static_cast<std::size_t>(n), ReferenceSync(o.sync_window));
  auto broadcast = [&](double t) {  // node 0 sends at true t; node 1 reports its timestamp
    const double ref = clock[0].timestamp(t);
    for (int i = 1; i < n; ++i) sync[static_cast<std::size_t>(i)].add(clock[static_cast<std::size_t>(i)].timestamp(t), ref);
  };
  for (int k = 0; k < o.sync_broadcasts; ++k) broadcast(k * o.sync_spacing);
  run.setup = (o.sync_broadcasts - 1) * o.sync_spacing + o.allotment;
  const double r0 = clock[0].read(run.setup);  // the schedule lives on node 1's clock
  struct Tx {
    int node;
    double start, end, error;
  };
  std::vector<Tx> tx(static_cast<std::size_t>(n));
  for (int f = 0; f < frames; ++f) {
    const double frame_start = r0 + f * run.frame;
    for (int i = 0; i < n; ++i) {
      const double target = frame_start + i * o.slot;  // reference time of slot i+1
      const double ideal = clock[0].true_time(target);
      const double start =
          i == 0 ? ideal : clock[static_cast<std::size_t>(i)].true_time(sync[static_cast<std::size_t>(i)].to_own(target));
      tx[static_cast<std::size_t>(i)] = {i + 1, start, start + run.transmission, start - ideal};
      run.max_sync_error = std::max(run.max_sync_error, std::abs(start - ideal));
      ++run.transmissions;
    }
    std::vector<Tx> order = tx;
    std::sort(order.begin(), order.end(), [](const Tx& a, const Tx& b) { return a.start < b.start; });
    for (std::size_t k = 1; k < order.size(); ++k) {
      const Tx &a = order[k - 1], &b = order[k];
      if (b.start >= a.end) continue;
      TdmaCollision c{f, a.node, b.node, b.start, a.end - b.start, a.error, b.error, {}};
      std::ostringstream why;
      why << "frame " << f << " at t = " << b.start << " s: node " << b.node << " starts "
          << c.overlap * 1e3 << " ms before node " << a.node << " ends; synchronisation errors "
          << a.error * 1e3 << " ms (node " << a.node << ") and " << b.error * 1e3 << " ms (node "
          << b.node << ") against a guard of " << run.guard * 1e3 << " ms";
      c.why = why.str();
      run.collisions.push_back(std::move(c));
    }
    if (o.resync) broadcast(clock[0].true_time(frame_start + n * o.slot + o.resync_window / 2));
  }
  return run;
}

}  // namespace mast::dynamics::protocol
