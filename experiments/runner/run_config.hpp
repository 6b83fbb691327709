#pragma once
// From a config file to a committed output folder: load and validate, run, write CSVs, draw
// figures, write summary.json, and only then swap the folder into place.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "mast/experiments/runner/experiment.hpp"

namespace mast::experiments {

/// A loaded config; `kind` points into the ExperimentKinds it was loaded with.
struct LoadedConfig {
  std::filesystem::path file;
  std::string text;
  const ExperimentKind* kind = nullptr;
  std::string description;
  std::uint64_t seed = 0;
  std::unique_ptr<Experiment> experiment;
  nlohmann::json data_files = nlohmann::json::array();  // data_file_record of each data file read
};

/// Parses and validates everything (unknown keys included); throws InputError. `overrides`
/// replace keys first (`mast run --set`; key syntax and errors of override_toml), and the
/// loaded text, which the results keep, is the overridden one.
/// `kinds` are the kinds experiment.kind may name.
LoadedConfig load_config(const ExperimentKinds& kinds, const std::filesystem::path& file,
                         const std::vector<std::pair<std::string, nlohmann::json>>& overrides = {});
/// The same for config text that stands for `file` (a sweep point's generated config).
LoadedConfig load_config_text(const ExperimentKinds& kinds, const std::string& text,
                              const std::filesystem::path& file);

struct RunOptions {
  std::filesystem::path out;  // empty: results/<config stem>
  bool plot = true;
  bool quiet = false;
  std::string figure_formats = "png";  // check_figure_formats' form
};

struct RunOutcome {
  bool success = false;
  std::string status;
  std::filesystem::path out;
  nlohmann::json summary;  // what summary.json holds
};

/// Runs a loaded config. Throws std::runtime_error when writing fails (nothing is committed
/// then). When only the figures fail (no matplotlib on a cluster node, a broken plot script),
/// the results are committed all the same, with the error in summary.json's "figures_error" and
/// a warning on stderr. A failed experiment (success == false) commits its results, with the failure
/// recorded, to "<out>.failed", leaving any earlier results in <out> untouched.
RunOutcome run_config(LoadedConfig& config, const RunOptions& options);

/// Runs experiments/plot/<script> on a results folder with Debian's python (MAST_PYTHON
/// overrides /usr/bin/python3); throws std::runtime_error with the command when it fails.
/// `formats` (check_figure_formats' form) reaches the script as MAST_FIGURE_FORMATS: every
/// figure is drawn as PNG and, beside it, in each other format listed.
void draw_figures(const std::string& script, const std::filesystem::path& folder,
                  const std::string& formats = "png");

/// Checks a list of figure formats, comma-separated, each png, pdf or svg ("pdf,svg"), and
/// returns it with png first and no repeats ("png,pdf,svg"): PNG is always drawn, as the reports
/// embed it. Throws InputError naming the bad entry.
std::string check_figure_formats(const std::string& list);

/// The folder holding the shipped configs, data and plot scripts: the environment variable
/// MAST_EXPERIMENTS_DIR if set, else <datadir>/mast/experiments beside the mast library's
/// <libdir> (share/mast/experiments in an install prefix or in the build tree). Throws
/// std::runtime_error naming the folder when it is missing.
std::filesystem::path experiments_dir();

}  // namespace mast::experiments
