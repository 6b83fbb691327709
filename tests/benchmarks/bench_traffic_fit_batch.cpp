// The batch identification's throughput: fits per second over a synthetic recording of 1,000
// car-following pairs (MAST_BENCH_BATCH_PAIRS to change), every vehicle through fit_vehicle as
// `mast fit traffic --all-vehicles` runs it (the followers fitted: lane-less model and IDM; the
// leaders skipped for having no leader), on 1 and then 2 threads in the same process; the
// counters are the fits per second and their ratio to 1 thread. The two passes must give the
// same records. MAST_BENCH_KEEP_RECORDING=DIR keeps the recording and its batch config in DIR,
// for scripts/bench/batch_fit_ranks.sh, which times the command line on threads and ranks.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "mast/experiments/config/config_table.hpp"
#include "mast/experiments/sweep/shared_work.hpp"
#include "mast/experiments/traffic_fit/batch_config.hpp"
#include "mast/experiments/traffic_fit/vehicle_fit.hpp"
#include "mast/fitting/traffic/synthetic_recording.hpp"

namespace {

namespace fs = std::filesystem;
namespace tf = mast::experiments::traffic_fit;

tf::BatchConfig thousand_pairs() {
  const char* env = std::getenv("MAST_BENCH_BATCH_PAIRS");
  mast::fitting::SyntheticRecordingOptions o;
  o.pairs = env ? std::max(1, std::atoi(env)) : 1000;
  mast::fitting::SyntheticClass car{"car", {}, 4.5, 1.8};
  auto& g = car.truth.gains;
  g.k_y = 0.3, g.b_y = 0.9, g.g_y = 8, g.k_tilde = 1.0, g.k_x = 0.6, g.b_x = 1.4, g.m = 0, g.v_y0 = 10, g.vx_smoothing = 0.05;
  o.classes = {car};
  o.cones.range_y = 100;
  const char* keep = std::getenv("MAST_BENCH_KEEP_RECORDING");
  const fs::path d = keep ? fs::path(keep) : fs::temp_directory_path() / ("mast_bench_batch_" + std::to_string(::getpid()));
  fs::create_directories(d);
  std::ofstream(d / "recording.csv") << mast::fitting::to_table(mast::fitting::synthetic_recording(o)).to_csv();
  const std::string text = R"([data]
file = "recording.csv"
format = "csv"
road_width_m = 7.0
[cases]
range_y_m = 100.0
sigma_x_m = 0.05
sigma_y_m = 0.1
[batch]
calibration_s = 20.0
validation_s = 10.0
[fit]
parameters = ["k_y", "b_y", "g_y", "k_tilde"]
[start]
k_y = 0.2
b_y = 0.8
g_y_m = 10.0
k_tilde_s = 0.5
m_per_s = 0.0
)";
  const auto root = mast::experiments::ConfigTable::parse(text, (d / "batch.toml").string());
  tf::BatchConfig c = tf::read_batch_config(root);
  if (keep) std::ofstream(d / "batch.toml") << "[experiment]\nkind = \"traffic_fit_batch\"\n" << text;
  else fs::remove_all(d);
  return c;
}

void BM_BatchFitOneThenTwoThreads(benchmark::State& state) {
  const tf::BatchConfig c = thousand_pairs();
  const auto plan = c.plan();
  double per_s[2] = {0, 0};
  long fits = 0;
  for (auto _ : state) {
    std::vector<nlohmann::json> records[2];
    for (int t = 0; t < 2; ++t) {
      records[t].resize(plan.size());
      const auto t0 = std::chrono::steady_clock::now();
      mast::experiments::run_on_threads(plan.size(), t + 1,
                                        [&](std::size_t k) { records[t][k] = tf::fit_vehicle(c, plan[k]); });
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      fits = std::count_if(records[t].begin(), records[t].end(), [](const auto& r) { return r.contains("status"); });
      per_s[t] = static_cast<double>(fits) / s;
    }
    if (records[0] != records[1]) state.SkipWithError("2 threads gave other records than 1 thread");
  }
  state.counters["vehicles"] = static_cast<double>(plan.size());
  state.counters["fits"] = static_cast<double>(fits);
  state.counters["fits_per_s_1_thread"] = per_s[0];
  state.counters["fits_per_s_2_threads"] = per_s[1];
  state.counters["ratio_2_to_1_threads"] = per_s[1] / per_s[0];
}
BENCHMARK(BM_BatchFitOneThenTwoThreads)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

}  // namespace
