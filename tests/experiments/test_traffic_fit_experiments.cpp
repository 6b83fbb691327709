// The shipped identification configs (experiments/traffic_fit/) through the
// `mast` program: real data runs with reports and figures, `mast fit traffic --json`, bad data
// failing with file, line and column and leaving nothing behind, and the identifiability study.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include <set>

#include "mast/common/csv_table.hpp"
#include "mast/experiments/config/config_table.hpp"
#include "mast/experiments/traffic_fit/traffic_fit_config.hpp"
#include "mast/experiments/traffic_fit/traffic_fit_kinds.hpp"
#include "mast/solvers/least_squares/jacobian_check.hpp"
#include "tests/support/run_mast.hpp"
#include "tests/support/shipped_config_run.hpp"
#include "tests/support/text_file.hpp"

namespace fs = std::filesystem;
using mast::testing::run_mast;
using mast::testing::slurp;

namespace {

fs::path config(const std::string& name) { return mast::testing::shipped_config("traffic_fit", name); }

using TrafficFitRun = mast::testing::ShippedConfigRun;

TEST_F(TrafficFitRun, RealFollowerReportsModelAndBothBaselines) {
  const auto s = run(config("fcdata_follower"), {"predictions.csv", "rms_over_time.csv", "report.md",
                                                 "trajectories.png", "rms_over_time.png"});
  const auto& o = s["outputs"];
  EXPECT_EQ(o["status"], "solved");
  for (const char* p : {"k_y", "b_y", "g_y"}) {
    ASSERT_TRUE(o["estimate"].contains(p)) << p;
    EXPECT_TRUE(o["estimate"][p]["stderr"].is_number()) << p;
    EXPECT_EQ(o["estimate"][p]["flag"], "none") << p;
  }
  // k~ ends on its lower bound 0: flagged, with no standard error.
  EXPECT_EQ(o["estimate"]["k_tilde"]["value"], 0.0);
  EXPECT_EQ(o["estimate"]["k_tilde"]["flag"], "at_bound");
  EXPECT_TRUE(o["estimate"]["k_tilde"]["at_bound"].get<bool>());
  EXPECT_TRUE(o["estimate"]["k_tilde"]["stderr"].is_null());
  ASSERT_EQ(o["windows"].size(), 2u);
  const auto& cal = o["windows"][0];
  const auto& val = o["windows"][1];
  EXPECT_EQ(cal["role"], "calibration");
  EXPECT_EQ(val["role"], "validation");
  // The role is a text column of the tables, named as in summary.json.
  for (const char* file : {"predictions.csv", "rms_over_time.csv"}) {
    const auto t = mast::common::CsvTable::parse(slurp(dir_ / "out" / file), file, {"role"});
    const auto& roles = t.text_column("role");
    const std::set<std::string> seen(roles.begin(), roles.end());
    EXPECT_EQ(seen, (std::set<std::string>{"calibration", "validation"})) << file;
  }
  // Fitted on the calibration window, the model follows the leader far better than constant
  // velocity, and its gap error there is in the range published for car-following fits.
  EXPECT_LT(cal["model"]["y"]["rms_m"].get<double>(), 0.2 * cal["constant_velocity"]["y"]["rms_m"].get<double>());
  EXPECT_LT(cal["model"]["gap_relative"].get<double>(), 0.29);
  EXPECT_TRUE(cal["idm"]["gap_relative"].is_number());
  EXPECT_TRUE(val["idm"]["gap_relative"].is_number());
  // The derivative-free method reaches the same optimum with more evaluations.
  const auto& cmp = o["compare_solver"];
  EXPECT_NEAR(cmp["cost"].get<double>(), cmp["cost_main"].get<double>(), 1e-6 * cmp["cost_main"].get<double>());
  EXPECT_GT(cmp["evaluations"].get<int>(), o["evaluations"].get<int>());
}

TEST_F(TrafficFitRun, SongdoDroneDataCalibratesAndValidates) {
  const auto s = run(config("songdo_intersection"), {"predictions.csv", "report.md", "trajectories.png"});
  const auto& o = s["outputs"];
  EXPECT_EQ(o["status"], "solved");
  ASSERT_EQ(o["windows"].size(), 2u);
  for (const auto& w : o["windows"]) {
    EXPECT_EQ(w["modelled"].get<int>(), 5) << w["name"];
    EXPECT_GT(w["vehicles"].get<int>(), 5) << "other vehicles are replayed";
  }
  const auto& cal = o["windows"][0];
  EXPECT_LT(cal["model"]["y"]["rms_m"].get<double>(), cal["constant_velocity"]["y"]["rms_m"].get<double>());
  EXPECT_NE(slurp(dir_ / "out" / "report.md").find("constant-velocity"), std::string::npos);
}

TEST_F(TrafficFitRun, FitTrafficCommandPrintsEstimatesAndMetricsAsJson) {
  const fs::path data = fs::path(MAST_SOURCE_DIR) / "experiments" / "traffic_fit" / "data" / "veh24.FCdata";
  const auto r = run_mast("fit traffic --data " + data.string() + " --config " + config("fcdata_follower").string() +
                              " --json",
                          true);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["estimate"]["k_y"]["value"].is_number());
  EXPECT_TRUE(j["estimate"]["k_y"]["stderr"].is_number());
  EXPECT_EQ(j["inputs"]["data"]["file"], data.string());
  EXPECT_TRUE(j["windows"][0]["constant_velocity"]["y"]["rms_m"].is_number());
  EXPECT_TRUE(j["windows"][1]["idm"]["y_rms_m"].is_number());
}

