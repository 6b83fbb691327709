// `mast fit ktheta`: a simulated motion-capture log of a known gain comes back within 2 %, with
// the documented JSON keys; malformed logs exit 2 with the file and line.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include "mast/fitting/k_theta/simulated_flight_log.hpp"
#include "tests/support/run_mast.hpp"

namespace fs = std::filesystem;

namespace {

using mast::testing::run_mast;

fs::path write(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("mast_fit_" + name + "_" + std::to_string(::getpid()) + ".csv");
  std::ofstream(p) << text;
  return p;
}

}  // namespace

TEST(FitCli, KThetaFromASimulatedLog) {
  mast::fitting::SimulatedLogSpec spec;
  spec.source = mast::fitting::LogSource::lagged_double_integrator;
  spec.true_k_theta = 7.88;
  spec.duration_s = 20;
  const auto log = mast::fitting::simulate_flight_log(spec);
  std::string csv = "t,x,y,pitch_cmd,roll_cmd,battery\n";
  char line[256];
  for (std::size_t i = 0; i < log.x.t.size(); ++i) {
    std::snprintf(line, sizeof line, "%.6f,%.9f,%.9f,%.9f,%.9f,3.9\n", log.x.t[i], log.x.position[i],
                  log.y.position[i], log.x.command[i], log.y.command[i]);
    csv += line;
  }
  const fs::path file = write("good", csv);
  const auto r = run_mast("fit ktheta --log " + file.string() + " --axis x --json", true);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"k_theta", "stderr", "rmse", "lag_s", "status"}) EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_NEAR(j["k_theta"].get<double>(), 7.88, 0.02 * 7.88);
  EXPECT_GT(j["stderr"].get<double>(), 0);
  EXPECT_NEAR(j["rmse"].get<double>(), 1e-3, 2e-4);  // the 1 mm motion-capture noise
  const auto both = run_mast("fit ktheta --log " + file.string(), true);
  ASSERT_EQ(both.code, 0) << both.err;
  EXPECT_NE(both.out.find("axis x: k_theta = "), std::string::npos) << both.out;
  EXPECT_NE(both.out.find("axis y: k_theta = "), std::string::npos) << both.out;
  fs::remove(file);
}

TEST(FitCli, MalformedLogsNameTheLine) {
  struct Case {
    std::string text, expect;
  };
  const std::vector<Case> cases = {
      {"t,x,y,pitch_cmd\n0,0,0,0\n", "roll_cmd"},                                    // missing column
      {"t,x,y,pitch_cmd,roll_cmd\n0,0,0,0,0\n0.1,0,0,0,0\n0.05,0,0,0,0\n0.2,0,0,0,0\n", ":4:"},  // time goes back
      {"t,x,y,pitch_cmd,roll_cmd\n0,0,0,0,0\n0.1,nan,0,0,0\n0.2,0,0,0,0\n", ":3:"},   // NaN
  };
  for (const auto& c : cases) {
    const fs::path file = write("bad", c.text);
    const auto r = run_mast("fit ktheta --log " + file.string(), true);
    EXPECT_EQ(r.code, 2) << c.text << r.err;
    EXPECT_NE(r.err.find(file.filename().string()), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << r.err;
    fs::remove(file);
  }
}
