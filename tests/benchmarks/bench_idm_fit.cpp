// IDM calibration of Treiber's NGSIM follower veh24 over the whole file (61 s at 10 Hz, 612 gap
// residuals) on the gap objective calibTraj uses, by each least-squares back-end from the same
// start; one simulation of the follower is the baseline. Counters: residual and Jacobian
// evaluations per fit, iterations, the gap RMSE (m) and whether the fit converged (1) or not.
#include <benchmark/benchmark.h>

#include "mast/fitting/traffic/idm_fit.hpp"
#include "tests/support/fcdata_follower.hpp"

namespace {

namespace mf = mast::fitting;
namespace mp = mast::problems;

const mp::FollowerCase& veh24() {
  static const mp::FollowerCase c = mast::testing::read_fcdata_follower(mast::testing::veh24_path(), "veh24");
  return c;
}

void BM_IdmSimulateVeh24(benchmark::State& state) {
  const mp::IdmParameters p;
  for (auto _ : state) {
    auto sim = mp::simulate_idm_follower<double>(veh24(), p.vector());
    benchmark::DoNotOptimize(sim.y.data());
  }
}
BENCHMARK(BM_IdmSimulateVeh24)->Unit(benchmark::kMicrosecond);

void calibrate(benchmark::State& state, const char* solver) {
  mf::IdmFitOptions o;
  o.solver = solver;
  o.objective = mp::IdmObjective::gap;
  mf::IdmEstimate e;
  for (auto _ : state) {
    e = mf::calibrate_idm({veh24()}, o);
    if (!e.success()) state.SkipWithError("calibration failed");
    benchmark::DoNotOptimize(e.values.data());
  }
  state.counters["residual_evaluations"] = e.solve.residual_evaluations;
  state.counters["jacobian_evaluations"] = e.solve.jacobian_evaluations;
  state.counters["iterations"] = e.solve.iterations;
  state.counters["gap_rmse_m"] = e.errors.rms_gap;
  state.counters["converged"] = e.solve.status == mast::solvers::Status::solved ? 1 : 0;
}

void BM_IdmVeh24Ceres(benchmark::State& s) { calibrate(s, "ceres"); }
void BM_IdmVeh24CeresDogleg(benchmark::State& s) { calibrate(s, "ceres-dogleg"); }
void BM_IdmVeh24Ipopt(benchmark::State& s) { calibrate(s, "ipopt"); }
void BM_IdmVeh24Bobyqa(benchmark::State& s) { calibrate(s, "nlopt-bobyqa"); }
BENCHMARK(BM_IdmVeh24Ceres)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_IdmVeh24CeresDogleg)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_IdmVeh24Ipopt)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_IdmVeh24Bobyqa)->Unit(benchmark::kMillisecond);

}  // namespace
