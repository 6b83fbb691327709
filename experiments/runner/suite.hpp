#pragma once
// The shipped experiment suite as one reproducible whole: every config under
// experiments/ run with its figures, every shipped sweep run, and an index report (index.md)
// that links every table and figure and shows each run's Markdown tables, where the thesis's
// numbers stand beside mast's.
#include <filesystem>
#include <string>
#include <vector>

#include "mast/experiments/runner/experiment.hpp"

namespace mast::experiments {

struct SuiteOptions {
  std::filesystem::path out = "results";
  int threads = 1;          // configs run at once
  bool plot = true;
  bool quiet = false;       // no "ok" line per config (failures still go to stderr)
  std::string figure_formats = "png";  // check_figure_formats' form
  std::vector<std::string> only;  // substrings of config paths; empty: all
};

struct SuiteOutcome {
  int configs = 0, failed = 0;
  std::filesystem::path index;
};

/// Runs the configs of `experiments` (experiments_dir() by default) into out/<folder>/<name>/
/// and writes out/index.md. A failed config is reported and does not stop the others.
SuiteOutcome run_suite(const ExperimentKinds& kinds, const std::filesystem::path& experiments,
                       const SuiteOptions& options);

/// Draws experiments/plot/sweep.py into a sweep's output folder (sweep.png, and the other
/// `formats` of draw_figures).
void draw_sweep_figure(const std::filesystem::path& sweep_out, const std::string& formats = "png");

}  // namespace mast::experiments
