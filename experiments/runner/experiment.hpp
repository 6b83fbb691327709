#pragma once
// An experiment kind turns a validated config into a run whose outputs are data: numbers for
// summary.json and CSV tables. Nothing here draws; figures come from the plotting step that
// reads the CSVs.
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "mast/experiments/config/config_table.hpp"
#include "mast/common/csv_table.hpp"

namespace mast::experiments {

struct NamedTable {
  std::string file;  // e.g. "trajectories.csv"
  common::CsvTable table;
};

struct ExperimentResult {
  nlohmann::json outputs = nlohmann::json::object();  // keys carry their unit: "time_s"
  std::vector<NamedTable> tables;
  std::vector<std::pair<std::string, std::string>> texts;  // (file, content), e.g. Markdown tables
  bool success = true;
  std::string status = "ok";  // a solver status or the reason the run failed
};

class Experiment {
 public:
  virtual ~Experiment() = default;
  /// The validated parameters, with units in the key names, as they will appear in summary.json.
  virtual nlohmann::json inputs() const = 0;
  virtual ExperimentResult run() const = 0;
};

struct ExperimentKind {
  std::string name;         // the value of experiment.kind
  std::string description;  // one line
  /// Reads the kind's own tables from the config root (never [experiment]); throws InputError.
  std::function<std::unique_ptr<Experiment>(const ConfigTable& root)> parse;
  std::string plot_script;  // file under experiments/plot/, empty when the kind draws nothing
};

/// The kinds a config's experiment.kind may name. The harness takes them as an argument and
/// never lists them itself: the front door (experiments/registry/, used by the command line and
/// the Python module) passes the shipped ones, and a library user may pass their own besides.
using ExperimentKinds = std::vector<ExperimentKind>;

}  // namespace mast::experiments
