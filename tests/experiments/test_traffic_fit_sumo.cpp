// The traffic_fit_sumo kind: SUMO's trajectories identified vehicle by vehicle. With SUMO on
// the machine (scripts/install-deps.sh installs it), SUMO's own IDM drivers on one lane are
// identified and mast's IDM calibration must come back near the accel, decel and tau SUMO was
// given: an independent simulator's IDM against mast's, through SUMO's FCD, the reader's frame
// and the batch. Without SUMO that test is skipped, and the run says why. The config's errors
// name the key, value and limit.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>

#include "mast/common/csv_table.hpp"
#include "tests/support/run_mast.hpp"
#include "tests/support/text_file.hpp"

namespace fs = std::filesystem;
using mast::testing::run_mast;
using mast::testing::slurp;
using nlohmann::json;

namespace {

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("mast_sumo_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

fs::path shipped(const std::string& file) { return fs::path(MAST_SOURCE_DIR) / "experiments" / "traffic_fit" / file; }

bool sumo_installed() {
  return std::system("command -v sumo >/dev/null 2>&1 && command -v netconvert >/dev/null 2>&1") == 0;
}

json summary_of(const fs::path& out) { return json::parse(slurp(out / "summary.json")); }

}  // namespace

TEST(TrafficFitSumo, SumosIdmDriversComeBackThroughMastsIdmCalibration) {
  if (!sumo_installed()) GTEST_SKIP() << "SUMO is not installed (apt-get install sumo)";
  const fs::path d = temp_dir("idm");
  // The shipped single-lane IDM scene, with a shorter inflow to keep the test quick.
  const auto r = run_mast("run " + shipped("sumo_idm_single_lane.toml").string() + " --out " + (d / "out").string() +
                          " --no-plot --set scene.inflow_end_s=60 --set scene.duration_s=180");
  ASSERT_EQ(r.code, 0) << r.out;
  const json s = summary_of(d / "out");
  const json& sumo = s["outputs"]["sumo"];
  const std::string version = sumo["version"].get<std::string>();  // "1.15.0" on Debian 12
  EXPECT_FALSE(version.empty());
  EXPECT_EQ(version.find_first_not_of("0123456789."), std::string::npos) << version;
  ASSERT_GT(sumo["inserted"].get<long>(), 15);
  EXPECT_EQ(sumo["inserted"], sumo["loaded"]);
  EXPECT_EQ(sumo["collisions"], 0);
  // Every vehicle SUMO inserted is read back from its FCD, and written in mast's schema.
  EXPECT_EQ(sumo["vehicles_read"], sumo["inserted"]);
  const auto trajectories = mast::common::CsvTable::parse(slurp(d / "out" / "sumo_trajectories.csv"), "sumo_trajectories.csv");
  std::set<double> ids;
  for (double id : trajectories.column("id")) ids.insert(id);
  EXPECT_EQ(ids.size(), sumo["vehicles_read"].get<std::size_t>());
  EXPECT_EQ(trajectories.rows(), sumo["samples_read"].get<std::size_t>());

  const json& all = s["outputs"]["by_class"]["all"]["columns"];
  ASSERT_GE(all["idm_T_s"]["n"].get<int>(), 10) << s["outputs"]["counts"].dump();
  const auto median = [&](const char* column) { return all[column]["median"].get<double>(); };
  // SUMO was given accel 2.6 m/s^2, decel 4.5 m/s^2, tau 1 s (config above).
  EXPECT_NEAR(median("idm_a_mps2"), 2.6, 0.15 * 2.6);
  EXPECT_NEAR(median("idm_b_mps2"), 4.5, 0.25 * 4.5);
  EXPECT_NEAR(median("idm_T_s"), 1.0, 0.2);
  // The same model on both sides: the fitted IDM follows SUMO's trajectories to centimetres.
  EXPECT_LT(median("cal_idm_y_rms_m"), 0.05);
  EXPECT_LT(median("cal_idm_y_rms_m"), median("cal_cv_y_rms_m") / 100);
  fs::remove_all(d);
}

TEST(TrafficFitSumo, SublaneSceneIsReadIntoTheRoadFrame) {
  if (!sumo_installed()) GTEST_SKIP() << "SUMO is not installed (apt-get install sumo)";
  const fs::path d = temp_dir("sublane");
  const auto r = run_mast("run " + shipped("sumo_sublane.toml").string() + " --out " + (d / "out").string() +
                          " --no-plot --set scene.inflow_end_s=30 --set scene.duration_s=120 --set batch.calibration_s=20 "
                          "--set batch.validation_s=10");
  ASSERT_EQ(r.code, 0) << r.out;
  const json s = summary_of(d / "out");
  EXPECT_EQ(s["outputs"]["sumo"]["vehicles_read"], s["outputs"]["sumo"]["inserted"]);
  // Footprints inside SUMO's road (two 4 m lanes, 0.5 m inside the frame's edges) up to 2 cm:
  // FCD positions are rounded to 1 cm, and a vehicle turning sideways pokes its corner out;
  // moving along +y; cars and motorcycles with their configured sizes.
  const auto t = mast::common::CsvTable::parse(slurp(d / "out" / "sumo_trajectories.csv"), "sumo_trajectories.csv");
  const auto& x = t.column("x");
  const auto& vy = t.column("vy");
  const auto& w = t.column("width");
  const auto& len = t.column("length");
  std::set<std::pair<double, double>> sizes;
  for (std::size_t i = 0; i < t.rows(); ++i) {
    EXPECT_GE(x[i] - w[i] / 2, 0.5 - 0.02) << "row " << i;
    EXPECT_LE(x[i] + w[i] / 2, 8.5 + 0.02) << "row " << i;
    EXPECT_GE(vy[i], 0.0) << "row " << i;
    sizes.insert({len[i], w[i]});
  }
  EXPECT_EQ(sizes, (std::set<std::pair<double, double>>{{2.0, 0.8}, {4.5, 1.8}}));
  const json& counts = s["outputs"]["counts"];
  EXPECT_GT(counts["solved"].get<int>(), 0) << counts.dump();
  fs::remove_all(d);
}

TEST(TrafficFitSumo, WithoutSumoTheRunIsSkippedWithTheReason) {
  const fs::path d = temp_dir("missing");
  const auto r = run_mast("run " + shipped("sumo_sublane.toml").string() + " --out " + (d / "out").string() +
                          " --set sumo.sumo=mast-no-such-sumo");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("skipped: SUMO is not installed: 'mast-no-such-sumo'"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("not found on PATH"), std::string::npos) << r.out;
  const json s = summary_of(d / "out");
  EXPECT_EQ(s["outputs"]["skipped"], true);
  EXPECT_FALSE(fs::exists(d / "out" / "vehicles.csv"));
  fs::remove_all(d);
}

TEST(TrafficFitSumo, ConfigErrorsNameTheKeyAndTheLimit) {
  const fs::path d = temp_dir("errors");
  struct Case {
    std::string set, message;
  };
  const std::vector<Case> cases = {
      {"scene.bottleneck_start_m=1400", "key 'scene.bottleneck_length_m' = 200.0 ends at 1600 m, which must be before the road's end (road_length_m = 1500 m)"},
      {"scene.inflow_end_s=300", "key 'scene.inflow_end_s' = 300 is after the run's end (duration_s = 220 s)"},
      {"scene.lateral_resolution_m=5", "key 'scene.lateral_resolution_m' = 5 is wider than a lane (lane_width_m = 4 m)"},
      {"sumo.car_follow_model=\\\"EIDM\\\"", "key 'sumo.car_follow_model'"},
      {"sumo.lane_change_model=\\\"LC2013\\\"", "key 'sumo.lane_change_model' = \"LC2013\" needs [scene] lateral_resolution_m = 0"},
      {"batch.vehicles=[1]", "key 'batch.vehicles' = [1] cannot name vehicles of a recording that is made when the run starts"},
  };
  for (const auto& c : cases) {
    const auto r = run_mast("run " + shipped("sumo_sublane.toml").string() + " --out " + (d / "out").string() +
                            " --set " + c.set);
    EXPECT_EQ(r.code, 2) << c.set << ": " << r.out;
    EXPECT_NE(r.out.find(c.message), std::string::npos) << c.set << ": " << r.out;
    EXPECT_NE(r.out.find("sumo_sublane.toml"), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(d / "out"));
  }
  fs::remove_all(d);
}
