// Collocation solve time against the number of nodes (Hermite-Simpson, Ipopt, one local start),
// for Drake's double-integrator check (-1, 0) -> (0, 0), |u| <= 1.
#include <benchmark/benchmark.h>

#include "mast/problems/time_optimal/double_integrator_collocation.hpp"

namespace {

void BM_CollocationSolve(benchmark::State& state) {
  const mast::problems::CollocationGrid grid{static_cast<int>(state.range(0)),
                                             mast::problems::CollocationScheme::hermite_simpson};
  int iterations = 0;
  for (auto _ : state) {
    const auto r = mast::problems::min_time_by_collocation(-1, 0, 0, 0, 1, grid, "ipopt", {}, {1.0});
    if (!r.result.success()) state.SkipWithError("collocation failed");
    iterations = r.result.iterations;
    benchmark::DoNotOptimize(r.duration);
  }
  state.counters["ipopt_iterations"] = iterations;
}
BENCHMARK(BM_CollocationSolve)->Arg(26)->Arg(51)->Arg(101)->Arg(201)->Arg(401)->Unit(benchmark::kMillisecond);

}  // namespace
