// Cost of the closed-form time-optimal transfer, next to a same-process baseline of one sqrt and
// one division per case over the same array, so the ratio means something on a noisy machine.
// Reference: Ruckig's second-order (infinite-jerk) one-axis trajectory, ~0.1 us per call.
//   mast_bench --benchmark_filter=TimeOptimal --benchmark_repetitions=5
//              --benchmark_report_aggregates_only=true
// Two loop shapes: Batch sums results over the array (the compiler may vectorise it: throughput),
// PerCall forces each result out through DoNotOptimize (no vectorisation: one call at a time).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "mast/solvers/closed_form/switching_curve.hpp"
#include "mast/solvers/closed_form/time_optimal_transfer.hpp"

namespace {

struct Case {
  double x0, v0, xf, vf, a;
};

const std::vector<Case>& cases() {
  static const std::vector<Case> data = [] {
    std::mt19937_64 rng(42);
    std::uniform_real_distribution<double> x(-10, 10), v(-5, 5),
        loga(std::log(0.1), std::log(10.0));
    std::vector<Case> out(4096);
    for (Case& c : out) c = {x(rng), v(rng), x(rng), v(rng), std::exp(loga(rng))};
    return out;
  }();
  return data;
}

// Seconds per call (printed with an SI prefix, e.g. 7n = 7 ns): calls / seconds, inverted.
void set_time_per_call(benchmark::State& state, std::size_t calls_per_iteration) {
  const auto calls =
      static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(calls_per_iteration);
  state.SetItemsProcessed(calls);
  state.counters["per_call"] = benchmark::Counter(
      static_cast<double>(calls), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_TimeOptimal_ClosedForm_Batch(benchmark::State& state) {
  const auto& c = cases();
  for (auto _ : state) {
    double sum = 0;
    for (const Case& k : c) {
      const auto p = mast::solvers::time_optimal_transfer(k.x0, k.v0, k.xf, k.vf, k.a);
      sum += p.duration + p.switch_time + p.peak_velocity + p.first_sign;
    }
    benchmark::DoNotOptimize(sum);
  }
  set_time_per_call(state, c.size());
}

void BM_TimeOptimal_Baseline_SqrtDiv_Batch(benchmark::State& state) {
  const auto& c = cases();
  for (auto _ : state) {
    double sum = 0;
    for (const Case& k : c) sum += std::sqrt(std::abs(k.xf - k.x0)) / k.a;
    benchmark::DoNotOptimize(sum);
  }
  set_time_per_call(state, c.size());
}

void BM_TimeOptimal_ClosedForm_PerCall(benchmark::State& state) {
  const auto& c = cases();
  for (auto _ : state) {
    for (const Case& k : c) {
      auto p = mast::solvers::time_optimal_transfer(k.x0, k.v0, k.xf, k.vf, k.a);
      benchmark::DoNotOptimize(p);
    }
  }
  set_time_per_call(state, c.size());
}

void BM_TimeOptimal_Baseline_SqrtDiv_PerCall(benchmark::State& state) {
  const auto& c = cases();
  for (auto _ : state) {
    for (const Case& k : c) {
      double r = std::sqrt(std::abs(k.xf - k.x0)) / k.a;
      benchmark::DoNotOptimize(r);
    }
  }
  set_time_per_call(state, c.size());
}

void BM_TimeOptimal_FeedbackSign_PerCall(benchmark::State& state) {
  const auto& c = cases();
  for (auto _ : state) {
    for (const Case& k : c) {
      int q = mast::solvers::feedback_sign(k.x0, k.v0, k.xf, k.vf, k.a);
      benchmark::DoNotOptimize(q);
    }
  }
  set_time_per_call(state, c.size());
}

}  // namespace

BENCHMARK(BM_TimeOptimal_ClosedForm_Batch);
BENCHMARK(BM_TimeOptimal_Baseline_SqrtDiv_Batch);
BENCHMARK(BM_TimeOptimal_ClosedForm_PerCall);
BENCHMARK(BM_TimeOptimal_Baseline_SqrtDiv_PerCall);
BENCHMARK(BM_TimeOptimal_FeedbackSign_PerCall);
