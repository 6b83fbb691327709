// Throughput of the sampled min-max consensus tracking simulation
// (problems/consensus_tracking/sampled_tree_simulation.hpp): a 10,000-follower tree at 1 kHz,
// items = agent-steps. Target: >= 5e7 agent-steps/s on one core. Baselines in the same process
// over arrays of the same size:
//   Baseline_DoubleIntegrator  the bare exact update x += v h + u h^2/2, v += u h (vectorised);
//   Baseline_GatherSign        the same plus the parent gather and a sign law u = -beta sign(e),
//                              i.e. the memory pattern of the tree without (5.5)-(5.6), the
//                              hand-off and the statistics.
//   mast_bench --benchmark_filter=PursuitTree --benchmark_repetitions=5
//              --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "mast/problems/consensus_tracking/sampled_tree_simulation.hpp"

namespace {

namespace mp = mast::problems;

constexpr int kFollowers = 10'000;
constexpr int kBranching = 4;      // parent of i is (i - 1) / 4: depth 7 for 10,001 agents
constexpr double kPeriod = 0.001;  // 1 kHz
constexpr long kSteps = 1000;      // one simulated second per iteration

// A tree whose followers start scattered within 1.5 m of their parents, moving, behind a leader
// that switches its input every 0.25 s: the run mixes pursuit (bang-bang) and PID agents.
mp::SampledTreeSetup tree_setup() {
  const int n = kFollowers + 1;
  mp::SampledTreeSetup s;
  s.tree.leader = 0;
  s.tree.parent.assign(n, -1);
  s.tree.accel_bound.assign(n, 0.1375);
  s.initial.assign(n, {});
  s.offset.assign(n, 0.0);
  std::vector<int> depth(n, 0);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> z(-1.5, 1.5), zdot(-0.3, 0.3);
  for (int i = 1; i < n; ++i) {
    const int p = (i - 1) / kBranching;
    s.tree.parent[i] = p;
    depth[i] = depth[p] + 1;
    s.tree.accel_bound[i] = 0.9625 + 0.1375 * (depth[i] - 1);  // 7, 8, ... degrees
    s.initial[i] = {s.initial[p].position + z(rng), s.initial[p].velocity + zdot(rng)};
    s.offset[i] = (i % 2 ? 0.7 : -0.7);
  }
  s.leader_input = {{0.25, 0.5, 0.75}, {0.1, -0.1, 0.05, 0.0}};
  return s;
}

void run_tree(benchmark::State& state, bool handoff) {
  mp::SampledTreeOptions o;
  o.sample_period = kPeriod;
  o.duration = kSteps * kPeriod;
  o.handoff = handoff;
  o.record_every = 0;  // the benchmark path stores nothing
  mp::SampledTreeSimulation sim(tree_setup(), o);
  for (auto _ : state) {
    sim.reset();  // O(n) copies, 0.1 % of the 1000 steps
    sim.advance(kSteps);
    benchmark::ClobberMemory();
  }
  benchmark::DoNotOptimize(sim.result().consensus_time);
  state.SetItemsProcessed(state.iterations() * kSteps * kFollowers);
}

void BM_PursuitTree_Sampled_Handoff(benchmark::State& state) { run_tree(state, true); }
void BM_PursuitTree_Sampled_LawOnly(benchmark::State& state) { run_tree(state, false); }

void BM_PursuitTree_Baseline_DoubleIntegrator(benchmark::State& state) {
  const auto s = tree_setup();
  std::vector<double> x(s.initial.size()), v(s.initial.size()), u(s.initial.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    x[i] = s.initial[i].position;
    v[i] = s.initial[i].velocity;
    u[i] = (i % 3 ? 1 : -1) * s.tree.accel_bound[i];
  }
  const double h = kPeriod, half_h2 = 0.5 * kPeriod * kPeriod;
  for (auto _ : state) {
    for (long k = 0; k < kSteps; ++k) {
      for (std::size_t i = 1; i < x.size(); ++i) {
        x[i] += v[i] * h + u[i] * half_h2;
        v[i] += u[i] * h;
      }
      benchmark::ClobberMemory();
    }
  }
  benchmark::DoNotOptimize(x.data());
  state.SetItemsProcessed(state.iterations() * kSteps * kFollowers);
}

void BM_PursuitTree_Baseline_GatherSign(benchmark::State& state) {
  const auto s = tree_setup();
  const std::size_t n = s.initial.size();
  std::vector<double> x(n), v(n), beta(s.tree.accel_bound), offset(s.offset);
  std::vector<int> parent(s.tree.parent);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = s.initial[i].position;
    v[i] = s.initial[i].velocity;
  }
  const double h = kPeriod, half_h2 = 0.5 * kPeriod * kPeriod;
  for (auto _ : state) {
    for (long k = 0; k < kSteps; ++k) {
      for (std::size_t i = n - 1; i >= 1; --i) {  // children before parents, as the simulation
        const double e = x[i] - x[parent[i]] - offset[i];
        const double ui = e > 0 ? -beta[i] : beta[i];
        x[i] += v[i] * h + ui * half_h2;
        v[i] += ui * h;
      }
      benchmark::ClobberMemory();
    }
  }
  benchmark::DoNotOptimize(x.data());
  state.SetItemsProcessed(state.iterations() * kSteps * kFollowers);
}

}  // namespace

BENCHMARK(BM_PursuitTree_Sampled_Handoff)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PursuitTree_Sampled_LawOnly)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PursuitTree_Baseline_DoubleIntegrator)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PursuitTree_Baseline_GatherSign)->Unit(benchmark::kMillisecond);
