// Sweeps and the suite: keys overridden in a base config, the points of grid, zip and
// random sweeps, a 200-point sweep with identical tables from 1 thread, 2 threads and 2 MPI
// ranks, a sweep killed midway and restarted (no point missing, none twice), failed points
// recorded without stopping the others, and a suite report whose figure links resolve.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "mast/common/csv_table.hpp"
#include "mast/experiments/config/config_error.hpp"
#include "mast/experiments/config/config_table.hpp"
#include "mast/experiments/sweep/sweep_spec.hpp"
#include "mast/experiments/sweep/toml_override.hpp"
#include "tests/support/run_mast.hpp"
#include "tests/support/text_file.hpp"

namespace fs = std::filesystem;
using mast::testing::run_mast;
using mast::testing::slurp;
namespace ex = mast::experiments;
using nlohmann::json;

namespace {

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("mast_sweep_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// A 200-point sweep over a cheap version of the shipped burst_loss.toml (one 60 s run per point).
fs::path cheap_sweep(const fs::path& dir) {
  std::string base = slurp(fs::path(MAST_SOURCE_DIR) / "experiments" / "protocol" / "burst_loss.toml");
  base = replaced(replaced(base, "duration_s = 300.0", "duration_s = 60.0"), "runs = 2", "runs = 1");
  write(dir / "base.toml", base);
  write(dir / "cheap_sweep.toml", R"([sweep]
base = "base.toml"
mode = "grid"
outputs = ["all_runs.eta_r", "scenarios[0].worst_outage_s", "outages_within_bound"]
[[parameter]]
key = "channel.loss.good_to_bad"
from = 0.001
to = 0.05
count = 20
scale = "log"
[[parameter]]
key = "channel.loss.bad_to_good"
from = 0.1
to = 1.0
count = 10
)");
  return dir / "cheap_sweep.toml";
}

long committed_points(const fs::path& points) {
  long n = 0;
  if (!fs::exists(points)) return 0;
  for (const auto& e : fs::directory_iterator(points)) n += e.path().filename().string()[0] == 'p';
  return n;
}

// (target, is it an image) of every Markdown link [text](target) of `md`.
std::vector<std::pair<std::string, bool>> markdown_links(const std::string& md) {
  std::vector<std::pair<std::string, bool>> out;
  for (std::size_t close = md.find("]("); close != std::string::npos; close = md.find("](", close + 2)) {
    const std::size_t open = md.rfind('[', close), end = md.find(')', close);
    if (open == std::string::npos || end == std::string::npos) continue;
    out.emplace_back(md.substr(close + 2, end - close - 2), open > 0 && md[open - 1] == '!');
  }
  return out;
}

int shell(const std::string& cmd) {
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

TEST(TomlOverride, ReplacesNestedKeysArrayElementsAndKeepsIntegers) {
  const std::string base = "[a]\nx = 1\ny = 2.5\n[a.b]\nz = \"s\"\n[[c]]\nn = 3\n[[c]]\nn = 4\nv = [1.0, 2.0]\n";
  const std::string out = ex::override_toml(base, "base.toml",
                                            {{"a.x", 7.0}, {"a.y", 1}, {"a.b.z", "t"}, {"c[1].n", 9},
                                             {"c[1].v[0]", 5.5}, {"a.new", true}});
  const auto t = ex::ConfigTable::parse(out, "out.toml");
  EXPECT_EQ(t.table("a").integer("x", ex::Range::any()), 7);  // stays an integer
  EXPECT_EQ(t.table("a").number("y", ex::Range::any()), 1.0);
  EXPECT_EQ(t.table("a").table("b").string("z"), "t");
  EXPECT_EQ(t.tables("c")[0].integer("n", ex::Range::any()), 3);
  EXPECT_EQ(t.tables("c")[1].integer("n", ex::Range::any()), 9);
  EXPECT_EQ(t.tables("c")[1].numbers("v", ex::Range::any()), (std::vector<double>{5.5, 2.0}));
  EXPECT_TRUE(t.table("a").boolean_or("new", false));
}

TEST(TomlOverride, AMissingParentOrIndexNamesTheKey) {
  const std::string base = "[a]\nx = 1\n[[c]]\nn = 3\n";
  for (const char* key : {"b.x", "c[3].n", "a.x.y", "c[x].n"}) {
    try {
      ex::override_toml(base, "base.toml", {{key, 1.0}});
      ADD_FAILURE() << key;
    } catch (const ex::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  }
}

TEST(SweepSpec, GridZipAndRandomPointsInTheirFixedOrder) {
  const fs::path d = temp_dir("spec");
  write(d / "base.toml", "[experiment]\nkind = \"x\"\n");
  write(d / "grid_sweep.toml",
        "[sweep]\nbase = \"base.toml\"\noutputs = []\n[[parameter]]\nkey = \"a\"\nvalues = [1.0, 2.0]\n"
        "[[parameter]]\nkey = \"b\"\nchoices = [\"u\", \"v\", \"w\"]\n");
  const auto grid = ex::load_sweep(d / "grid_sweep.toml").points();
  ASSERT_EQ(grid.size(), 6u);
  EXPECT_EQ(grid[0][0].second, 1.0);
  EXPECT_EQ(grid[0][1].second, "u");
  EXPECT_EQ(grid[2][1].second, "w");  // the last parameter varies fastest
  EXPECT_EQ(grid[3][0].second, 2.0);
  write(d / "zip_sweep.toml",
        "[sweep]\nbase = \"base.toml\"\nmode = \"zip\"\noutputs = []\n[[parameter]]\nkey = \"a\"\nfrom = 1.0\nto = 100.0\n"
        "count = 3\nscale = \"log\"\n[[parameter]]\nkey = \"b\"\nvalues = [4, 5, 6]\ninteger = true\n");
  const auto zip = ex::load_sweep(d / "zip_sweep.toml").points();
  ASSERT_EQ(zip.size(), 3u);
  EXPECT_NEAR(zip[1][0].second.get<double>(), 10.0, 1e-12);
  EXPECT_TRUE(zip[2][1].second.is_number_integer());
  write(d / "random_sweep.toml",
        "[sweep]\nbase = \"base.toml\"\nmode = \"random\"\npoints = 50\nseed = 3\noutputs = []\n[[parameter]]\n"
        "key = \"a\"\nmin = 0.5\nmax = 2.0\n");
  const auto r1 = ex::load_sweep(d / "random_sweep.toml").points(), r2 = ex::load_sweep(d / "random_sweep.toml").points();
  ASSERT_EQ(r1.size(), 50u);
  for (std::size_t k = 0; k < r1.size(); ++k) {
    EXPECT_EQ(r1[k][0].second, r2[k][0].second);
    EXPECT_GE(r1[k][0].second.get<double>(), 0.5);
    EXPECT_LE(r1[k][0].second.get<double>(), 2.0);
  }
  write(d / "bad_sweep.toml",
        "[sweep]\nbase = \"base.toml\"\nmode = \"zip\"\noutputs = []\n[[parameter]]\nkey = \"a\"\nvalues = [1.0]\n"
        "[[parameter]]\nkey = \"b\"\nvalues = [1.0, 2.0]\n");
  try {
    ex::load_sweep(d / "bad_sweep.toml");
    ADD_FAILURE();
  } catch (const ex::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad_sweep.toml:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("same number of values"), std::string::npos) << e.what();
  }
  fs::remove_all(d);
}

TEST(Sweep, TwoHundredPointsGiveTheSameTableOnOneThreadTwoThreadsAndTwoMpiRanks) {
  const fs::path d = temp_dir("same");
  const fs::path sweep = cheap_sweep(d);
  auto table = [&](const std::string& how, const std::string& name) {
    const fs::path out = d / name;
    const std::string cmd = how + " " + std::string(MAST_BINARY) + " sweep " + sweep.string() + " --out " + out.string();
    return std::make_pair(cmd, out);
  };
  const auto [c1, o1] = table("", "one");
  ASSERT_EQ(shell(c1 + " --threads 1 > " + (d / "one.log").string() + " 2>&1"), 0) << slurp(d / "one.log");
  const auto [c2, o2] = table("", "two");
  ASSERT_EQ(shell(c2 + " --threads 2 > " + (d / "two.log").string() + " 2>&1"), 0) << slurp(d / "two.log");
  // Open MPI refuses root unless told; CI runs as root. Under the sanitizer build, leak checks
  // stay off for the MPI ranks: Open MPI's plugins are unloaded at MPI_Finalize, so LeakSanitizer
  // cannot name (or be told to skip) what they keep; the threaded runs above check mast's code.
  const auto [c3, o3] = table("OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 "
                              "ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0 mpirun --oversubscribe -n 2",
                              "mpi");
  ASSERT_EQ(shell(c3 + " > " + (d / "mpi.log").string() + " 2>&1"), 0) << slurp(d / "mpi.log");
  EXPECT_NE(slurp(d / "mpi.log").find("on 2 rank(s)"), std::string::npos) << slurp(d / "mpi.log");
  const std::string t1 = slurp(o1 / "sweep.csv");
  EXPECT_EQ(std::count(t1.begin(), t1.end(), '\n'), 201);
  EXPECT_EQ(t1, slurp(o2 / "sweep.csv"));
  EXPECT_EQ(t1, slurp(o3 / "sweep.csv"));
  EXPECT_EQ(slurp(o1 / "sweep.md"), slurp(o3 / "sweep.md"));
  EXPECT_EQ(committed_points(o3 / "points"), 200);
  const json s = json::parse(slurp(o1 / "sweep.json"));
  EXPECT_EQ(s["points"].size(), 200u);
  for (const char* k : {"mast_version", "git_revision", "config_sha256", "libraries"}) EXPECT_TRUE(s["provenance"].contains(k)) << k;
  for (const char* lib : {"ipopt", "nlopt", "cgal", "eigen"}) EXPECT_TRUE(s["provenance"]["libraries"].contains(lib)) << lib;
  fs::remove_all(d);
}

TEST(Sweep, AKilledSweepRestartsWithNoPointMissingAndNoneTwice) {
  const fs::path d = temp_dir("kill");
  const fs::path sweep = cheap_sweep(d), out = d / "killed";
  ASSERT_EQ(shell(std::string(MAST_BINARY) + " sweep " + sweep.string() + " --out " + (d / "reference").string() +
                  " > /dev/null 2>&1"), 0);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::freopen("/dev/null", "w", stdout);
    std::freopen("/dev/null", "w", stderr);
    ::execl(MAST_BINARY, MAST_BINARY, "sweep", sweep.c_str(), "--out", out.c_str(), "--threads", "2", nullptr);
    ::_exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(300);
  while (committed_points(out / "points") < 10 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  const long before = committed_points(out / "points");
  ASSERT_GE(before, 10);
  ASSERT_LT(before, 200) << "the sweep finished before it could be killed";
  EXPECT_FALSE(fs::exists(out / "sweep.csv"));
  const auto r = run_mast("sweep " + sweep.string() + " --out " + out.string() + " --threads 2");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find(std::to_string(before) + " done before"), std::string::npos) << r.out;
  EXPECT_EQ(committed_points(out / "points"), 200);
  for (const auto& e : fs::directory_iterator(out / "points"))  // no staging left behind
    EXPECT_EQ(e.path().filename().string().find(".partial-"), std::string::npos) << e.path();
  EXPECT_EQ(slurp(out / "sweep.csv"), slurp(d / "reference" / "sweep.csv"));
  fs::remove_all(d);
}

TEST(Sweep, AFailedPointIsRecordedAndTheOthersRun) {
  const fs::path d = temp_dir("fail");
  std::string base = slurp(fs::path(MAST_SOURCE_DIR) / "experiments" / "protocol" / "burst_loss.toml");
  base = replaced(replaced(base, "duration_s = 300.0", "duration_s = 30.0"), "runs = 2", "runs = 1");
  write(d / "base.toml", base);
  // 1.5 is not a probability: that point's config is refused, the other two run.
  write(d / "mixed_sweep.toml", "[sweep]\nbase = \"base.toml\"\noutputs = [\"all_runs.eta_r\"]\n[[parameter]]\n"
                                "key = \"channel.loss.loss_good\"\nvalues = [0.0, 1.5, 0.01]\n");
  const auto r = run_mast("sweep " + (d / "mixed_sweep.toml").string() + " --out " + (d / "out").string());
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("1 failed"), std::string::npos) << r.out;
  const json s = json::parse(slurp(d / "out" / "sweep.json"));
  ASSERT_EQ(s["points"].size(), 3u);
  EXPECT_TRUE(s["points"][0]["success"].get<bool>());
  EXPECT_FALSE(s["points"][1]["success"].get<bool>());
  EXPECT_NE(s["points"][1]["status"].get<std::string>().find("loss_good"), std::string::npos) << s["points"][1];
  EXPECT_TRUE(s["points"][2]["success"].get<bool>());
  EXPECT_TRUE(fs::exists(d / "out" / "points" / "p000001.error.json"));
  fs::remove_all(d);
}

// The index report: every figure link is a PNG that exists. MAST_SUITE_TEST=full (the Release
// leg of scripts/test.sh) runs the whole shipped suite; otherwise two small configs.
TEST(Suite, TheIndexReportLinksEveryFigureAndTable) {
  const fs::path d = temp_dir("suite");
  const char* mode = std::getenv("MAST_SUITE_TEST");
  const bool full = mode && std::string(mode) == "full";
  const auto r = run_mast("suite --out " + (d / "results").string() + " --threads 2" +
                          (full ? "" : " --only protocol/timeline --only protocol/link_break"));
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string index = slurp(d / "results" / "index.md");
  long figures = 0, tables = 0;
  for (const auto& [target, is_image] : markdown_links(index)) {
    if (target[0] == '#') continue;  // the table of contents
    const fs::path f = d / "results" / target;
    ASSERT_TRUE(fs::exists(f)) << f;
    if (is_image) {
      ++figures;
      EXPECT_EQ(slurp(f).substr(1, 3), "PNG") << f;
    } else {
      ++tables;
    }
  }
  EXPECT_GE(figures, full ? 30 : 2);
  EXPECT_GE(tables, 2);
  // Each figure a run drew is in the report.
  for (const auto& e : fs::recursive_directory_iterator(d / "results")) {
    if (e.path().extension() != ".png") continue;
    EXPECT_NE(index.find(fs::relative(e.path(), d / "results").generic_string()), std::string::npos) << e.path();
  }
  fs::remove_all(d);
}

}  // namespace

namespace {

// A choice among strings is a text column of sweep.csv, holding the choice itself (not its
// index), and the table reads back with the value of every point.
TEST(Sweep, StringChoicesAreTextColumns) {
  const fs::path d = temp_dir("text");
  std::string base = slurp(fs::path(MAST_SOURCE_DIR) / "experiments" / "quadrotor" / "sampling_limit.toml");
  base = replaced(base, "sampling_times_ms = [5, 10, 11.11, 12.5, 14.29, 16.67, 20, 25, 33.3, 50, 100, 200, 300, 500, 700, 1000]",
                  "sampling_times_ms = [5, 50, 500]");
  write(d / "base.toml", base);
  write(d / "model_sweep.toml", R"([sweep]
base = "base.toml"
mode = "grid"
outputs = ["first_failing_sampling_time_ms"]
[[parameter]]
key = "vehicle.model"
choices = ["outdoor_quadrotor", "crazyflie_2_0"]
[[parameter]]
key = "vehicle.angle_limit_deg"
values = [5.0, 7.0]
)");
  const auto r = run_mast("sweep " + (d / "model_sweep.toml").string() + " --out " + (d / "out").string());
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string csv = slurp(d / "out" / "sweep.csv");
  const auto t = mast::common::CsvTable::parse(csv, "sweep.csv", {"vehicle.model"});
  ASSERT_EQ(t.rows(), 4u);
  EXPECT_TRUE(t.is_text("vehicle.model"));
  EXPECT_EQ(t.text_column("vehicle.model"),
            (std::vector<std::string>{"outdoor_quadrotor", "outdoor_quadrotor", "crazyflie_2_0", "crazyflie_2_0"}));
  EXPECT_EQ(t.column("vehicle.angle_limit_deg"), (std::vector<double>{5, 7, 5, 7}));
  EXPECT_THROW(mast::common::CsvTable::parse(csv, "sweep.csv"), std::invalid_argument);  // not numbers
  fs::remove_all(d);
}

}  // namespace
