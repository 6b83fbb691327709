// The TDMA protocol simulator and the CSMA/CA baseline on the shared radio channel (thesis
// 6.2), all agents in range, no loss.
//
// TdmaProtocolFrames/n: the full discrete-event TDMA simulator (dynamics/protocol/
// tdma_protocol.hpp; record_timeline = false, as the experiments run it), one frame per
// iteration after the setup; counter frames_per_s. Baseline in the same process:
// TdmaFrameSchedule/n, the frame-only schedule simulate_tdma_frames (tdma_frames.hpp: clocks,
// sync and slots, no channel, no receptions) for the same n, 64 frames per iteration; the
// ratio of the two frames_per_s is what the channel, the receptions and the contingency rules
// cost. Counter sim_s_per_s: simulated seconds per wall second.
//
// CsmaCaSeconds/n: CSMA/CA at 10 Hz per agent (the protocol_tdma_vs_csma config), one simulated
// second per iteration, advanced in 20 ms windows as the experiment does; counter sim_s_per_s.
//   mast_bench --benchmark_filter='Tdma|Csma' --benchmark_min_time=0.2
#include <benchmark/benchmark.h>

#include "mast/dynamics/protocol/csma_ca.hpp"
#include "mast/dynamics/protocol/tdma_frames.hpp"
#include "mast/dynamics/protocol/tdma_protocol.hpp"

namespace {

namespace dp = mast::dynamics::protocol;

std::vector<dp::ClockParameters> clocks(int n) {
  std::vector<dp::ClockParameters> c(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {  // spread offsets and drifts like the experiments' +-2 s, +-50 ppm
    c[static_cast<std::size_t>(k)].offset = 2.0 * ((k * 37) % 101 - 50) / 50.0;
    c[static_cast<std::size_t>(k)].drift_ppm = 50.0 * ((k * 53) % 97 - 48) / 48.0;
    c[static_cast<std::size_t>(k)].jitter = 2e-4;
  }
  return c;
}

Eigen::MatrixX2d positions(int n) {  // a 10 m x 10 m square, range 100 m: all in range
  Eigen::MatrixX2d p(n, 2);
  for (int k = 0; k < n; ++k) p.row(k) << (k * 7 % 10), (k * 3 % 10);
  return p;
}

void TdmaProtocolFrames(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  dp::TdmaProtocolOptions o;
  o.record_timeline = false;
  dp::TdmaProtocol p(clocks(n), o, dp::ChannelOptions{}, 1);
  const Eigen::MatrixX2d pos = positions(n);
  double t = p.setup_time() + 0.5;
  p.advance(t, pos);
  for (auto _ : state) {
    t += p.frame_length();
    benchmark::DoNotOptimize(p.advance(t, pos));
  }
  if (p.log().collided != 0) state.SkipWithError("TDMA collided");
  const double frames = static_cast<double>(state.iterations());
  state.counters["frames_per_s"] = benchmark::Counter(frames, benchmark::Counter::kIsRate);
  state.counters["sim_s_per_s"] = benchmark::Counter(frames * p.frame_length(), benchmark::Counter::kIsRate);
}
BENCHMARK(TdmaProtocolFrames)->Arg(6)->Arg(100)->Unit(benchmark::kMicrosecond);

void TdmaFrameSchedule(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  constexpr int kFrames = 64;
  const auto c = clocks(n);
  const dp::TdmaOptions o;
  std::uint64_t seed = 1;
  double frame = 0;
  for (auto _ : state) {
    const dp::TdmaRun run = dp::simulate_tdma_frames(c, kFrames, o, seed++);
    frame = run.frame;
    benchmark::DoNotOptimize(run.transmissions);
  }
  const double frames = static_cast<double>(state.iterations()) * kFrames;
  state.counters["frames_per_s"] = benchmark::Counter(frames, benchmark::Counter::kIsRate);
  state.counters["sim_s_per_s"] = benchmark::Counter(frames * frame, benchmark::Counter::kIsRate);
}
BENCHMARK(TdmaFrameSchedule)->Arg(6)->Arg(100)->Unit(benchmark::kMicrosecond);

void CsmaCaSeconds(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  dp::CsmaOptions o;
  o.rate_hz = 10;
  dp::CsmaCa p(n, o, dp::ChannelOptions{}, 1);
  const Eigen::MatrixX2d pos = positions(n);
  double t = 0;
  for (auto _ : state) {
    const double end = t + 1.0;
    while (t < end - 1e-9) {
      t += 0.02;
      benchmark::DoNotOptimize(p.advance(t, pos));
    }
  }
  state.counters["sim_s_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["offered_load"] = n * o.rate_hz * p.channel().airtime(o.frame_bytes);
}
BENCHMARK(CsmaCaSeconds)->Arg(6)->Arg(100)->Unit(benchmark::kMillisecond);

}  // namespace
