// The batch identification (`mast fit traffic --all-vehicles`, the traffic_fit_batch kind) on
// a synthetic recording of car-following pairs drawn from the lane-less model with known
// parameters per class: the estimates recover the truth within their standard errors, bad
// vehicles (too short, a gap in time, no leader) are listed with their reason, the held-out
// vehicles are predicted by the population, and the per-vehicle table is the same from 1
// thread, 2 threads, 2 MPI ranks, the experiment kind, and a run killed midway and restarted.
// MAST_TRAFFIC_BATCH_PAIRS sets the number of pairs (default 50: 100 vehicles and 2 bad ones;
// the sanitizer leg of scripts/test.sh uses fewer).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>

#include "mast/common/csv_table.hpp"
#include "mast/fitting/traffic/synthetic_recording.hpp"
#include "mast/fitting/traffic/vehicle_split.hpp"
#include "tests/support/run_mast.hpp"
#include "tests/support/text_file.hpp"

namespace fs = std::filesystem;
using mast::testing::run_mast;
using mast::testing::slurp;
using nlohmann::json;
namespace fit = mast::fitting;

namespace {

int pairs() {
  const char* v = std::getenv("MAST_TRAFFIC_BATCH_PAIRS");
  return v ? std::max(2, std::atoi(v)) : 50;
}

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("mast_batch_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

int shell(const std::string& cmd) {
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

// The classes' true parameters; the config's [start] fixes the others at the same values. The
// time headway k~ is fixed (the same for both classes): over a 20 s window at nearly steady
// speed, g_y + k~ v and a stiff spring k_y explain a follower about as well as the truth does
// (a curved valley of the cost, on which Gauss-Newton standard errors mean little).
std::vector<fit::SyntheticClass> classes() {
  fit::SyntheticClass car{"car", {}, 4.5, 1.8}, truck{"truck", {}, 10.0, 2.5};
  for (auto* c : {&car, &truck}) {
    auto& g = c->truth.gains;
    g.k_x = 0.6, g.b_x = 1.4, g.m = 0, g.v_y0 = 10, g.vx_smoothing = 0.05;
  }
  car.truth.gains.k_y = 0.3, car.truth.gains.b_y = 0.9, car.truth.gains.g_y = 8, car.truth.gains.k_tilde = 1.0;
  truck.truth.gains.k_y = 0.15, truck.truth.gains.b_y = 0.6, truck.truth.gains.g_y = 14, truck.truth.gains.k_tilde = 1.0;
  return {car, truck};
}

constexpr int kShort = 100001, kGap = 3;  // the too-short vehicle; the follower of pair 1 gets a gap
// Position noise of the followers (m), also the fit's residual scales. The leaders are recorded
// exactly: a case replays them from their positions, and noise there would be errors in the
// variables (synthetic_recording.hpp), which the standard errors do not cover.
constexpr double kNoiseX = 0.05, kNoiseY = 0.1;

// recording.csv (the pairs, a vehicle seen for 4 s, a follower with 2 s missing) and batch.toml.
fs::path write_recording(const fs::path& d, const std::string& extra_batch = "") {
  fit::SyntheticRecordingOptions o;
  o.pairs = pairs();
  o.classes = classes();
  o.cones.range_y = 100;
  o.noise_x = kNoiseX, o.noise_y = kNoiseY;
  o.noisy_leaders = false;
  fit::TrajectorySet set = fit::synthetic_recording(o);
  for (auto& v : set.vehicles)
    if (v.id == kGap) {
      fit::VehicleTrajectory kept = v;
      for (auto* a : {&kept.t, &kept.x, &kept.y, &kept.vx, &kept.vy}) a->clear();
      for (std::size_t k = 0; k < v.t.size(); ++k)
        if (v.t[k] < 5.0 || v.t[k] > 7.0)
          kept.t.push_back(v.t[k]), kept.x.push_back(v.x[k]), kept.y.push_back(v.y[k]), kept.vx.push_back(v.vx[k]),
              kept.vy.push_back(v.vy[k]);
      v = kept;
    }
  fit::VehicleTrajectory brief;
  brief.id = kShort;
  for (int k = 0; k <= 40; ++k) {
    brief.t.push_back(0.1 * k);
    brief.x.push_back(3.5);
    brief.y.push_back(o.spacing * (o.pairs + 1) + 12.0 * 0.1 * k);
    brief.vx.push_back(0);
    brief.vy.push_back(12);
  }
  set.vehicles.push_back(brief);
  std::ofstream(d / "recording.csv") << fit::to_table(set).to_csv();
  std::ofstream(d / "batch.toml") << R"([experiment]
kind = "traffic_fit_batch"
description = "synthetic car-following pairs"
[data]
file = "recording.csv"
format = "csv"
road_width_m = 7.0
[cases]
step_s = 0.1
range_y_m = 100.0
sigma_x_m = )" + std::to_string(kNoiseX) + R"(
sigma_y_m = )" + std::to_string(kNoiseY) + R"(
[batch]
calibration_s = 20.0
validation_s = 10.0
part = "middle"
class_names = ["car", "truck"]
holdout_fraction = 0.3
holdout_seed = 7
)" + extra_batch + R"(
[fit]
parameters = ["k_y", "b_y", "g_y"]
[start]
k_y = 0.2
b_y = 0.8
g_y_m = 10.0
k_tilde_s = 1.0
k_x = 0.6
b_x = 1.4
m_per_s = 0.0
v_y0_mps = 10.0
vx_smoothing_mps = 0.05
)";
  return d / "batch.toml";
}

std::string batch(const fs::path& config, const fs::path& out, const std::string& extra = "") {
  return "fit traffic --all-vehicles --config " + config.string() + " --out " + out.string() + " " + extra;
}

long committed(const fs::path& out) {
  long n = 0;
  if (!fs::exists(out / "vehicles")) return 0;
  for (const auto& e : fs::directory_iterator(out / "vehicles")) n += e.path().filename().string()[0] == 'v';
  return n;
}

TEST(TrafficFitBatch, RecoversTheTruthListsBadVehiclesAndPredictsTheHeldOutOnes) {
  const fs::path d = temp_dir("truth");
  const fs::path cfg = write_recording(d);
  const auto r = run_mast(batch(cfg, d / "out", "--threads 2"));
  ASSERT_EQ(r.code, 0) << r.out;
  const auto t = mast::common::CsvTable::parse(slurp(d / "out" / "vehicles.csv"), "vehicles.csv",
                                               {"class", "set", "status", "k_y_flag", "b_y_flag", "g_y_flag",
                                                "idm_status", "idm_v0_mps_flag", "idm_T_s_flag",
                                                "idm_s0_m_flag", "idm_a_mps2_flag", "idm_b_mps2_flag", "pop_from"});
  const int n = pairs();
  ASSERT_EQ(t.rows(), static_cast<std::size_t>(n - 1)) << "every follower but the one with a gap";
  const auto cls = classes();
  int checked = 0;
  for (std::size_t i = 0; i < t.rows() && checked < 6; ++i) {
    const int id = static_cast<int>(t.at(i, "id"));
    ASSERT_EQ(id % 2, 1) << "leaders have no leader";
    const auto& truth = cls[static_cast<std::size_t>(id / 2) % 2].truth.gains;
    ASSERT_EQ(t.text_column("class")[i], cls[static_cast<std::size_t>(id / 2) % 2].name);
    ASSERT_EQ(t.text_column("status")[i], "solved") << id;
    const std::pair<const char*, double> expected[] = {
        {"k_y", truth.k_y}, {"b_y", truth.b_y}, {"g_y", truth.g_y}};
    for (const auto& [p, value] : expected) {
      const double est = t.at(i, p), se = t.at(i, std::string(p) + "_stderr");
      ASSERT_TRUE(std::isfinite(se) && se > 0) << "vehicle " << id << " " << p << " = " << est << ", flag "
                                               << t.text_column(std::string(p) + "_flag")[i];
      // Four standard errors: 18 checks, none may fail by chance (a 3-sigma miss is 0.3 % each).
      EXPECT_LE(std::abs(est - value), 4 * se) << "vehicle " << id << " " << p << " = " << est << " +- " << se
                                                << ", truth " << value;
      EXPECT_EQ(t.text_column(std::string(p) + "_flag")[i], "none") << id << " " << p;
    }
    // Fitted on its own window, the model beats constant velocity there and after it.
    EXPECT_LT(t.at(i, "cal_model_y_rms_m"), t.at(i, "cal_cv_y_rms_m")) << id;
    EXPECT_LT(t.at(i, "val_model_y_rms_m"), t.at(i, "val_cv_y_rms_m")) << id;
    ++checked;
  }
  EXPECT_EQ(checked, 6);

  const json s = json::parse(slurp(d / "out" / "summary.json"));
  const json& o = s["outputs"];
  EXPECT_EQ(o["counts"]["vehicles"], 2 * n + 1);
  EXPECT_EQ(o["counts"]["fitted"], n - 1);
  EXPECT_EQ(o["counts"]["skipped"], n + 2);
  std::map<int, std::string> reasons;
  for (const auto& k : o["skipped"]) reasons[k["id"].get<int>()] = k["reason"].get<std::string>();
  EXPECT_EQ(reasons[kShort].rfind("too short", 0), 0u) << reasons[kShort];
  EXPECT_EQ(reasons[kGap].rfind("gap in time", 0), 0u) << reasons[kGap];
  EXPECT_NE(reasons[kGap].find("max_gap_s 0.5"), std::string::npos) << reasons[kGap];
  for (int p = 0; p < n; ++p) EXPECT_EQ(reasons[2 * p].rfind("no leader", 0), 0u) << 2 * p << ": " << reasons[2 * p];
  const auto skipped = mast::common::CsvTable::parse(slurp(d / "out" / "skipped.csv"), "skipped.csv", {"class", "reason"});
  EXPECT_EQ(skipped.rows(), static_cast<std::size_t>(n + 2));
  // Per class, the medians sit near the class's truth.
  for (const auto& c : cls) {
    const json& m = o["by_class"][c.name]["columns"];
    EXPECT_NEAR(m["k_y"]["median"].get<double>(), c.truth.gains.k_y, 0.1 * c.truth.gains.k_y) << c.name;
    EXPECT_NEAR(m["g_y"]["median"].get<double>(), c.truth.gains.g_y, 0.1 * c.truth.gains.g_y) << c.name;
  }
  // The split follows the seeded rule, and every held-out vehicle is predicted by the population:
  // no better than by its own fit on the window that fit minimised.
  const json& h = o["holdout"];
  EXPECT_GT(h["validation_solved"].get<int>(), 0);
  int held = 0;
  for (std::size_t i = 0; i < t.rows(); ++i) {
    const int id = static_cast<int>(t.at(i, "id"));
    const bool out = fit::held_out(id, 7, 0.3);
    EXPECT_EQ(t.text_column("set")[i], out ? "validation" : "fitting") << id;
    if (!out) {
      EXPECT_TRUE(std::isnan(t.at(i, "pop_cal_model_y_rms_m"))) << id;
      continue;
    }
    ++held;
    // The fit's objective: squared errors across and along, scaled by sigma_x_m and sigma_y_m.
    const auto cost = [&](const std::string& prefix) {
      return std::pow(t.at(i, prefix + "cal_model_x_rms_m") / kNoiseX, 2) +
             std::pow(t.at(i, prefix + "cal_model_y_rms_m") / kNoiseY, 2);
    };
    EXPECT_GE(cost("pop_"), cost("") * (1 - 1e-6)) << id;
    EXPECT_TRUE(std::isfinite(t.at(i, "pop_val_idm_y_rms_m"))) << id;
  }
  EXPECT_EQ(held, h["validation_solved"].get<int>());
  EXPECT_TRUE(h["validation_set"]["pop_val_model_y_rms_m"]["median"].is_number());
  // Each held-out vehicle is predicted by its own class's population: the medians of that
  // class's solved fits in the fitting set, recomputed here from the table.
  EXPECT_EQ(h["by"], "class");
  for (const auto& c : cls) {
    std::vector<double> g;
    for (std::size_t i = 0; i < t.rows(); ++i)
      if (t.text_column("class")[i] == c.name && t.text_column("set")[i] == "fitting" && t.text_column("status")[i] == "solved")
        g.push_back(t.at(i, "g_y"));
    ASSERT_FALSE(g.empty()) << c.name;
    std::sort(g.begin(), g.end());
    const double med = g.size() % 2 ? g[g.size() / 2] : (g[g.size() / 2 - 1] + g[g.size() / 2]) / 2;
    const json& pop = h["population_by_class"][c.name];
    EXPECT_EQ(pop["fits"].get<std::size_t>(), g.size()) << c.name;
    EXPECT_DOUBLE_EQ(pop["model"]["g_y"].get<double>(), med) << c.name;
    EXPECT_NEAR(med, c.truth.gains.g_y, 0.1 * c.truth.gains.g_y) << c.name;
  }
  for (std::size_t i = 0; i < t.rows(); ++i) {
    if (t.text_column("set")[i] == "validation" && t.text_column("status")[i] == "solved") {
      EXPECT_EQ(t.text_column("pop_from")[i], t.text_column("class")[i]) << t.at(i, "id");
    }
  }
  for (const char* f : {"parameters.png", "idm_parameters.png", "errors.png", "report.md"})
    EXPECT_TRUE(fs::exists(d / "out" / f)) << f;
  EXPECT_NE(slurp(d / "out" / "report.md").find("too short"), std::string::npos);
  fs::remove_all(d);
}

TEST(TrafficFitBatch, SameTableFromOneThreadTwoThreadsTwoMpiRanksAndTheKind) {
  const fs::path d = temp_dir("same");
  const fs::path cfg = write_recording(d);
  const std::string mast = std::string(MAST_BINARY) + " ";
  ASSERT_EQ(shell(mast + batch(cfg, d / "one", "--threads 1 --no-plot") + " > " + (d / "one.log").string() + " 2>&1"), 0)
      << slurp(d / "one.log");
  ASSERT_EQ(shell(mast + batch(cfg, d / "two", "--threads 2 --no-plot") + " > " + (d / "two.log").string() + " 2>&1"), 0)
      << slurp(d / "two.log");
  // As the sweep's test: Open MPI refuses root unless told, and the ranks' leak checks stay off
  // under the sanitizer (Open MPI's plugins are unloaded at MPI_Finalize).
  ASSERT_EQ(shell("OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 "
                  "ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0 mpirun --oversubscribe -n 2 " +
                  mast + batch(cfg, d / "mpi", "--no-plot") + " > " + (d / "mpi.log").string() + " 2>&1"),
            0)
      << slurp(d / "mpi.log");
  EXPECT_NE(slurp(d / "mpi.log").find("on 2 rank(s)"), std::string::npos) << slurp(d / "mpi.log");
  const auto kind = run_mast("run " + cfg.string() + " --out " + (d / "kind").string() + " --no-plot");
  ASSERT_EQ(kind.code, 0) << kind.out;
  const std::string t1 = slurp(d / "one" / "vehicles.csv");
  EXPECT_EQ(std::count(t1.begin(), t1.end(), '\n'), pairs());  // header and n - 1 followers
  for (const char* run : {"two", "mpi", "kind"}) {
    EXPECT_EQ(t1, slurp(d / run / "vehicles.csv")) << run;
    EXPECT_EQ(slurp(d / "one" / "skipped.csv"), slurp(d / run / "skipped.csv")) << run;
    EXPECT_EQ(json::parse(slurp(d / "one" / "summary.json"))["outputs"],
              json::parse(slurp(d / run / "summary.json"))["outputs"])
        << run;
  }
  EXPECT_EQ(committed(d / "mpi"), 2 * pairs() + 1);
  fs::remove_all(d);
}

TEST(TrafficFitBatch, AKilledRunRestartsWithNoVehicleMissing) {
  const fs::path d = temp_dir("kill");
  const fs::path cfg = write_recording(d), out = d / "killed";
  ASSERT_EQ(run_mast(batch(cfg, d / "reference", "--no-plot")).code, 0);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::freopen("/dev/null", "w", stdout);
    std::freopen("/dev/null", "w", stderr);
    ::execl(MAST_BINARY, MAST_BINARY, "fit", "traffic", "--all-vehicles", "--config", cfg.c_str(), "--out", out.c_str(),
            "--threads", "2", "--no-plot", nullptr);
    ::_exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(300);
  while (committed(out) < 10 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  const long before = committed(out);
  ASSERT_GE(before, 10);
  ASSERT_LT(before, 2 * pairs() + 1) << "the run finished before it could be killed";
  EXPECT_FALSE(fs::exists(out / "vehicles.csv"));
  const auto r = run_mast(batch(cfg, out, "--threads 2 --no-plot"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find(std::to_string(before) + " done before"), std::string::npos) << r.out;
  EXPECT_EQ(committed(out), 2 * pairs() + 1);
  for (const auto& e : fs::directory_iterator(out / "vehicles"))  // no temporary file left behind
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
  EXPECT_EQ(slurp(out / "vehicles.csv"), slurp(d / "reference" / "vehicles.csv"));
  EXPECT_EQ(slurp(out / "skipped.csv"), slurp(d / "reference" / "skipped.csv"));
  // A folder of another config is refused, naming it, before anything is fitted.
  std::ofstream(d / "other.toml") << slurp(cfg) << "\n# another config\n";
  const auto other = run_mast(batch(d / "other.toml", out, "--no-plot"));
  EXPECT_EQ(other.code, 2) << other.out;
  EXPECT_NE(other.out.find("holds the records of another batch config"), std::string::npos) << other.out;
  fs::remove_all(d);
}

// holdout_population = "all": every held-out vehicle is predicted by the pooled medians, and
// the summary has no per-class populations.
TEST(TrafficFitBatch, PooledPopulationPredictsEveryHeldOutVehicle) {
  const fs::path d = temp_dir("pooled");
  const fs::path cfg = write_recording(d, "holdout_population = \"all\"\n");
  const auto r = run_mast(batch(cfg, d / "out", "--no-plot"));
  ASSERT_EQ(r.code, 0) << r.out;
  const json h = json::parse(slurp(d / "out" / "summary.json"))["outputs"]["holdout"];
  EXPECT_EQ(h["by"], "all");
  EXPECT_FALSE(h.contains("population_by_class"));
  const auto t = mast::common::CsvTable::parse(slurp(d / "out" / "vehicles.csv"), "vehicles.csv",
                                               {"class", "set", "status", "k_y_flag", "b_y_flag", "g_y_flag",
                                                "idm_status", "idm_v0_mps_flag", "idm_T_s_flag",
                                                "idm_s0_m_flag", "idm_a_mps2_flag", "idm_b_mps2_flag", "pop_from"});
  int held = 0;
  for (std::size_t i = 0; i < t.rows(); ++i) {
    if (t.text_column("set")[i] != "validation") continue;
    ++held;
    EXPECT_EQ(t.text_column("pop_from")[i], "all") << t.at(i, "id");
  }
  EXPECT_GT(held, 0);
  fs::remove_all(d);
}

TEST(TrafficFitBatch, BadConfigsNameTheKeyAndTheLimit) {
  const fs::path d = temp_dir("bad");
  const fs::path cfg = write_recording(d, "max_gap_s = -1.0\n");
  const auto r = run_mast(batch(cfg, d / "out"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("batch.toml:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("max_gap_s"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("-1"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("> 0"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(d / "out"));
  const fs::path ids = write_recording(d, "vehicles = [1, 77777]\n");
  const auto missing = run_mast(batch(ids, d / "out"));
  EXPECT_EQ(missing.code, 2) << missing.out;
  EXPECT_NE(missing.out.find("vehicles[1]"), std::string::npos) << missing.out;
  EXPECT_NE(missing.out.find("77777"), std::string::npos) << missing.out;
  const fs::path by = write_recording(d, "holdout_population = \"vehicle\"\n");
  const auto population = run_mast(batch(by, d / "out"));
  EXPECT_EQ(population.code, 2) << population.out;
  EXPECT_NE(population.out.find("key 'batch.holdout_population' = \"vehicle\""), std::string::npos) << population.out;
  EXPECT_NE(population.out.find("class"), std::string::npos) << population.out;
  const auto no_out = run_mast("fit traffic --all-vehicles --config " + cfg.string());
  EXPECT_EQ(no_out.code, 2);
  EXPECT_NE(no_out.out.find("--out"), std::string::npos) << no_out.out;
  const fs::path single = fs::path(MAST_SOURCE_DIR) / "experiments" / "traffic_fit" / "fcdata_follower.toml";
  const auto stray = run_mast("fit traffic --config " + single.string() + " --data " + (d / "recording.csv").string() +
                              " --out " + (d / "out").string());
  EXPECT_EQ(stray.code, 2);
  EXPECT_NE(stray.out.find("are for --all-vehicles"), std::string::npos) << stray.out;
  const auto wrong_kind = run_mast(batch(single, d / "out"));
  EXPECT_EQ(wrong_kind.code, 2);
  EXPECT_NE(wrong_kind.out.find("traffic_fit_batch"), std::string::npos) << wrong_kind.out;
  fs::remove_all(d);
}

}  // namespace
