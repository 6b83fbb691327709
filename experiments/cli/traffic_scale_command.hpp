#pragma once
// `mast traffic-scale [--vehicles N] [--duration S] [--road-per-vehicle M] [--seed K]
// [--output-interval S] [--threads T] --out DIR`: the lane-less scale case
// (dynamics/traffic/scale_case.hpp) of any size on this machine's threads; under `mpirun -n K`
// the road is cut into K segments, one per rank (lane_less_segments.hpp), with the same
// trajectories. Rank 0 writes DIR/summary.json (the run's rate, overlaps, each rank's segment,
// halo and traffic) and DIR/trajectories.csv (every vehicle at t = 0, every output interval and
// the end).
#include <CLI/CLI.hpp>
#include <string>

namespace mast::experiments {

struct TrafficScaleArgs {
  int vehicles = 10'000;
  double duration = 60;           // s
  double road_per_vehicle = 2;    // m
  long seed = 1;
  double output_interval = 0;     // s, a multiple of 0.1; 0: the first and last states only
  int threads = 0;                // 0: one per core on one rank, 1 under mpirun
  std::string out;
  bool json = false, quiet = false;
};

CLI::App* add_traffic_scale_command(CLI::App& app, TrafficScaleArgs& args);
int run_traffic_scale_command(const TrafficScaleArgs& args);

}  // namespace mast::experiments
