// The shipped quadrotor configs run through `mast run` and say what the docs claim.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include "tests/support/run_mast.hpp"

namespace fs = std::filesystem;

namespace {

// `overrides`: --set arguments, e.g. fewer logs where a sanitizer makes each flight slow.
nlohmann::json run_config(const std::string& name, fs::path& out, const std::string& overrides = "") {
  out = fs::temp_directory_path() / ("mast_quad_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const auto r = mast::testing::run_mast("run " + std::string(MAST_SOURCE_DIR) + "/experiments/quadrotor/" +
                                         name + ".toml --no-plot --out " + out.string() + overrides);
  EXPECT_EQ(r.code, 0) << r.out;
  std::ifstream in(out / "summary.json");
  return nlohmann::json::parse(in);
}

}  // namespace

TEST(QuadrotorExperiments, ApproximationStudyFindsWhereItBreaks) {
  fs::path out;
  const auto s = run_config("double_integrator_approximation", out);
  const auto& o = s["outputs"];
  EXPECT_DOUBLE_EQ(o["effective_gain_mps2_per_rad"].get<double>(), 9.81);
  // Small angles agree within the 5 % threshold; the largest limits do not.
  ASSERT_FALSE(o["first_angle_limit_that_breaks_deg"]["time_optimal"].is_null());
  EXPECT_GT(o["first_angle_limit_that_breaks_deg"]["time_optimal"].get<double>(), 2.0);
  EXPECT_TRUE(fs::exists(out / "approximation.csv"));
  EXPECT_TRUE(fs::exists(out / "approximation_summary.csv"));
  fs::remove_all(out);
}

TEST(QuadrotorExperiments, IdentificationSolvesEveryFitAndWritesALog) {
  fs::path out;
  // MAST_K_THETA_LOG_SEEDS: how many of the config's logs to fly (default: all 50).
  const char* seeds = std::getenv("MAST_K_THETA_LOG_SEEDS");
  const auto s = run_config("k_theta_from_motion_capture", out, seeds ? std::string(" --set log.seeds=") + seeds : "");
  const auto& o = s["outputs"];
  EXPECT_EQ(o["solved"].get<int>(), o["fits"].get<int>());
  EXPECT_LT(o["worst_relative_error"].get<double>(), 0.05);
  EXPECT_TRUE(fs::exists(out / "flight_log_seed1.csv"));
  // The written log is in the schema `mast fit ktheta` reads.
  const auto fit = mast::testing::run_mast("fit ktheta --axis x --log " + (out / "flight_log_seed1.csv").string());
  EXPECT_EQ(fit.code, 0) << fit.out;
  fs::remove_all(out);
}

TEST(QuadrotorExperiments, TuningReachesOneSwitchAndAgreesWithTheNlp) {
  fs::path out;
  const auto s = run_config("k_theta_tuning", out);
  const auto& o = s["outputs"];
  EXPECT_TRUE(o["tuning_agrees_with_nlp"].get<bool>());
  for (const auto& t : o["tunings"]) EXPECT_TRUE(t["all_starts_one_switch"].get<bool>()) << t.dump();
  fs::remove_all(out);
}
