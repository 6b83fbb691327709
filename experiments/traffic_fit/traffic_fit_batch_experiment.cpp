// The batch identification as an experiment kind (for `mast run` and the suite): every
// eligible vehicle of the recording fitted on [batch] threads in this process, the tables and
// the report of batch_summary.hpp. The restartable, distributed form with a record per vehicle
// is `mast fit traffic --all-vehicles` (batch_runner.hpp); both give the same tables.
#include "mast/experiments/sweep/shared_work.hpp"
#include "mast/experiments/traffic_fit/batch_config.hpp"
#include "mast/experiments/traffic_fit/batch_summary.hpp"
#include "mast/experiments/traffic_fit/traffic_fit_kinds.hpp"
#include "mast/experiments/traffic_fit/vehicle_fit.hpp"

namespace mast::experiments {
namespace {

namespace tf = traffic_fit;

class TrafficFitBatchExperiment : public Experiment {
 public:
  explicit TrafficFitBatchExperiment(tf::BatchConfig c) : c_(std::move(c)) {}

  nlohmann::json inputs() const override { return c_.inputs_json; }

  ExperimentResult run() const override {
    const auto plan = c_.plan();
    std::vector<nlohmann::json> records(plan.size());
    run_on_threads(plan.size(), c_.threads, [&](std::size_t k) {
      // Through text, as the restartable run reads its committed records.
      records[k] = nlohmann::json::parse(tf::fit_vehicle(c_, plan[k]).dump());
    });
    tf::BatchReport r = tf::summarise_batch(c_, plan, std::move(records), c_.threads);
    ExperimentResult result;
    result.outputs = r.outputs;
    result.tables = {{"vehicles.csv", r.vehicles}, {"skipped.csv", r.skipped}};
    result.texts = {{"report.md", r.report}};
    result.success = r.success;
    result.status = r.status;
    return result;
  }

 private:
  tf::BatchConfig c_;
};

}  // namespace

ExperimentKind traffic_fit_batch_kind() {
  return {"traffic_fit_batch",
          "Thesis 8.4 over a whole recording: the lane-less model, IDM and constant velocity fitted on every "
          "eligible vehicle, distributions by class, held-out validation vehicles",
          [](const ConfigTable& root) { return std::make_unique<TrafficFitBatchExperiment>(tf::read_batch_config(root)); },
          "traffic_fit_batch.py"};
}

}  // namespace mast::experiments
