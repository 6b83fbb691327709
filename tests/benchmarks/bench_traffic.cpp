// Lane-less traffic at scale.
//
// ConeGraphs/n, InfluenceGraphs/n: all cone graphs (Kd-tree + exact predicates) and Algorithm
// 7.2.1 for n vehicles at the density of the scale case (three abreast, one row per 6 m: 2 m
// of road per vehicle), n = 10^2 .. 10^5; time per vehicle should grow like log n. The baseline
// is the all-pairs builder at the same n (only up to 10^3: it is O(n^2)); ConeGraphsKdTree is
// the same search through a CGAL Kd-tree.
//
// ConeGraphsSteps/skin_cm/threads: the cone graphs of the scale case's 10,000 vehicles at each
// of 100 steps of 0.1 s of motion (speeds 10 +- 1 m/s along the road, lateral drifts up to
// 0.3 m/s), from scratch (skin 0) or from Verlet lists with that skin, on 1 or 2 threads. The
// motion (O(n) per step) is inside the timing for all variants alike. Counter rebuilds: the
// fraction of steps that rebuilt the lists.
//
// LaneLessScaleCase/threads/skin_cm: the scale case, the same as scripts/bench/sumo_scale_case.py runs
// in SUMO: a straight one-way road 20 km x 12 m, 10,000 vehicles (70 % cars 4.5 m x 1.8 m, 30 %
// motorcycles 2.0 m x 0.8 m), 60 s at 10 Hz, every graph rebuilt at every step. Counter
// vehicle_updates_per_s = 10,000 x 600 / wall time of the run; cone_edges_per_driver_start and
// _end: the cone graphs' edges per driver at t = 0 and 60 s (a second run, untimed).
//
// LaneLessGrowth/vehicles/threads: the scale case's density and model from 10^3 to 10^6
// vehicles (the road 2 m per vehicle long: 2,000 km for 10^6), 5 s at 10 Hz, on 1 or 2
// threads. Counters: seconds_per_step, vehicle_updates_per_s, and the process's memory:
// peak_rss_mb (the high-water mark of the resident set) and rss_per_vehicle_bytes (that mark
// less the resident set before the scene was made, over n). The memory counters describe one
// size only when the process runs that size alone: scripts/bench/lane_less_growth.sh runs each
// size in a process of its own.
//   mast_bench --benchmark_filter='ConeGraphs|InfluenceGraphs|LaneLessScale'
#include <benchmark/benchmark.h>

#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <random>

#include "mast/common/chunk_pool.hpp"

#include "mast/dynamics/traffic/influence_graphs.hpp"
#include "mast/dynamics/traffic/lane_less_simulation.hpp"
#include "mast/dynamics/traffic/random_traffic.hpp"
#include "mast/dynamics/traffic/scale_case.hpp"

