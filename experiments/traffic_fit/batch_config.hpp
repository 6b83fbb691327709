#pragma once
// Config of the traffic_fit_batch kind (and of `mast fit traffic --all-vehicles`): the
// [data], [cases], [fit] and [start] tables of traffic_fit (traffic_fit_config.hpp; no
// [[calibration]] or [[validation]] windows, no compare_solver), and
//   [batch]  calibration_s (default 20), validation_s (default 10: the window after it,
//            0 for none), part = "start" | "middle" | "end" (where in each vehicle's span the
//            windows go, default "start"), max_gap_s (largest time between samples inside the
//            windows, default 0.5), min_leader_fraction (share of the calibration window's
//            steps with a vehicle ahead in the observed graph, default 0.9; 0 also fits
//            vehicles on a free road), vehicles = [data ids] (omit: every vehicle),
//            class_names = [names of the data's integer classes 0, 1, ...] (omit: the data's
//            own names, else the integers), holdout_fraction (share of the vehicles set aside
//            for validation, in [0, 1), default 0.3), holdout_seed (default 1),
//            holdout_population = "class" (each held-out vehicle predicted by the medians of
//            its class's fitting set, the pooled ones when the class has none; default) or
//            "all" (pooled), threads
//            (vehicles fitted at once by the kind, default 1; the command line's --threads
//            replaces it).
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "mast/experiments/config/config_table.hpp"
#include "mast/experiments/traffic_fit/traffic_fit_config.hpp"
#include "mast/fitting/traffic/vehicle_windows.hpp"

namespace mast::experiments::traffic_fit {

struct BatchConfig {
  TrafficFitConfig fit;  // data, case options, free parameters, solver, seed
  fitting::VehicleWindowOptions windows;
  double min_leader_fraction = 0.9;
  std::vector<int> vehicles;             // empty: every vehicle
  std::vector<std::string> class_names;  // by integer class
  bool class_names_given = false;        // by [batch] class_names, else the data's
  double holdout_fraction = 0.3;
  std::uint64_t holdout_seed = 1;
  bool holdout_by_class = true;  // held-out vehicles predicted by their class's population
  int threads = 1;
  nlohmann::json inputs_json;
  std::vector<std::pair<double, double>> y_range;  // m, lowest and highest y of every vehicle of
                                                   // fit.data: the neighbour search's first sieve

  /// The vehicles to try, in ascending id, with their windows or the reason they are skipped.
  std::vector<fitting::VehicleWindow> plan() const;
  /// Puts `data` (read from `source`) in place of the recording: the neighbour sieve, the class
  /// names when [batch] gave none, and the inputs follow it.
  void use_data(fitting::TrajectorySet data, const std::string& source);
  /// The text name of an integer class.
  std::string class_name(int vehicle_class) const;
};

/// Reads the tables above (the overrides as in read_traffic_fit_config). Throws InputError
/// naming the file, key, value and limit; a vehicle id of [batch] vehicles that is not in the
/// data is an error.
BatchConfig read_batch_config(const ConfigTable& root, const std::string& data_override = {},
                              const std::string& format_override = {});
/// The same for a kind that makes its recording when it runs (traffic_fit_sumo): no [data]
/// table, no [batch] vehicles; use_data brings the recording, read in `format`.
BatchConfig read_batch_config_without_data(const ConfigTable& root, const std::string& format);

}  // namespace mast::experiments::traffic_fit
