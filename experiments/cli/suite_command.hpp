#pragma once
// `mast list` (the shipped configs) and `mast suite [--out DIR] [--threads N] [--only S ...]
// [--no-plot]` (all of them run, with the index report index.md).
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "mast/experiments/runner/experiment.hpp"

namespace mast::experiments {

struct ListArgs {
  bool json = false;
};

CLI::App* add_list_command(CLI::App& app, ListArgs& args);
int run_list_command(const ListArgs& args, const ExperimentKinds& kinds);

struct SuiteArgs {
  std::string out = "results";
  int threads = 1;
  std::vector<std::string> only;
  bool no_plot = false;
  std::string figure_formats = "png";
  bool json = false, quiet = false;
};

CLI::App* add_suite_command(CLI::App& app, SuiteArgs& args);
/// Exit code: 0 every config succeeded, 1 some failed (the report lists them).
int run_suite_command(const SuiteArgs& args, const ExperimentKinds& kinds);

}  // namespace mast::experiments
