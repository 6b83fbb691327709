#pragma once
// `mast fit traffic --data FILE --config FIT.toml [--format csv|fcdata|songdo] [--solver NAME] [--json]`:
// identifies the lane-less model's
// parameters from trajectories (docs/trajectory_schema.md; FILE is read in --format, default
// the config's [data] format) with the traffic_fit config FIT.toml (docs/traffic_identification.md), and
// prints the estimates with standard errors, the calibration and validation errors, and those
// of the constant-velocity and IDM baselines. Writes nothing.
//
// `mast fit traffic --all-vehicles --config BATCH.toml --out DIR [--data FILE] [--threads N]
// [--no-plot]`, also under `mpirun -n K`: every vehicle of the recording with the
// traffic_fit_batch config BATCH.toml (experiments/traffic_fit/batch_config.hpp), each vehicle's
// record committed on its own under DIR/vehicles/ so that a killed run restarts where it
// stopped; DIR gets vehicles.csv, skipped.csv, report.md, summary.json and the figures.
#include <CLI/CLI.hpp>
#include <string>

namespace mast::experiments {

struct FitTrafficArgs {
  std::string data, config, format, solver, out, figure_formats = "png";
  bool json = false, all_vehicles = false, no_plot = false, no_progress = false;
  int threads = 1;
};

CLI::App* add_fit_traffic_command(CLI::App& fit, FitTrafficArgs& args);
/// Exit code: 0 solved, 1 the solve failed (with --all-vehicles: no vehicle solved), 2 bad
/// input (config or data; file:line named), 3 the output folder cannot be written.
int run_fit_traffic_command(const FitTrafficArgs& args);

}  // namespace mast::experiments