namespace {

namespace tr = mast::dynamics::traffic;

// The scale case of dynamics/traffic/scale_case.hpp.
tr::TrafficScene dense_scene(int n) { return tr::scale_case_scene(n); }
tr::ConeOptions scale_cones() { return tr::scale_case_options(0).cones; }
tr::LaneLessOptions scale_options(double duration) { return tr::scale_case_options(duration); }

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

void ConeGraphsSteps(benchmark::State& state) {
  const int n = 10'000;
  const double skin = static_cast<double>(state.range(0)) / 100;
  const int threads = static_cast<int>(state.range(1));
  const tr::TrafficScene start = dense_scene(n);
  const tr::ConeOptions cones = scale_cones();
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> unit(-1, 1);
  std::vector<double> vx(static_cast<std::size_t>(n)), vy(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) vx[static_cast<std::size_t>(i)] = 0.3 * unit(rng), vy[static_cast<std::size_t>(i)] = 10 + unit(rng);
  mast::common::ChunkPool pool(threads);
  long steps = 0, rebuilds = 0;
  for (auto _ : state) {
    tr::TrafficScene s = start;
    tr::ConeCandidates lists;
    lists.skin = skin > 0 ? skin : 1;
    tr::ConeGraphs g;
    for (int step = 0; step < 100; ++step) {
      if (skin > 0) {
        tr::cone_graphs(s, cones, lists, g, &pool);
      } else {
        tr::cone_graphs(s, cones, tr::ConeSearch::sorted_y, g, &pool);
      }
      benchmark::DoNotOptimize(g.ahead.data());
      for (std::size_t i = 0; i < s.vehicles.size(); ++i) {
        tr::Vehicle& v = s.vehicles[i];
        v.y += 0.1 * vy[i];
        v.x += 0.1 * vx[i];
        if (v.left() < 0 || v.right() > s.road.width) vx[i] = -vx[i];
      }
    }
    steps += 100;
    rebuilds += skin > 0 ? lists.rebuilds : 100;
  }
  state.counters["rebuilds"] = static_cast<double>(rebuilds) / static_cast<double>(steps);
  state.SetItemsProcessed(state.iterations() * 100 * n);
}
BENCHMARK(ConeGraphsSteps)
    ->ArgNames({"skin_cm", "threads"})
    ->ArgsProduct({{0, 50, 100, 200}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void InfluenceGraphs(benchmark::State& state) {
  const tr::TrafficScene scene = dense_scene(static_cast<int>(state.range(0)));
  const tr::ConeOptions cones = scale_cones();
  const tr::ConeGraphs g = tr::cone_graphs(scene, cones);
  tr::InfluenceOptions o;
  o.leader_y = tr::kScaleRoadPerVehicle * state.range(0) + 10;
  o.free_vehicles = tr::FreeVehicles::preferred_speed;
  for (auto _ : state) benchmark::DoNotOptimize(tr::influence_graphs(scene, g, cones, o));
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(InfluenceGraphs)->RangeMultiplier(10)->Range(100, 100'000)->Unit(benchmark::kMillisecond);

void LaneLessScaleCase(benchmark::State& state) {
  const int n = 10'000;
  const tr::TrafficScene scene = dense_scene(n);
  tr::LaneLessOptions o = scale_options(60);
  o.threads = static_cast<int>(state.range(0));
  o.cone_skin = static_cast<double>(state.range(1)) / 100;
  long updates = 0, switches = 0, rebuilds = 0, overlaps = 0;
  double seconds = 0, separation = 0, first_overlap = 0, depth = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const tr::LaneLessTrace trace = tr::simulate_lane_less(scene, {}, o);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    updates += trace.vehicle_updates;
    switches += static_cast<long>(trace.switches.size());
    rebuilds += trace.cone_list_rebuilds;
    overlaps += trace.overlaps.events;
    separation = trace.overlaps.min_separation;
    first_overlap = trace.overlaps.first_t;
    depth = trace.overlaps.max_depth;
  }
  state.counters["vehicle_updates"] = static_cast<double>(updates) / state.iterations();
  state.counters["graph_switches"] = static_cast<double>(switches) / state.iterations();
  state.counters["vehicle_updates_per_s"] = static_cast<double>(updates) / seconds;
  state.counters["cone_list_rebuilds"] = static_cast<double>(rebuilds) / state.iterations();
  state.counters["overlap_events"] = static_cast<double>(overlaps) / state.iterations();
  state.counters["min_separation_m"] = separation;
  state.counters["first_overlap_s"] = first_overlap;
  state.counters["max_penetration_m"] = depth;
  // Edges of the cone graphs per driver at the start and at the end (outside the timing): the
  // work of a build grows with them as the footprints pile into each other.
  const tr::LaneLessTrace last = tr::simulate_lane_less(scene, {}, o);
  for (const auto* at : {&last.samples.front(), &last.samples.back()}) {
    tr::TrafficScene s = scene;
    s.vehicles = at->vehicles;
    const tr::ConeGraphs g = tr::cone_graphs(s, o.cones);
    double edges = 0;
    for (int i = 0; i < n; ++i) edges += static_cast<double>(g.ahead[i].size() + g.left[i].size() + g.right[i].size());
    state.counters[at == &last.samples.front() ? "cone_edges_per_driver_start" : "cone_edges_per_driver_end"] = edges / n;
  }
}
BENCHMARK(LaneLessScaleCase)
    ->ArgNames({"threads", "skin_cm"})
    ->Args({1, 0})
    ->Args({1, 100})
    ->Args({2, 0})
    ->Args({2, 100})
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

// Resident set now (/proc/self/statm) and its high-water mark (getrusage), in bytes.
double resident_bytes() {
  std::ifstream statm("/proc/self/statm");
  long pages = 0, resident = 0;
  statm >> pages >> resident;
  return static_cast<double>(resident) * static_cast<double>(::sysconf(_SC_PAGESIZE));
}
double peak_resident_bytes() {
  rusage u{};
  ::getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) * 1024.0;  // ru_maxrss is in KiB on Linux
}

void LaneLessGrowth(benchmark::State& state) {
  const double before = resident_bytes();
  const int n = static_cast<int>(state.range(0));
  const tr::TrafficScene scene = dense_scene(n);
  tr::LaneLessOptions o = scale_options(5);
  o.threads = static_cast<int>(state.range(1));
  long updates = 0, steps = 0, overlaps = 0;
  double seconds = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const tr::LaneLessTrace trace = tr::simulate_lane_less(scene, {}, o);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    updates += trace.vehicle_updates;
    steps += trace.updates;
    overlaps += trace.overlaps.events;
  }
  state.counters["vehicles"] = n;
  state.counters["seconds_per_step"] = seconds / static_cast<double>(steps);
  state.counters["vehicle_updates_per_s"] = static_cast<double>(updates) / seconds;
  state.counters["overlap_events"] = static_cast<double>(overlaps) / state.iterations();
  state.counters["peak_rss_mb"] = peak_resident_bytes() / 1e6;
  state.counters["rss_per_vehicle_bytes"] = (peak_resident_bytes() - before) / n;
}
BENCHMARK(LaneLessGrowth)
    ->ArgNames({"vehicles", "threads"})
    ->ArgsProduct({{1'000, 10'000, 100'000, 1'000'000}, {1, 2}})
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

}  // namespace
