#pragma once
// `mast fit traffic --data FILE --config FIT.toml [--format csv|fcdata|songdo] [--solver NAME] [--json]`:
// identifies the lane-less model's
// parameters from trajectories (docs/trajectory_schema.md; FILE is read in --format, default
// the config's [data] format) with the traffic_fit config FIT.toml (docs/traffic_identification.md), and
// prints the estimates with standard errors, the calibration and validation errors, and those
// of the constant-velocity and IDM baselines. Writes nothing.
#include <CLI/CLI.hpp>
#include <string>

namespace mast::experiments {

struct FitTrafficArgs {
  std::string data, config, format, solver;
  bool json = false;
};

CLI::App* add_fit_traffic_command(CLI::App& fit, FitTrafficArgs& args);
/// Exit code: 0 solved, 1 the solve failed, 2 bad input (config or data; file:line named).
int run_fit_traffic_command(const FitTrafficArgs& args);

}  // namespace mast::experiments
