#pragma once
// `mast fit ktheta --log FILE.csv [--axis x|y] [--json] [--solver NAME]`: identifies k_theta
// (m/s^2 per rad) from a flight log (docs/flight_log_schema.md) with the NLP of
// problems/quadrotor/k_theta_identification.hpp and prints the estimate, its standard error and
// the residual RMS, per axis (x from pitch_cmd, y from roll_cmd).
#include <CLI/CLI.hpp>
#include <string>

namespace mast::experiments {

struct FitArgs {
  std::string log;
  std::string axis;  // "x", "y" or empty for both
  std::string solver = "ceres";
  bool json = false;
};

CLI::App* add_fit_command(CLI::App& app, FitArgs& args);
/// The `fit` subcommand added by add_fit_command, for its other subcommands.
CLI::App* fit_parent(CLI::App& app);
/// Exit code: 0 every fit solved, 1 a solve failed, 2 bad input (the message names file:line).
int run_fit_command(const FitArgs& args);

}  // namespace mast::experiments
