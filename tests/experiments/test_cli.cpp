// The `mast` command line, run as a user would: exit codes, messages, and what a run leaves.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <spawn.h>
#include <sstream>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

#include "tests/support/run_mast.hpp"

extern char** environ;
namespace fs = std::filesystem;

namespace {

using mast::testing::run_mast;


fs::path temp_dir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("mast_cli_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

const std::string kGridConfig = std::string(MAST_SOURCE_DIR) + "/experiments/time_optimal/tuning_grid.toml";

}  // namespace

TEST(Cli, MintimeJsonForDrakesDoubleIntegrator) {
  for (const std::string method : {"closed-form", "collocation"}) {
    const auto r = run_mast("mintime --from -1,0 --to 0,0 --umax 1 --json --method " + method);
    ASSERT_EQ(r.code, 0) << r.out;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_NEAR(j["duration"].get<double>(), 2.0, 1e-6) << method;
    EXPECT_NEAR(j["switch_time"].get<double>(), 1.0, 1e-6) << method;
    EXPECT_EQ(j["u_first"].get<int>(), 1);
    EXPECT_EQ(j["method"].get<std::string>(), method);
  }
}

TEST(Cli, BadArgumentsExitTwoNamingFlagAndValue) {
  for (const std::string v : {"0", "-1"}) {
    const auto r = run_mast("mintime --from -1,0 --to 0,0 --umax " + v);
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_NE(r.out.find("--umax " + v), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("> 0"), std::string::npos) << r.out;
  }
  auto r = run_mast("mintime --from 1,x --to 0,0 --umax 1");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("--from 1,x"), std::string::npos) << r.out;
  r = run_mast("mintime --from 1,0 --to 0,0 --umax 1 --method magic");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_EQ(run_mast("frobnicate").code, 2);
}

TEST(Cli, VersionAndList) {
  auto r = run_mast("--version");
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.out.rfind("mast ", 0), 0u) << r.out;
  r = run_mast("list");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("experiments/time_optimal/tuning_grid.toml"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("[invalid]"), std::string::npos) << r.out;  // every shipped config loads
}

TEST(Cli, ConfigWithUnknownKeyExitsTwoNamingLineAndColumn) {
  const fs::path d = temp_dir("unknown");
  std::string text = slurp(kGridConfig);
  const auto at = text.find("[grid]\n") + 7;
  text.insert(at, "  colour = \"red\"\n");
  const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
  std::ofstream(d / "bad.toml") << text;
  const std::string where = "bad.toml:" + std::to_string(line) + ":3: unknown key 'grid.colour'";
  auto r = run_mast("validate " + (d / "bad.toml").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find(where), std::string::npos) << r.out;
  r = run_mast("run " + (d / "bad.toml").string() + " --out " + (d / "out").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find(where), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(d / "out"));  // nothing is written for a bad config

  std::ofstream(d / "table.toml") << slurp(kGridConfig) << "\n[extra]\nx = 1\n";
  r = run_mast("validate " + (d / "table.toml").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("unknown table [extra]"), std::string::npos) << r.out;

  std::string typo = slurp(kGridConfig);
  typo.replace(typo.find("spacing_m"), 9, "spacing_mm");
  std::ofstream(d / "typo.toml") << typo;
  r = run_mast("validate " + (d / "typo.toml").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("missing required key 'grid.spacing_m'"), std::string::npos) << r.out;
  fs::remove_all(d);
}

TEST(Cli, RunWritesSummaryTablesAndFigures) {
  const fs::path d = temp_dir("run");
  const auto r = run_mast("run " + kGridConfig + " --out " + (d / "grid").string());
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* f : {"summary.json", "grid.csv", "trajectories.csv", "switching_curve.csv",
                        "grid.md", "trajectories.png", "phase_portrait.png", "tuning_grid.toml"}) {
    EXPECT_TRUE(fs::exists(d / "grid" / f)) << f;
  }
  const auto s = nlohmann::json::parse(slurp(d / "grid" / "summary.json"));
  EXPECT_TRUE(s["status"]["success"].get<bool>());
  EXPECT_EQ(s["provenance"]["config_sha256"].get<std::string>().size(), 64u);
  EXPECT_TRUE(s["provenance"].contains("git_revision"));
  EXPECT_TRUE(s["provenance"].contains("seed"));
  EXPECT_EQ(s["outputs"]["points"].size(), 16u);
  EXPECT_TRUE(s["outputs"]["all_at_most_one_switch_per_axis"].get<bool>());
  fs::remove_all(d);
}

