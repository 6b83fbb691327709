// Lane-less traffic at scale.
//
// ConeGraphs/n, InfluenceGraphs/n: all cone graphs (Kd-tree + exact predicates) and Algorithm
// 7.2.1 for n vehicles at the density of the scale case (three abreast, one row per 6 m: 2 m
// of road per vehicle), n = 10^2 .. 10^5; time per vehicle should grow like log n. The baseline
// is the all-pairs builder at the same n (only up to 10^3: it is O(n^2)); ConeGraphsKdTree is
// the same search through a CGAL Kd-tree.
//
// LaneLessScaleCase: the scale case, the same as scripts/bench/sumo_scale_case.py runs
// in SUMO: a straight one-way road 20 km x 12 m, 10,000 vehicles (70 % cars 4.5 m x 1.8 m, 30 %
// motorcycles 2.0 m x 0.8 m), 60 s at 10 Hz, every graph rebuilt at every step. Counter
// vehicle_updates_per_s = 10,000 x 600 / wall time of the run.
//   mast_bench --benchmark_filter='ConeGraphs|InfluenceGraphs|LaneLessScale'
#include <benchmark/benchmark.h>

#include <chrono>

#include "mast/dynamics/traffic/influence_graphs.hpp"
#include "mast/dynamics/traffic/lane_less_simulation.hpp"
#include "mast/dynamics/traffic/random_traffic.hpp"

namespace {

namespace tr = mast::dynamics::traffic;

constexpr double kRoadPerVehicle = 2.0;  // m: 10,000 vehicles on 20 km

tr::TrafficScene dense_scene(int n) {
  return tr::grid_scene(n, kRoadPerVehicle * n, 12, 3, tr::VehicleMix{}, 0.5, 10, 1);
}

tr::ConeOptions scale_cones() {
  tr::ConeOptions o;
  o.aov_y = 60 * M_PI / 180;
  o.range_y = 30;  // m: a driver looks 30 m ahead
  o.aov_x = 120 * M_PI / 180;
  return o;
}

void ConeGraphs(benchmark::State& state) {
  const tr::TrafficScene scene = dense_scene(static_cast<int>(state.range(0)));
  const tr::ConeOptions cones = scale_cones();
  for (auto _ : state) benchmark::DoNotOptimize(tr::cone_graphs(scene, cones));
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(ConeGraphs)->RangeMultiplier(10)->Range(100, 100'000)->Unit(benchmark::kMillisecond);

void ConeGraphsKdTree(benchmark::State& state) {
  const tr::TrafficScene scene = dense_scene(static_cast<int>(state.range(0)));
  const tr::ConeOptions cones = scale_cones();
  for (auto _ : state) benchmark::DoNotOptimize(tr::cone_graphs(scene, cones, tr::ConeSearch::kd_tree));
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(ConeGraphsKdTree)->RangeMultiplier(10)->Range(100, 100'000)->Unit(benchmark::kMillisecond);

void ConeGraphsBruteForce(benchmark::State& state) {
  const tr::TrafficScene scene = dense_scene(static_cast<int>(state.range(0)));
  const tr::ConeOptions cones = scale_cones();
  for (auto _ : state) benchmark::DoNotOptimize(tr::cone_graphs_brute_force(scene, cones));
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(ConeGraphsBruteForce)->RangeMultiplier(10)->Range(100, 1000)->Unit(benchmark::kMillisecond);

void InfluenceGraphs(benchmark::State& state) {
  const tr::TrafficScene scene = dense_scene(static_cast<int>(state.range(0)));
  const tr::ConeOptions cones = scale_cones();
  const tr::ConeGraphs g = tr::cone_graphs(scene, cones);
  tr::InfluenceOptions o;
  o.leader_y = kRoadPerVehicle * state.range(0) + 10;
  o.free_vehicles = tr::FreeVehicles::preferred_speed;
  for (auto _ : state) benchmark::DoNotOptimize(tr::influence_graphs(scene, g, cones, o));
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(InfluenceGraphs)->RangeMultiplier(10)->Range(100, 100'000)->Unit(benchmark::kMillisecond);

void LaneLessScaleCase(benchmark::State& state) {
  const int n = 10'000;
  const tr::TrafficScene scene = dense_scene(n);
  tr::LaneLessOptions o;
  o.cones = scale_cones();
  o.free_vehicles = tr::FreeVehicles::preferred_speed;
  o.gains.k_y = 1, o.gains.b_y = 1.5, o.gains.g_y = 4, o.gains.k_tilde = 0.2;
  o.gains.k_x = 1, o.gains.b_x = 1.5, o.gains.v_y0 = 10;
  o.duration = 60;
  o.step = 0.1;
  o.output_interval = 0;
  long updates = 0, switches = 0;
  double seconds = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const tr::LaneLessTrace trace = tr::simulate_lane_less(scene, {}, o);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    updates += trace.vehicle_updates;
    switches += static_cast<long>(trace.switches.size());
  }
  state.counters["vehicle_updates"] = static_cast<double>(updates) / state.iterations();
  state.counters["graph_switches"] = static_cast<double>(switches) / state.iterations();
  state.counters["vehicle_updates_per_s"] = static_cast<double>(updates) / seconds;
}
BENCHMARK(LaneLessScaleCase)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

}  // namespace
