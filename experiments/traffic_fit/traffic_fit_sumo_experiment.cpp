// SUMO side by side at the level of trajectories: SUMO's sublane model drives the scene of
// sumo_scene.hpp, its floating-car output is read with the FCD reader into the road frame, and
// every eligible vehicle is identified as the batch does it (the lane-less model, the IDM and
// constant velocity, on calibration and validation windows, with held-out vehicles). Without
// SUMO on the machine the run is skipped, with the reason as its status. Besides the batch's
// tables it writes SUMO's trajectories in mast's CSV schema (sumo_trajectories.csv, which
// `mast fit traffic` reads back) and the scene's files, so SUMO's run can be repeated by hand.
#include <stdlib.h>

#include <filesystem>
#include <sstream>

#include "mast/common/text.hpp"
#include "mast/experiments/config/config_error.hpp"
#include "mast/experiments/results/output_directory.hpp"
#include "mast/experiments/sweep/shared_work.hpp"
#include "mast/experiments/traffic_fit/batch_config.hpp"
#include "mast/experiments/traffic_fit/batch_summary.hpp"
#include "mast/experiments/traffic_fit/sumo_scene.hpp"
#include "mast/experiments/traffic_fit/traffic_fit_kinds.hpp"
#include "mast/experiments/traffic_fit/vehicle_fit.hpp"

namespace mast::experiments {
namespace {

namespace fs = std::filesystem;
namespace tf = traffic_fit;

// A private folder for SUMO's files, removed with its contents when the run ends, unless keep()
// was called (a failed run: its logs are what the error message names).
class ScratchFolder {
 public:
  ScratchFolder() {
    std::string pattern = (fs::temp_directory_path() / "mast-sumo-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("cannot make a folder like " + pattern);
    path_ = pattern;
  }
  ~ScratchFolder() {
    if (keep_) return;
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  void keep() { keep_ = true; }
  ScratchFolder(const ScratchFolder&) = delete;
  ScratchFolder& operator=(const ScratchFolder&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
  bool keep_ = false;
};

class TrafficFitSumoExperiment : public Experiment {
 public:
  TrafficFitSumoExperiment(tf::SumoScene scene, tf::BatchConfig batch)
      : scene_(std::move(scene)), batch_(std::move(batch)) {
    inputs_ = batch_.inputs_json;
    inputs_.erase("data");
    // The classes are SUMO's vType ids, numbered as they first appear in its output.
    if (!batch_.class_names_given) inputs_["batch"].erase("class_names");
    inputs_["scene"] = tf::to_json(scene_);
  }

  nlohmann::json inputs() const override { return inputs_; }

  ExperimentResult run() const override {
    ExperimentResult result;
    if (const std::string missing = tf::sumo_missing(scene_); !missing.empty()) {
      result.status = "skipped: " + missing;
      result.outputs = {{"skipped", true}, {"reason", missing}};
      result.texts = {{"report.md", "# SUMO's trajectories identified\n\nSkipped: " + missing + ".\n"}};
      return result;
    }
    ScratchFolder scratch;
    tf::SumoRun sumo;
    fitting::TrajectorySet set;
    try {
      sumo = tf::run_sumo(scene_, scratch.path());
      set = fitting::read_fcd(sumo.fcd, tf::fcd_options(scene_));
    } catch (const std::exception& e) {
      scratch.keep();
      throw std::runtime_error(std::string("SUMO's run or its floating-car output failed (its files are kept in ") +
                               scratch.path().string() + "): " + e.what());
    }
    set.source = "SUMO " + sumo.version + " FCD";
    tf::BatchConfig c = batch_;
    c.use_data(set, set.source);

    const auto plan = c.plan();
    std::vector<nlohmann::json> records(plan.size());
    run_on_threads(plan.size(), c.threads, [&](std::size_t k) {
      records[k] = nlohmann::json::parse(tf::fit_vehicle(c, plan[k]).dump());
    });
    tf::BatchReport r = tf::summarise_batch(c, plan, std::move(records), c.threads);

    std::size_t samples = 0;
    for (const auto& v : set.vehicles) samples += v.t.size();
    const nlohmann::json sumo_out = {{"version", sumo.version},
                                     {"loaded", sumo.loaded},
                                     {"inserted", sumo.inserted},
                                     {"collisions", sumo.collisions},
                                     {"emergency_stops", sumo.emergency_stops},
                                     {"teleports", sumo.teleports},
                                     {"vehicles_read", set.vehicles.size()},
                                     {"samples_read", samples},
                                     {"sumo_wall_s", sumo.sumo_s}};
    result.outputs = r.outputs;
    result.outputs["sumo"] = sumo_out;
    std::ostringstream head;
    head << "# SUMO's trajectories identified\n\n"
         << "SUMO " << sumo.version << " (" << scene_.car_follow_model << " car following, " << scene_.lane_change_model
         << " lane changes, sublanes of " << common::shortest(scene_.lateral_resolution) << " m) drove "
         << sumo.inserted << " of " << sumo.loaded << " vehicles on a " << common::shortest(scene_.road_length)
         << " m road of " << scene_.lanes << " x " << common::shortest(scene_.lane_width) << " m lanes";
    if (scene_.bottleneck_length > 0)
      head << " with " << common::shortest(scene_.bottleneck_length) << " m at "
           << common::shortest(scene_.bottleneck_speed) << " m/s from " << common::shortest(scene_.bottleneck_start)
           << " m";
    head << " for " << common::shortest(scene_.duration) << " s: " << sumo.collisions << " collisions, "
         << sumo.emergency_stops << " emergency stops, " << sumo.teleports << " teleports. Its floating-car output ("
         << set.vehicles.size() << " vehicles, " << samples << " samples) is in sumo_trajectories.csv; the "
         << "scene's files are sumo_*.\n\n";
    std::string report = r.report;
    if (const std::size_t nl = report.find('\n'); report.rfind("# ", 0) == 0 && nl != std::string::npos)
      report = "#" + report;  // the batch's title becomes a section of this report
    result.texts = {{"report.md", head.str() + report}};
    for (const auto& [name, text] : tf::sumo_scene_files(scene_)) result.texts.emplace_back("sumo_" + name, text);
    result.texts.emplace_back("sumo_road.net.xml", read_file(scratch.path() / "road.net.xml").value_or(""));
    result.tables = {{"vehicles.csv", r.vehicles}, {"skipped.csv", r.skipped},
                     {"sumo_trajectories.csv", fitting::to_table(set)}};
    result.success = r.success;
    result.status = r.status + "; SUMO: " + std::to_string(sumo.inserted) + " vehicles, " +
                    std::to_string(sumo.collisions) + " collisions";
    return result;
  }

 private:
  tf::SumoScene scene_;
  tf::BatchConfig batch_;
  nlohmann::json inputs_;
};

}  // namespace

ExperimentKind traffic_fit_sumo_kind() {
  return {"traffic_fit_sumo",
          "SUMO's sublane model on a configured scene, its trajectories identified vehicle by vehicle with the "
          "lane-less model, the IDM and constant velocity (skipped when SUMO is not installed)",
          [](const ConfigTable& root) {
            tf::SumoScene scene = tf::read_sumo_scene(root);
            tf::BatchConfig batch = tf::read_batch_config_without_data(root, "fcd");
            return std::make_unique<TrafficFitSumoExperiment>(std::move(scene), std::move(batch));
          },
          "traffic_fit_sumo.py"};
}

}  // namespace mast::experiments