TEST(Cli, KilledRunLeavesNoPartialSummaryAndKeepsThePreviousOne) {
  const fs::path d = temp_dir("kill");
  const fs::path out = d / "grid";
  ASSERT_EQ(run_mast("run " + kGridConfig + " --no-plot --out " + out.string()).code, 0);
  const std::string good = slurp(out / "summary.json");

  // A plotting step that hangs, so the kill lands while the run is still going.
  const fs::path slow = d / "slow_python.sh";
  std::ofstream(slow) << "#!/bin/sh\nsleep 30\n";
  fs::permissions(slow, fs::perms::owner_all);
  const std::string env_python = "MAST_PYTHON=" + slow.string();
  std::vector<std::string> args = {MAST_BINARY, "run", kGridConfig, "--out", out.string()};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> env_store = {env_python};
  for (char** e = environ; *e; ++e) env_store.emplace_back(*e);
  std::vector<char*> envp;
  for (auto& e : env_store) envp.push_back(e.data());
  envp.push_back(nullptr);
  // Its own process group, so the kill also ends the hanging plotting step.
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attr, 0);
  pid_t pid = 0;
  ASSERT_EQ(::posix_spawn(&pid, MAST_BINARY, nullptr, &attr, argv.data(), envp.data()), 0);
  posix_spawnattr_destroy(&attr);
  // Wait until the run is inside its plotting step: the staged CSVs exist.
  bool staged = false;
  for (int i = 0; i < 600 && !staged; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    for (const auto& e : fs::directory_iterator(d)) {
      if (e.path().filename().string().find(".grid.partial-") == 0 &&
          fs::exists(e.path() / "grid.csv")) {
        staged = true;
      }
    }
  }
  ASSERT_TRUE(staged);
  ::kill(-pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(slurp(out / "summary.json"), good);  // the good result is untouched
  for (const auto& e : fs::directory_iterator(out)) {
    EXPECT_EQ(e.path().filename().string().find(".summary.json.tmp"), std::string::npos);
  }
  fs::remove_all(d);
}

TEST(Cli, MistunedGridRunsAndShowsExtraSwitches) {
  const fs::path d = temp_dir("mistuned");
  const std::string config =
      std::string(MAST_SOURCE_DIR) + "/experiments/time_optimal/tuning_grid_mistuned.toml";
  const auto r = run_mast("run " + config + " --no-plot --out " + (d / "m").string());
  ASSERT_EQ(r.code, 0) << r.out;
  const auto s = nlohmann::json::parse(slurp(d / "m" / "summary.json"));
  int most = 0;
  for (const auto& p : s["outputs"]["points"]) {
    for (const auto& n : p["switches"]) most = std::max(most, n.get<int>());
  }
  EXPECT_GT(most, 1);  // the overestimated k_theta makes the plant overshoot the law's curve
  EXPECT_FALSE(s["outputs"]["all_at_most_one_switch_per_axis"].get<bool>());
  fs::remove_all(d);
}

TEST(Cli, UnknownSolverAndMisspelledKeyAreBadInput) {
  auto r = run_mast("mintime --from 0,0 --to 1,0 --umax 1 --method collocation --solver bogus");
  EXPECT_EQ(r.code, 2) << r.out;
  const fs::path d = temp_dir("misspelled");
  std::string typo = slurp(kGridConfig);
  typo.replace(typo.find("pitch_limit_deg"), 15, "pitch_limt_deg");
  std::ofstream(d / "typo.toml") << typo;
  r = run_mast("validate " + (d / "typo.toml").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("did you mean it at"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("'plant.pitch_limt_deg'"), std::string::npos) << r.out;
  fs::remove_all(d);
}
