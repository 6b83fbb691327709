// The full dwell-time certificate (problems/dwell_time/dwell_time_certificate.hpp): Morse,
// Lyapunov, Geromel-Colaneri LMI, common Lyapunov and the periodic lower bound.
//   Certify_TwoByTwoPair     the classic pair A1 = [0 1; -10 -1], A2 = [0 1; -0.1 -0.5]; target
//                            well under a second.
//   Certify_FiftyAgents      consensus of 50 agents over two random connected graphs (Laplacian
//                            form, damping 1, disagreement dimension 98); target within a minute.
//   Certify_RandomPair/n     two random n-state modes with a dwell-time gap (random_family.hpp),
//                            n = 5..40; DwellLarge_RandomPair/100 by name (minutes); targets
//                            under 60 s at n = 40 and 10 minutes at n = 100.
// Baselines in the same process: one 2x2 (resp. 98x98) matrix exponential plus an eigenvalue
// solve, the unit of work of the lower-bound search.
//   Gemm_System98 / Gemm_Eigen98   one 98x98 dgemm_ through the system BLAS, and through Eigen as
//                            CSDP's solves get it (solvers/sdp/csdp_gemm.hpp).
//   mast_bench --benchmark_filter='Certify|DwellBaseline|Gemm_' --benchmark_repetitions=3
//              --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <Eigen/Eigenvalues>
#include <optional>
#include <random>
#include <unsupported/Eigen/MatrixFunctions>

#include "mast/dynamics/graphs/random_graphs.hpp"
#include "mast/problems/dwell_time/consensus_family.hpp"
#include "mast/problems/dwell_time/dwell_time_certificate.hpp"
#include "mast/problems/dwell_time/random_family.hpp"
#include "mast/solvers/sdp/csdp_gemm.hpp"

extern "C" void dgemm_(const char* transa, const char* transb, const int* m, const int* n, const int* k,
                       const double* alpha, const double* a, const int* lda, const double* b, const int* ldb,
                       const double* beta, double* c, const int* ldc);

namespace {

namespace md = mast::dynamics;
namespace mp = mast::problems;

mp::ModeFamily classic_pair() {
  Eigen::MatrixXd a1(2, 2), a2(2, 2);
  a1 << 0, 1, -10, -1;
  a2 << 0, 1, -0.1, -0.5;
  return mp::mode_family({a1, a2});
}

mp::ModeFamily fifty_agents() {
  std::mt19937_64 rng(3);
  return mp::consensus_family({md::random_connected_graph(rng, 50, 0.05), md::random_connected_graph(rng, 50, 0.05)},
                              md::InteractionForm::laplacian, 1.0);
}

void exp_and_eigenvalues(benchmark::State& state, const Eigen::MatrixXd& a) {
  for (auto _ : state) {
    const Eigen::MatrixXd e = (a * 0.7).exp();
    benchmark::DoNotOptimize(e.eigenvalues().cwiseAbs().maxCoeff());
  }
}

void DwellBaseline_TwoByTwo(benchmark::State& state) { exp_and_eigenvalues(state, classic_pair().modes[0]); }
void DwellBaseline_NinetyEight(benchmark::State& state) { exp_and_eigenvalues(state, fifty_agents().modes[0]); }

void Certify_TwoByTwoPair(benchmark::State& state) {
  const auto family = classic_pair();
  double t = 0;
  for (auto _ : state) t = mp::certify_dwell_time(family).dwell_time;
  state.counters["dwell_time_s"] = t;
}

void Certify_FiftyAgents(benchmark::State& state) {
  const auto family = fifty_agents();
  double t = 0;
  for (auto _ : state) t = mp::certify_dwell_time(family).dwell_time;
  state.counters["dwell_time_s"] = t;
}

// A generic family of two random n-state modes (random_family.hpp, seed 1): above
// lmi_max_dimension the Lyapunov bound uses the Lyapunov equation and the LMI L-BFGS on its
// penalty. Counters: each stage's seconds, the bounds, and the dimension.
void Certify_RandomPair(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  std::mt19937_64 rng(1);
  const auto family = mp::mode_family(mp::random_oscillatory_modes(rng, n, 2));
  mp::DwellTimeCertificate c;
  for (auto _ : state) c = mp::certify_dwell_time(family);
  for (const auto& [stage, seconds] : c.stage_seconds) state.counters[stage + "_s"] = seconds;
  state.counters["dwell_time_s"] = c.dwell_time;
  state.counters["lower_bound_s"] = c.lower_bound ? c.lower_bound->dwell_time : 0;
}

void DwellLarge_RandomPair(benchmark::State& state) { Certify_RandomPair(state); }

void gemm98(benchmark::State& state, bool eigen) {
  const int n = 98;
  const Eigen::MatrixXd a = Eigen::MatrixXd::Random(n, n), b = Eigen::MatrixXd::Random(n, n);
  Eigen::MatrixXd c(n, n);
  const double one = 1, zero = 0;
  std::optional<mast::solvers::FastGemmScope> scope;
  if (eigen) scope.emplace();
  for (auto _ : state) {
    dgemm_("N", "N", &n, &n, &n, &one, a.data(), &n, b.data(), &n, &zero, c.data(), &n);
    benchmark::DoNotOptimize(c.data());
  }
  state.counters["GFlops"] = benchmark::Counter(2.0 * n * n * n, benchmark::Counter::kIsIterationInvariantRate);
}
void Gemm_System98(benchmark::State& state) { gemm98(state, false); }
void Gemm_Eigen98(benchmark::State& state) { gemm98(state, true); }

}  // namespace

BENCHMARK(Gemm_System98)->Unit(benchmark::kMicrosecond);
BENCHMARK(Gemm_Eigen98)->Unit(benchmark::kMicrosecond);
BENCHMARK(DwellBaseline_TwoByTwo)->Unit(benchmark::kMicrosecond);
BENCHMARK(DwellBaseline_NinetyEight)->Unit(benchmark::kMicrosecond);
BENCHMARK(Certify_TwoByTwoPair)->Unit(benchmark::kMillisecond);
BENCHMARK(Certify_FiftyAgents)->Unit(benchmark::kMillisecond)->Iterations(1);
// Dimension 100 takes minutes: DwellLarge_RandomPair/100 runs only when asked for by name.
BENCHMARK(Certify_RandomPair)->Unit(benchmark::kMillisecond)->Iterations(1)->Arg(5)->Arg(10)->Arg(20)->Arg(40);
BENCHMARK(DwellLarge_RandomPair)->Unit(benchmark::kMillisecond)->Iterations(1)->Arg(100);