// A CSV trajectory config around `csv`; runs it and expects exit 2 naming `where` and no output.
class BadData : public TrafficFitRun {
 protected:
  void expect_rejected(const std::string& csv, const std::string& where, const std::string& column) {
    std::ofstream(dir_ / "traj.csv") << csv;
    std::ofstream(dir_ / "fit.toml") << R"([experiment]
kind = "traffic_fit"
[data]
file = "traj.csv"
format = "csv"
road_width_m = 12.0
[[calibration]]
t0_s = 0.0
duration_s = 0.2
[fit]
parameters = ["k_y"]
)";
    const fs::path out = dir_ / "out";
    const auto r = run_mast("run " + (dir_ / "fit.toml").string() + " --out " + out.string());
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_NE(r.out.find("traj.csv:" + where + ":"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find(column), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(out)) << "nothing may be written on failure";
    const auto cli = run_mast("fit traffic --data " + (dir_ / "traj.csv").string() + " --config " +
                                  (dir_ / "fit.toml").string() + " --format csv",
                              true);
    EXPECT_EQ(cli.code, 2) << cli.err;
    EXPECT_TRUE(cli.out.empty()) << cli.out;
    EXPECT_NE(cli.err.find("traj.csv:" + where + ":"), std::string::npos) << cli.err;
    EXPECT_NE(cli.err.find(column), std::string::npos) << cli.err;
  }
};

TEST_F(BadData, VehicleWithOneSample) {
  expect_rejected("id,t,x,y\n1,0,5,0\n1,0.1,5,1\n1,0.2,5,2\n2,0,8,20\n", "5", "column 'id'");
}
TEST_F(BadData, TimeGoingBackwards) {
  expect_rejected("id,t,x,y\n1,0,5,0\n1,0.2,5,1\n1,0.1,5,2\n", "4", "column 't'");
}
TEST_F(BadData, MissingColumn) { expect_rejected("id,t,x\n1,0,5\n1,0.1,5\n", "1", "'y'"); }
TEST_F(BadData, NotANumber) {
  expect_rejected("id,t,x,y\n1,0,5,0\n1,0.1,nan,1\n1,0.2,5,2\n", "3", "column 'x'");
}

// Acceptance: the exact gradient agrees with finite differences on every shipped case, with
// every parameter free (v_y0 and the weight exponent included) and with fitted initial states.
TEST(TrafficFitDerivatives, ExactGradientMatchesFiniteDifferencesOnEveryShippedCase) {
  int checked = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(MAST_SOURCE_DIR) / "experiments" / "traffic_fit")) {
    if (entry.path().extension() != ".toml") continue;
    const auto root = mast::experiments::ConfigTable::load(entry.path());
    if (root.table("experiment").string("kind") != "traffic_fit") continue;
    auto c = mast::experiments::traffic_fit::read_traffic_fit_config(root, {});
    std::vector<mast::problems::IdentificationCase> cases;
    for (const auto& w : c.calibration) cases.push_back(w.c);
    for (const auto& w : c.validation) cases.push_back(w.c);
    for (bool initial_states : {false, true}) {
      auto setup = c.setup;
      setup.free.clear();
      for (int i = 0; i < mast::problems::kTrafficParameters; ++i)
        setup.free.push_back(static_cast<mast::problems::TrafficParameter>(i));
      setup.fixed.gains.m = 0.1;  // the coupled term, smooth at eps = 0.05 m/s
      setup.fixed.gains.k_tilde = 0.2;
      setup.fit_initial_state = initial_states;
      const auto p = mast::problems::lane_less_identification_problem(cases, setup);
      mast::solvers::DerivativeCheckOptions o;
      o.absolute_tolerance = 1e-6;
      const auto report = mast::solvers::check_jacobians(p.problem, p.problem.initial_point(), o);
      EXPECT_TRUE(report.ok()) << entry.path() << (initial_states ? " with initial states\n" : "\n") << report.to_string();
      ++checked;
    }
  }
  EXPECT_EQ(checked, 4);  // fcdata_follower and songdo_intersection, each twice
}

