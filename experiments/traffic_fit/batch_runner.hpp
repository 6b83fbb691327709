#pragma once
// The batch identification as a restartable, distributed run (`mast fit traffic
// --all-vehicles`): the vehicles of the plan are shared over MPI ranks and threads as a
// sweep's points are (sweep/shared_work.hpp), each vehicle's record is committed on its own
// with write-then-rename (<out>/vehicles/v000042.json), and a restarted run skips the vehicles
// already committed. Rank 0 then gathers the records in plan (ascending id) order and writes
// vehicles.csv, skipped.csv, report.md, the figures and summary.json, so the outputs do not
// depend on threads, ranks or restarts.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "mast/experiments/sweep/sweep_runner.hpp"
#include "mast/experiments/traffic_fit/batch_config.hpp"

namespace mast::experiments::traffic_fit {

struct BatchRunOptions {
  std::filesystem::path out;
  int threads = 1;
  bool plot = true;                    // draw the distributions (experiments/plot/traffic_fit_batch.py)
  std::string figure_formats = "png";  // check_figure_formats' form
  bool progress = true;                // on a terminal only
  std::string config_text;             // kept as <out>/batch.toml; a restart must bring the same
  nlohmann::json summary_head = nlohmann::json::object();  // keys summary.json starts with
                                                           // (schema_version, provenance, inputs)
};

struct BatchOutcome {
  long vehicles = 0, ran = 0, done_before = 0;  // this rank's ran and done_before
  long solved = 0, failed = 0, skipped = 0;     // over every vehicle (rank 0)
  bool success = false;
  std::string status;
  std::filesystem::path table;
};

/// Throws InputError when <out> holds the records of another config, IoError when it cannot be
/// written.
BatchOutcome run_batch(const BatchConfig& config, const BatchRunOptions& options, SweepCommunicator& comm);

/// "v000042" (and "v-000042" for a negative id): the name of a vehicle's committed record.
std::string vehicle_record_name(int id);

}  // namespace mast::experiments::traffic_fit
