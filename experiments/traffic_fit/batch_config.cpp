#include "mast/experiments/traffic_fit/batch_config.hpp"

#include <algorithm>
#include <cmath>

#include "mast/experiments/config/config_error.hpp"

namespace mast::experiments::traffic_fit {

std::vector<fitting::VehicleWindow> BatchConfig::plan() const {
  std::vector<fitting::VehicleWindow> all = fitting::vehicle_windows(fit.data, windows);
  if (vehicles.empty()) return all;
  std::vector<fitting::VehicleWindow> chosen;
  for (const auto& w : all)
    if (std::find(vehicles.begin(), vehicles.end(), w.id) != vehicles.end()) chosen.push_back(w);
  return chosen;
}

std::string BatchConfig::class_name(int vehicle_class) const {
  const auto k = static_cast<std::size_t>(vehicle_class);
  if (vehicle_class >= 0 && k < class_names.size()) return class_names[k];
  return std::to_string(vehicle_class);
}

void BatchConfig::use_data(fitting::TrajectorySet data, const std::string& source) {
  fit.data = std::move(data);
  fit.source = source;
  if (!class_names_given) class_names = fit.data.class_names;
  y_range.clear();
  for (const auto& v : fit.data.vehicles) {
    const auto [lo, hi] = std::minmax_element(v.y.begin(), v.y.end());
    y_range.emplace_back(*lo, *hi);
  }
  inputs_json["data"]["file"] = source;
  inputs_json["data"]["vehicles"] = fit.data.vehicles.size();
  inputs_json["batch"]["class_names"] = class_names;
}

namespace {

BatchConfig read_batch_tables(const ConfigTable& root, TrafficFitConfig fit_config) {
  for (const char* windows : {"calibration", "validation"})
    if (root.has(windows))
      root.fail(windows, "is not used by the batch, which cuts a window from every vehicle ([batch] "
                         "calibration_s, validation_s, part): remove the [[" + std::string(windows) + "]] tables");
  const ConfigTable batch = root.table("batch");
  BatchConfig c;
  c.fit = std::move(fit_config);
  const ConfigTable fit = root.table("fit");
  if (fit.has("compare_solver") && !c.fit.compare_solver.empty())
    fit.fail("compare_solver", "is not used by the batch (one solver per vehicle): remove it or set it to \"\"");
  c.fit.compare_solver.clear();

  auto& w = c.windows;
  w.calibration_s = batch.number_or("calibration_s", 20.0, Range::positive());
  w.validation_s = batch.number_or("validation_s", 10.0, Range::non_negative());
  w.part = fitting::window_part(batch.choice_or("part", "start", {"start", "middle", "end"}));
  w.max_gap_s = batch.number_or("max_gap_s", 0.5, Range::positive());
  if (w.calibration_s < c.fit.cases.step)
    batch.fail("calibration_s", "is shorter than one step of [cases] step_s (" + std::to_string(c.fit.cases.step) + " s)");
  if (w.validation_s > 0 && w.validation_s < c.fit.cases.step)
    batch.fail("validation_s", "is shorter than one step of [cases] step_s (" + std::to_string(c.fit.cases.step) +
                                   " s): 0 for no validation window");
  c.min_leader_fraction = batch.number_or("min_leader_fraction", 0.9, Range::between(0, 1));
  if (batch.has("vehicles")) {
    const auto ids = batch.numbers("vehicles", Range::any(), 1);
    for (std::size_t i = 0; i < ids.size(); ++i) {
      if (ids[i] != std::floor(ids[i])) batch.fail_element("vehicles", {i}, "is not an integer vehicle id");
      const int id = static_cast<int>(ids[i]);
      const auto& vs = c.fit.data.vehicles;
      if (std::none_of(vs.begin(), vs.end(), [&](const auto& v) { return v.id == id; }))
        batch.fail_element("vehicles", {i}, "is not a vehicle of " + c.fit.source);
      c.vehicles.push_back(id);
    }
  }
  c.class_names_given = batch.has("class_names");
  c.class_names = c.class_names_given ? batch.strings("class_names", 1) : c.fit.data.class_names;
  c.holdout_fraction = batch.number_or("holdout_fraction", 0.3, Range{0.0, 1.0, true, false});
  c.holdout_seed = static_cast<std::uint64_t>(batch.integer_or("holdout_seed", 1, Range::non_negative()));
  c.holdout_by_class = batch.choice_or("holdout_population", "class", {"class", "all"}) == "class";
  c.threads = static_cast<int>(batch.integer_or("threads", 1, Range::between(1, 1024)));

  c.inputs_json = c.fit.inputs();
  c.inputs_json.erase("calibration");
  c.inputs_json.erase("validation");
  c.inputs_json["fit"].erase("compare_solver");
  c.inputs_json["batch"] = {{"calibration_s", w.calibration_s}, {"validation_s", w.validation_s},
                            {"part", fitting::to_string(w.part)}, {"max_gap_s", w.max_gap_s},
                            {"min_leader_fraction", c.min_leader_fraction}, {"vehicles", c.vehicles},
                            {"class_names", c.class_names}, {"holdout_fraction", c.holdout_fraction},
                            {"holdout_seed", c.holdout_seed},
                            {"holdout_population", c.holdout_by_class ? "class" : "all"}};
  c.use_data(std::move(c.fit.data), c.fit.source);
  return c;
}

}  // namespace

BatchConfig read_batch_config(const ConfigTable& root, const std::string& data_override,
                              const std::string& format_override) {
  return read_batch_tables(root, read_traffic_fit_config(root, data_override, format_override));
}

BatchConfig read_batch_config_without_data(const ConfigTable& root, const std::string& format) {
  if (const auto batch = root.optional_table("batch"); batch && batch->has("vehicles"))
    batch->fail("vehicles", "cannot name vehicles of a recording that is made when the run starts: remove it "
                            "(every vehicle is tried)");
  return read_batch_tables(root, read_traffic_fit_config(root, fitting::TrajectorySet{}, "", format));
}

}  // namespace mast::experiments::traffic_fit
