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
  const fs::path stale = d / (".grid.partial-" + std::to_string(pid));
  ASSERT_TRUE(fs::exists(stale));  // the killed run's staging folder, left behind
  // A live process's staging folder must survive the next run; the dead one's must not.
  const fs::path live = d / (".grid.partial-" + std::to_string(::getpid()) + ".previous");
  fs::create_directories(live);
  ASSERT_EQ(run_mast("run " + kGridConfig + " --no-plot --out " + out.string()).code, 0);
  EXPECT_FALSE(fs::exists(stale)) << "the next run into the same place removes it";
  EXPECT_TRUE(fs::exists(live)) << "a running process's folder is left alone";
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

TEST(Cli, RunSetOverridesKeysAndKeepsTheConfigAsRun) {
  const fs::path out = temp_dir("set") / "grid";
  auto r = run_mast("run " + kGridConfig + " --out " + out.string() +
                    " --no-plot --set grid.rings=1 --set plant.pitch_limit_deg=5.5");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto summary = nlohmann::json::parse(slurp(out / "summary.json"));
  const std::string inputs = summary["inputs"].dump();
  EXPECT_NE(inputs.find("5.5"), std::string::npos) << inputs;
  const std::string copy = slurp(out / "tuning_grid.toml");  // the config as run, overrides in it
  EXPECT_NE(copy.find("rings = 1"), std::string::npos) << copy;
  EXPECT_NE(copy.find("pitch_limit_deg = 5.5"), std::string::npos) << copy;
  // A grid of one ring has 8 starts (A1..A8), against 16 for the shipped two rings.
  const std::string grid = slurp(out / "grid.csv");
  EXPECT_EQ(std::count(grid.begin(), grid.end(), '\n'), 9) << grid;

  r = run_mast("run " + kGridConfig + " --out " + out.string() + "2 --no-plot --set grid.nowhere.x=1");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("key 'grid.nowhere.x'"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("tuning_grid.toml"), std::string::npos) << r.out;
  r = run_mast("run " + kGridConfig + " --out " + out.string() + "2 --no-plot --set grid.rings");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("expected KEY=VALUE"), std::string::npos) << r.out;
  r = run_mast("run " + kGridConfig + " --out " + out.string() + "2 --no-plot --set grid.rings=9");
  EXPECT_EQ(r.code, 2) << r.out;  // the kind's own range check, as for a value in the file
  EXPECT_NE(r.out.find("rings"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out.string() + "2"));
  fs::remove_all(out.parent_path());
}

TEST(Cli, ARunWhoseFiguresFailIsKeptWithTheFailureRecorded) {
  // A cluster node without matplotlib: the plotting interpreter fails. The computed results
  // must still be committed, with the failure in summary.json and a warning.
  const fs::path out = temp_dir("broken_plot") / "grid";
  const auto r = run_mast("run " + kGridConfig + " --out " + out.string() + " --set grid.rings=1", false);
  ASSERT_EQ(r.code, 0) << r.out;  // the reference run, with figures
  ASSERT_TRUE(fs::exists(out / "trajectories.png"));
  const fs::path broken = out.parent_path() / "broken";
  const auto b = run_mast("run " + kGridConfig + " --out " + broken.string() + " --set grid.rings=1",
                          false, "MAST_PYTHON=/bin/false");
  EXPECT_EQ(b.code, 0) << b.out;
  EXPECT_NE(b.out.find("warning"), std::string::npos) << b.out;
  EXPECT_NE(b.out.find("figures not drawn, results kept"), std::string::npos) << b.out;
  ASSERT_TRUE(fs::exists(broken / "summary.json"));
  const auto summary = nlohmann::json::parse(slurp(broken / "summary.json"));
  EXPECT_NE(summary.value("figures_error", std::string()).find("plotting step failed"), std::string::npos);
  EXPECT_TRUE(summary["files"]["figures"].empty());
  EXPECT_EQ(slurp(broken / "grid.csv"), slurp(out / "grid.csv"));  // the numbers, kept
  EXPECT_FALSE(fs::exists(broken / "trajectories.png"));
  fs::remove_all(out.parent_path());
}

TEST(Cli, JsonOnEverySubcommandAndErrorsAsJsonWithTheirPosition) {
  const fs::path d = temp_dir("json");
  // A config error: one JSON object on stdout with the message, file, line and column.
  std::string text = slurp(kGridConfig);
  text.replace(text.find("rings = 2"), 9, "rings = 7");
  std::ofstream(d / "bad.toml") << text;
  auto r = run_mast("run " + (d / "bad.toml").string() + " --json --out " + (d / "x").string(), true);
  EXPECT_EQ(r.code, 2) << r.out << r.err;
  auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j.contains("error")) << r.out;
  EXPECT_EQ(j["error"]["exit_code"], 2);
  EXPECT_EQ(j["error"]["file"], (d / "bad.toml").string());
  EXPECT_EQ(j["error"]["line"], 11);
  EXPECT_TRUE(j["error"]["column"].is_number());
  EXPECT_NE(j["error"]["message"].get<std::string>().find("rings"), std::string::npos);
  EXPECT_TRUE(r.err.empty()) << r.err;

  // Flags: before or after the subcommand.
  r = run_mast("--json mintime --from 0,0 --to 1,0 --umax 0", true);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(nlohmann::json::parse(r.out)["error"]["message"].get<std::string>().find("--umax 0"), std::string::npos);
  r = run_mast("frobnicate --json", true);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(nlohmann::json::parse(r.out).contains("error")) << r.out;

  // Successes.
  r = run_mast("list --json", true);
  ASSERT_EQ(r.code, 0);
  j = nlohmann::json::parse(r.out);
  EXPECT_GT(j["configs"].size(), 20u);
  r = run_mast("validate " + kGridConfig + " --json", true);
  ASSERT_EQ(r.code, 0);
  EXPECT_EQ(nlohmann::json::parse(r.out)["kind"], "time_optimal_grid");
  r = run_mast("run " + kGridConfig + " --no-plot --json --set grid.rings=1 --out " + (d / "ok").string(), true);
  ASSERT_EQ(r.code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["success"].get<bool>());
  EXPECT_EQ(j["out"], (d / "ok").string());
  r = run_mast("--version --json", true);
  EXPECT_EQ(nlohmann::json::parse(r.out)["version"].get<std::string>().empty(), false);
  fs::remove_all(d);
}

TEST(Cli, ExitCodesTellBadInputFromFailedRunsFromIoErrors) {
  const fs::path d = temp_dir("exit_codes");
  // 3: the results cannot be put in place (the output path is a file).
  std::ofstream(d / "a_file") << "not a folder\n";
  auto r = run_mast("run " + kGridConfig + " --no-plot --set grid.rings=1 --out " + (d / "a_file").string());
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("is not a folder"), std::string::npos) << r.out;
  EXPECT_EQ(slurp(d / "a_file"), "not a folder\n");
  // 2: bad input; 0: success, quietly with --quiet.
  EXPECT_EQ(run_mast("validate " + (d / "missing.toml").string()).code, 2);
  r = run_mast("run " + kGridConfig + " --no-plot --quiet --set grid.rings=1 --out " + (d / "q").string());
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(r.out.empty()) << r.out;
  fs::remove_all(d);
}
