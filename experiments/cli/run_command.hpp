#pragma once
// `mast run CONFIG [--out DIR] [--no-plot] [--set KEY=VALUE ...]` and `mast validate CONFIG`:
// one experiment config run into a committed results folder, or only checked.
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "mast/experiments/runner/experiment.hpp"

namespace mast::experiments {

inline constexpr const char* kFigureFormatsHelp =
    "Figure formats: png (default; always drawn), and pdf and/or svg beside it, e.g. png,pdf,svg";

struct RunArgs {
  std::string config, out;
  bool no_plot = false;
  std::vector<std::string> overrides;  // KEY=VALUE
  std::string figure_formats = "png";  // png, and pdf and/or svg beside it
  bool json = false, quiet = false;
};

CLI::App* add_run_command(CLI::App& app, RunArgs& args);
/// Exit code: 0 the run succeeded, 1 it failed (its results are kept in <out>.failed).
int run_run_command(const RunArgs& args, const ExperimentKinds& kinds);

struct ValidateArgs {
  std::string config;
  bool json = false;
};

CLI::App* add_validate_command(CLI::App& app, ValidateArgs& args);
int run_validate_command(const ValidateArgs& args, const ExperimentKinds& kinds);

}  // namespace mast::experiments
