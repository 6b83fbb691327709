// The shipped lane-less traffic configs (experiments/traffic/) run through the
// `mast` program, and bad configs fail with the file, line, key, value and limit.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/support/run_mast.hpp"

namespace fs = std::filesystem;
using mast::testing::run_mast;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path config(const std::string& name) {
  return fs::path(MAST_SOURCE_DIR) / "experiments" / "traffic" / (name + ".toml");
}

class TrafficRun : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("mast_traffic_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) +
            "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  nlohmann::json run(const std::string& name) {
    const fs::path out = dir_ / name;
    const auto r = run_mast("run " + config(name).string() + " --out " + out.string());
    EXPECT_EQ(r.code, 0) << r.out;
    for (const char* f : {"trajectories.csv", "edges.csv", "switches.csv", "graphs.md", "positions.png",
                          "graphs.png", "trajectories.png"})
      EXPECT_TRUE(fs::exists(out / f)) << f;
    return nlohmann::json::parse(slurp(out / "summary.json"));
  }

  /// Writes the config with `from` replaced by `to` and validates it.
  mast::testing::MastRun validate_edited(const std::string& name, const std::string& from, const std::string& to) {
    std::string text = slurp(config(name));
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    std::ofstream(dir_ / "bad.toml") << text;
    return run_mast("validate " + (dir_ / "bad.toml").string());
  }

  fs::path dir_;
};

}  // namespace

TEST_F(TrafficRun, CongestedCaseKeepsItsLayersAndSettlesAsTheorems8To10Predict) {
  const auto s = run("congested_fixed_graph");
  const auto& o = s["outputs"];
  EXPECT_EQ(o["graph_switches"].get<int>(), 0);
  EXPECT_EQ(o["layers_y_start"].get<int>(), 3);
  // After 12 s (about 200 m) the speeds, layer spacings and lateral averages are close to the
  // limits of Theorems 8-10 (they converge exponentially; the unit tests run to the limit).
  EXPECT_LT(o["end_max_speed_error_mps"].get<double>(), 0.05);
  EXPECT_LT(o["end_max_layer_spacing_error_m"].get<double>(), 0.1);
  EXPECT_LT(o["end_max_lateral_average_error_m"].get<double>(), 0.01);
}

TEST_F(TrafficRun, SparseCaseSwitchesGraphsOvertakesAndIsCertified) {
  const auto s = run("sparse_overtaking");
  const auto& o = s["outputs"];
  EXPECT_GT(o["graph_switches"].get<int>(), 2);
  // Vehicle 3 starts behind the slow truck (vehicle 1) and ends ahead of it.
  std::ifstream in(dir_ / "sparse_overtaking" / "trajectories.csv");
  std::string line;
  std::getline(in, line);
  double first_gap = NAN, last_gap = NAN, y1 = 0, y3 = 0, t_prev = -1;
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::string cell;
    std::vector<double> v;
    while (std::getline(row, cell, ',')) v.push_back(std::stod(cell));
    if (v[0] != t_prev && t_prev >= 0) {
      if (std::isnan(first_gap)) first_gap = y3 - y1;
      last_gap = y3 - y1;
    }
    t_prev = v[0];
    if (v[1] == 1) y1 = v[3];
    if (v[1] == 3) y3 = v[3];
  }
  last_gap = y3 - y1;
  EXPECT_LT(first_gap, 0);
  EXPECT_GT(last_gap, 20);
  // Theorem 12 over the longitudinal modes visited: a certificate was computed.
  EXPECT_FALSE(o["certificate"].is_null());
  EXPECT_TRUE(o["measured_dwell_respects_certificate"].get<bool>());
}

TEST_F(TrafficRun, BadConfigsNameFileLineKeyValueAndLimit) {
  auto r = validate_edited("congested_fixed_graph", "aov_y_deg = 60.0", "aov_y_deg = 180.0");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("bad.toml:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("cones.aov_y_deg"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("180"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("(0, 180)"), std::string::npos) << r.out;
  r = validate_edited("congested_fixed_graph", "aov_x_deg = 120.0", "aov_x_deg = 200.0");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("cones.aov_x_deg"), std::string::npos) << r.out;
  r = validate_edited("sparse_overtaking", "width_m = 2.5", "width_m = -2.5");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("width_m"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("-2.5"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("> 0"), std::string::npos) << r.out;
  r = validate_edited("congested_fixed_graph", "x_m = 8.8", "x_m = 11.5");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("bad.toml:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("x_m"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("11.5"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("outside [0, 12] m"), std::string::npos) << r.out;
  r = validate_edited("congested_fixed_graph", "width_m = 12.0", "width_m = 0.0");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("road.width_m"), std::string::npos) << r.out;
}