// Ceres (the default) and Ipopt (Gauss-Newton through the NLP interface) reach the same
// optimum on both shipped real-data fits: the lane-less estimates and the IDM baseline's.
TEST(TrafficFitSolvers, CeresAndIpoptAgreeOnTheShippedFits) {
  for (const char* name : {"fcdata_follower", "songdo_intersection"}) {
    const auto ceres = mast::experiments::run_traffic_fit(config(name), "", "", nullptr, "ceres");
    const auto ipopt = mast::experiments::run_traffic_fit(config(name), "", "", nullptr, "ipopt");
    SCOPED_TRACE(name);
    ASSERT_TRUE(ceres.success && ipopt.success);
    const auto &a = ceres.outputs, &b = ipopt.outputs;
    EXPECT_EQ(a["status"], "solved");
    EXPECT_EQ(b["status"], "solved");
    for (auto it = a["estimate"].begin(); it != a["estimate"].end(); ++it) {
      const double x = it.value()["value"].get<double>(), y = b["estimate"][it.key()]["value"].get<double>();
      EXPECT_NEAR(x, y, 1e-4 * std::max(1.0, std::abs(x))) << it.key();
      EXPECT_EQ(it.value()["flag"], b["estimate"][it.key()]["flag"]) << it.key();
    }
    EXPECT_NEAR(a["compare_solver"]["cost_main"].get<double>(), b["compare_solver"]["cost_main"].get<double>(),
                1e-7 * a["compare_solver"]["cost_main"].get<double>());
    for (const char* p : {"v0_mps", "T_s", "s0_m", "a_mps2", "b_mps2"}) {
      const double x = a["idm"]["values"][p].get<double>(), y = b["idm"]["values"][p].get<double>();
      EXPECT_NEAR(x, y, 1e-3 * std::max(1.0, std::abs(x))) << "IDM " << p;
    }
  }
}

TEST_F(TrafficFitRun, IdentifiabilityCoversTheTruthAndIsUnbiased) {
  // 50 seeds (the acceptance's count) by default; the sanitizer leg runs fewer.
  const char* env = std::getenv("MAST_TRAFFIC_FIT_SEEDS");
  const int seeds = env ? std::atoi(env) : 50;
  std::string text = slurp(config("identifiability"));
  const std::string key = "seeds = 50";
  ASSERT_NE(text.find(key), std::string::npos);
  text.replace(text.find(key), key.size(), "seeds = " + std::to_string(seeds));
  std::ofstream(dir_ / "ident.toml") << text;
  const auto s = run(dir_ / "ident.toml", {"estimates.csv", "report.md", "estimates.png"});
  const auto& o = s["outputs"];
  EXPECT_EQ(o["solved"].get<int>(), seeds);
  EXPECT_EQ(o["parameters"].size(), 5u);
  // One row per seed and parameter, the parameter and the fit's status as text.
  const auto t = mast::common::CsvTable::parse(slurp(dir_ / "out" / "estimates.csv"), "estimates.csv",
                                               {"parameter", "interval", "status"});
  ASSERT_EQ(t.rows(), static_cast<std::size_t>(5 * seeds));
  std::set<std::string> names;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    names.insert(t.text_column("parameter")[r]);
    EXPECT_EQ(t.text_column("status")[r], "ok");
  }
  std::set<std::string> want;
  for (auto it = o["parameters"].begin(); it != o["parameters"].end(); ++it) want.insert(it.key());
  EXPECT_EQ(names, want);
  if (seeds < 50) return;  // the sanitizer leg checks memory and behaviour, not statistics
  EXPECT_GE(o["coverage_2sigma"].get<double>(), 0.9);
  EXPECT_TRUE(o["bias_below_one_stderr"].get<bool>());
  // Every parameter's interval covers the truth in at least 90 % of the seeds: Gauss-Newton for
  // the longitudinal gains, profile likelihood for the lateral ones (whose Gauss-Newton
  // intervals cover 74-78 %).
  for (auto it = o["parameters"].begin(); it != o["parameters"].end(); ++it)
    EXPECT_GE(it.value()["coverage_2sigma"].get<double>(), 0.9) << it.key();
  EXPECT_EQ(o["parameters"]["k_x"]["interval"], "profile");
  EXPECT_EQ(o["parameters"]["k_y"]["interval"], "gauss_newton");
  EXPECT_TRUE(o["profile_failures"].empty());
}

}  // namespace
