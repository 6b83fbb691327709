#pragma once
// `mast sweep SWEEP.toml --out DIR [--threads N] [--plot] [--figure-formats png,pdf,svg] [--no-progress]`: the
// points of a sweep in parallel threads; under `mpirun -n K` spread over K ranks as well.
#include <CLI/CLI.hpp>
#include <string>

#include "mast/experiments/runner/experiment.hpp"

namespace mast::experiments {

struct SweepArgs {
  std::string file, out;
  int threads = 1;
  bool plot = false, no_progress = false;
  std::string figure_formats = "png";
  bool json = false;  // the outcome as one JSON object on stdout
};

CLI::App* add_sweep_command(CLI::App& app, SweepArgs& args);
/// Exit code: 0 when every point succeeded, 1 when some failed (the table lists them).
int run_sweep_command(const SweepArgs& args, const ExperimentKinds& kinds);

}  // namespace mast::experiments
