#pragma once
// What the batch identification reports, from the per-vehicle records of fit_vehicle in plan
// order (so from any number of threads, ranks and restarts alike):
//   vehicles.csv  one row per fitted vehicle (ascending id): class and set (text), windows,
//                 the estimates with standard errors and flags, the IDM's, the errors of the
//                 model, IDM and constant velocity on the calibration ("cal_") and validation
//                 ("val_") windows, and for held-out vehicles the errors of the population's
//                 parameters ("pop_")
//   skipped.csv   id, class, reason of every vehicle that was not fitted
//   outputs       counts, the skipped list with reasons, medians and quantiles of every
//                 parameter and error per class (and "all"), and the held-out comparison:
//                 the population (medians over the fitting set's solved fits) predicting the
//                 validation set's vehicles, against those vehicles' own fits
//   report.md     the same as Markdown tables
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "mast/common/csv_table.hpp"
#include "mast/experiments/traffic_fit/batch_config.hpp"

namespace mast::experiments::traffic_fit {

struct BatchReport {
  common::CsvTable vehicles, skipped;
  nlohmann::json outputs;
  std::string report;  // Markdown
  bool success = false;  // at least one vehicle solved
  std::string status;
};

/// `records` are fit_vehicle's, one per entry of `plan`, in its order; the population's
/// predictions of the validation set's vehicles run on `threads` threads.
BatchReport summarise_batch(const BatchConfig& c, const std::vector<fitting::VehicleWindow>& plan,
                            std::vector<nlohmann::json> records, int threads);

}  // namespace mast::experiments::traffic_fit
