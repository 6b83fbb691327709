// The chapter 5 consensus tracking configs (experiments/consensus_tracking/), run through the
// `mast` binary as a user would: outputs exist and the key numbers are sane.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <unistd.h>

#include "tests/support/run_mast.hpp"

namespace fs = std::filesystem;

namespace {

using mast::testing::run_mast;


std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path config(const std::string& name) {
  return fs::path(MAST_SOURCE_DIR) / "experiments" / "consensus_tracking" / (name + ".toml");
}

// Runs a shipped config into a fresh temporary folder and returns its summary.json.
class ConsensusRun : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("mast_consensus_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) +
            "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  nlohmann::json run(const std::string& name) {
    out_ = dir_ / name;
    const auto r = run_mast("run " + config(name).string() + " --out " + out_.string());
    EXPECT_EQ(r.code, 0) << r.out;
    return nlohmann::json::parse(slurp(out_ / "summary.json"));
  }

  void expect_files(std::initializer_list<const char*> files) const {
    for (const char* f : files) EXPECT_TRUE(fs::exists(out_ / f)) << f;
  }

  fs::path dir_, out_;
};

}  // namespace

TEST_F(ConsensusRun, Experiment1PhasePlane) {
  const auto s = run("leader_follower_phase_plane");
  expect_files({"summary.json", "trajectories.csv", "switching_curve.csv", "points.csv", "pair.md",
                "phase_plane.png", "time_series.png", "leader_follower_phase_plane.toml"});
  ASSERT_TRUE(s["status"]["success"].get<bool>());
  const auto& o = s["outputs"];
  EXPECT_NEAR(o["initial_error_m"].get<double>(), 2.3, 1e-12);
  for (const char* run : {"ideal", "sampled"}) {
    const auto& r = o[run];
    ASSERT_FALSE(r["handoff_time_s"].is_null()) << run;
    const double handoff = r["handoff_time_s"].get<double>();
    const double consensus = r["consensus_time_s"].get<double>();
    // The hand-off comes before the worst-case capture time of the min-max law and the
    // consensus after the hand-off.
    EXPECT_LT(handoff, o["worst_case_capture_time_s"].get<double>()) << run;
    EXPECT_GT(consensus, handoff) << run;
    EXPECT_LT(r["overshoot_m"].get<double>(), 0.05) << run;
    // The switch B lies on S^{0,-}: e = e'^2 / (2b) within one sample's travel.
    const double e = r["switch_point"]["e_m"].get<double>(), v = r["switch_point"]["e_rate_mps"].get<double>();
    EXPECT_LT(v, 0) << run;
    EXPECT_NEAR(e, v * v / (2 * o["relative_accel_bound_mps2"].get<double>()), 0.03) << run;
  }
  // Sampling at 10 ms moves the switch and the hand-off by about one sample at most.
  EXPECT_NEAR(o["ideal"]["handoff_time_s"].get<double>(), o["sampled"]["handoff_time_s"].get<double>(), 0.02);
  EXPECT_NE(slurp(out_ / "pair.md").find("| consensus time (s) |"), std::string::npos);
}

TEST_F(ConsensusRun, Experiment2FormationCases) {
  const auto s = run("multi_agent_tracking");
  expect_files({"summary.json", "agents.csv", "trajectories.csv", "formation.md", "cases.json",
                "case1_table5_1.png", "case1_table5_2.png", "case2_table5_3.png",
                "case3_moving_leader.png"});
  ASSERT_TRUE(s["status"]["success"].get<bool>());
  const auto& cases = s["outputs"]["cases"];
  ASSERT_EQ(cases.size(), 4u);
  for (const auto& c : cases) {
    EXPECT_TRUE(c["all_handed_off"].get<bool>()) << c["name"];
    EXPECT_TRUE(c["all_consensus"].get<bool>()) << c["name"];
    for (const auto& e : c["existence_5_8"]) EXPECT_TRUE(e["holds"].get<bool>()) << e["message"];
    for (const auto& a : c["agents"]) {
      if (a["agent"].get<int>() == 0) continue;
      for (int ax = 0; ax < 2; ++ax) {
        EXPECT_LT(a["max_separation_m"][ax].get<double>(), 4.0) << c["name"];
        EXPECT_LT(a["consensus_time_s"][ax].get<double>(), 10.0) << c["name"];
      }
    }
  }
  // Stationary leader, Table 5.1: the followers end at the leader's position plus their offsets,
  // and cover about the thesis's distances (within 0.1 m: they start at the thesis's points).
  const auto& c1 = cases[0];
  EXPECT_EQ(c1["name"].get<std::string>(), "case1_table5_1");
  const double thesis_distance_y[] = {0, 2.93, 2.96, 2.32};
  for (int i = 1; i < 4; ++i)
    EXPECT_NEAR(c1["agents"][i]["distance_m"][1].get<double>(), thesis_distance_y[i], 0.1) << i;
  EXPECT_NEAR(c1["agents"][1]["final_m"][0].get<double>(), 0.01 - 0.70, 0.1);
  EXPECT_NEAR(c1["agents"][3]["final_m"][1].get<double>(), -2.01 + 0.70, 0.1);
  // Graph 2 puts a_1 and a_2 at depth 2: their overshoot exceeds the depth-1 agents' (the
  // thesis's observation comparing Figs. 5.6 and 5.8).
  const auto& by_depth = cases[2]["max_formation_overshoot_by_depth_m"];
  ASSERT_EQ(by_depth.size(), 2u);
  EXPECT_GT(by_depth[1].get<double>(), 3 * by_depth[0].get<double>());
  EXPECT_EQ(cases[0]["max_formation_overshoot_by_depth_m"].size(), 1u);
  // The moving leader (case 3) travels 1.65 m in y; the followers track it.
  EXPECT_NEAR(cases[3]["agents"][0]["distance_m"][1].get<double>(), 1.65, 1e-9);
}

TEST_F(ConsensusRun, Experiment3SamplingSweep) {
  const auto s = run("sampling_time_study");
  expect_files({"summary.json", "sweep.csv", "trajectories.csv", "sweep.md", "phase_planes.png",
                "sweep.png"});
  ASSERT_TRUE(s["status"]["success"].get<bool>());
  const auto& o = s["outputs"];
  EXPECT_TRUE(o["thesis_rates_track"].get<bool>());
  EXPECT_TRUE(o["rms_grows_with_sample_period"].get<bool>());
  // Tracking fails somewhere beyond the thesis's 20 ms, and the sweep finds it.
  ASSERT_FALSE(o["first_failing_rate_hz"].is_null());
  EXPECT_LT(o["first_failing_rate_hz"].get<double>(), 50.0);
  const auto& runs = o["runs"];
  EXPECT_EQ(runs[0]["rms_combined"].get<double>(), 0.0);  // the reference against itself
  // Table 5.4's finding: over 5-20 ms the consensus time barely changes.
  double lo = 1e9, hi = 0;
  for (const auto& r : runs)
    if (r["sample_period_s"].get<double>() <= 0.0201) {
      lo = std::min(lo, r["consensus_time_s"].get<double>());
      hi = std::max(hi, r["consensus_time_s"].get<double>());
    }
  EXPECT_LT(hi - lo, 0.1);
  // 5 vs 20 ms deviates more than 5 vs 10 ms, as in the text of 5.6.5.
  double rms10 = -1, rms20 = -1;
  for (const auto& r : runs) {
    if (std::abs(r["rate_hz"].get<double>() - 100) < 1e-9) rms10 = r["rms_combined"].get<double>();
    if (std::abs(r["rate_hz"].get<double>() - 50) < 1e-9) rms20 = r["rms_combined"].get<double>();
  }
  EXPECT_GT(rms10, 0);
  EXPECT_GT(rms20, rms10);
}

TEST_F(ConsensusRun, BadConfigsNameTheKey) {
  // A follower slower than its parent breaks (5.5).
  std::string text = slurp(config("leader_follower_phase_plane"));
  const auto at = text.find("pitch_limit_deg = 7.0");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 21, "pitch_limit_deg = 0.5");
  std::ofstream(dir_ / "slow.toml") << text;
  auto r = run_mast("validate " + (dir_ / "slow.toml").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("follower.pitch_limit_deg"), std::string::npos) << r.out;
  // A leader input beyond beta_0.
  text = slurp(config("multi_agent_tracking"));
  const std::string fast = "accel_mps2 = [-0.1375";
  const auto u = text.find(fast);
  ASSERT_NE(u, std::string::npos);
  text.replace(u, fast.size(), "accel_mps2 = [-0.5");
  std::ofstream(dir_ / "fast_leader.toml") << text;
  r = run_mast("validate " + (dir_ / "fast_leader.toml").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("accel_mps2"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("fast_leader.toml:"), std::string::npos) << r.out;
  // The sweep sets the sampling period itself.
  text = slurp(config("sampling_time_study"));
  text.replace(text.find("duration_s = 10.0"), 17, "duration_s = 10.0\nsample_period_s = 0.01");
  std::ofstream(dir_ / "sweep.toml") << text;
  r = run_mast("validate " + (dir_ / "sweep.toml").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("loop.sample_period_s"), std::string::npos) << r.out;
}

// ---------------------------------------------------------------------------------------------
// The chapter 6.3 consensus configs (experiments/consensus/): Experiments 5, 2 and 3 of 6.3.2,
// run through `mast run --no-plot`, with their facts checked against the library.
#include "mast/dynamics/consensus/consensus_network.hpp"
#include "mast/dynamics/consensus/sampled_consensus.hpp"
#include "mast/dynamics/graphs/communication_graph.hpp"

namespace {

fs::path ch6_config(const std::string& name) {
  return fs::path(MAST_SOURCE_DIR) / "experiments" / "consensus" / (name + ".toml");
}

class Ch6Run : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("mast_ch6_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) +
            "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  nlohmann::json run(const fs::path& cfg, const std::string& name) {
    out_ = dir_ / name;
    const auto r = run_mast("run " + cfg.string() + " --out " + out_.string() + " --no-plot");
    EXPECT_EQ(r.code, 0) << r.out;
    return nlohmann::json::parse(slurp(out_ / "summary.json"));
  }
  // A copy of a shipped config with one text replaced; returns `mast validate`'s run.
  mast::testing::MastRun validate_edited(const std::string& name, const std::string& from,
                                         const std::string& to) {
    std::string text = slurp(ch6_config(name));
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    const fs::path p = dir_ / "bad.toml";
    std::ofstream(p) << text;
    return run_mast("validate " + p.string());
  }
  fs::path dir_, out_;
};

}  // namespace

TEST_F(Ch6Run, Experiment5CriticalExchangeRate) {
  const auto s = run(ch6_config("exchange_rate_study"), "exp5");
  const auto& o = s["outputs"];
  const double critical = o["critical_rate_hz"];
  // The thesis's observations bracket it: consensus at 0.3 Hz, none at 0.25 Hz.
  EXPECT_GT(critical, 0.25);
  EXPECT_LT(critical, 0.3);
  EXPECT_TRUE(o["verdicts_agree"]);
  EXPECT_TRUE(o["converges_above_critical"]);
  EXPECT_TRUE(o["fails_below_critical"]);
  // The library's radius on both sides of the critical period, for the config's graph.
  const auto L = mast::dynamics::interaction_matrix(
      mast::dynamics::graph_from_edges(3, {{0, 1}, {0, 2}, {1, 2}}), mast::dynamics::InteractionForm::centroid);
  const double h = o["critical_period_s"];
  EXPECT_LT(mast::dynamics::sampled_consensus_spectral_radius(L, 1.0, 0.999 * h), 1.0);
  EXPECT_GT(mast::dynamics::sampled_consensus_spectral_radius(L, 1.0, 1.001 * h), 1.0);
  int above = 0, below = 0;
  for (const auto& r : o["rates"]) {
    const double rho = r["spectral_radius"], rate = r["rate_hz"];
    EXPECT_NEAR(rho, mast::dynamics::sampled_consensus_spectral_radius(L, 1.0, 1.0 / rate), 1e-12);
    EXPECT_EQ(r["simulated"] == "converges", rho < 1) << rate << " Hz";
    EXPECT_EQ(r["predicted"], r["simulated"]) << rate << " Hz";
    EXPECT_EQ(r["simulated"], r["thesis"]) << rate << " Hz";
    (rate > critical ? above : below)++;
    if (rho > 1.2) {  // a diverging run grows by about rho per period
      const double measured = r["measured_rate_per_period"];
      EXPECT_NEAR(measured / rho, 1.0, 0.05) << rate << " Hz";
    }
  }
  EXPECT_GE(above, 1);
  EXPECT_GE(below, 1);
  EXPECT_NEAR(o["predicted_consensus_point_m"][0].get<double>(), 10.56, 1e-9);
  EXPECT_NEAR(o["predicted_consensus_point_m"][1].get<double>(), 0.04, 1e-9);
  EXPECT_TRUE(fs::exists(out_ / "exchange_rates.csv"));
  EXPECT_TRUE(fs::exists(out_ / "disagreement.csv"));
}

TEST_F(Ch6Run, Experiment2PredictedPointIsTheSimulatedLimit) {
  const auto s = run(ch6_config("static_graphs"), "exp2");
  const auto& cases = s["outputs"]["cases"];
  ASSERT_EQ(cases.size(), 2u);
  for (const auto& c : cases) {
    EXPECT_LT(c["max_distance_final_to_predicted_m"].get<double>(), 1e-6) << c["name"];
    for (const auto& p : c["simulated_final_m"]) {
      EXPECT_NEAR(p[0].get<double>(), c["predicted_consensus_point_m"][0].get<double>(), 1e-6);
      EXPECT_NEAR(p[1].get<double>(), c["predicted_consensus_point_m"][1].get<double>(), 1e-6);
    }
    EXPECT_TRUE(c["consensus_time_s"].is_number()) << c["name"];
  }
  // Centroid form: path weights (d_i + 1) / sum = (2, 3, 2) / 7 (errata 6, docs/errata.md);
  // complete: the mean.
  const auto& path = cases[0];
  EXPECT_NEAR(path["consensus_weights"][1].get<double>(), 3.0 / 7.0, 1e-12);
  EXPECT_NEAR(path["predicted_consensus_point_m"][0].get<double>(),
              (2 * 14.39 + 3 * 26.21 + 2 * 52.44) / 7.0, 1e-9);
  const auto& complete = cases[1];
  EXPECT_NEAR(complete["predicted_consensus_point_m"][0].get<double>(),
              complete["plain_mean_initial_m"][0].get<double>(), 1e-9);
}

TEST_F(Ch6Run, Experiment3SwitchingGraphAndCertificate) {
  const auto s = run(ch6_config("range_switching"), "exp3");
  const auto& o = s["outputs"];
  ASSERT_TRUE(o["completed"]);
  const auto times = o["switching_times_s"].get<std::vector<double>>();
  const auto dwell = o["dwell_times_s"].get<std::vector<double>>();
  ASSERT_GE(times.size(), 1u);
  for (std::size_t k = 1; k < times.size(); ++k) EXPECT_LT(times[k - 1], times[k]);
  EXPECT_EQ(dwell.size(), times.size() + 1);
  double sum = 0;
  for (double d : dwell) {
    EXPECT_GT(d, 0);
    sum += d;
  }
  EXPECT_NEAR(sum, o["t_final_s"].get<double>(), 1e-9);
  EXPECT_NEAR(sum, 40.0, 1e-9);
  // Fig. 6.12: the path 1-2-3 first, then the link 1-3 forms.
  const auto& g = o["graphs_visited"];
  ASSERT_GE(g.size(), 2u);
  EXPECT_EQ(g[0]["links"], "1-2 2-3");
  EXPECT_EQ(g[1]["links"], "1-2 1-3 2-3");
  EXPECT_EQ(o["switches"][0]["made"][0], (std::vector<int>{0, 2}));
  // The kink of Fig. 6.13: the predicted consensus point moves at the switch.
  EXPECT_GT(o["consensus_point_kinks"][0]["jump_m"].get<double>(), 0.1);
  EXPECT_LE(o["max_speed_mps"].get<double>(), 5.0 + 1e-9);
  EXPECT_LE(o["final_diameter_m"].get<double>(), 5.0);
  // Theorem 5 over the visited connected graphs.
  ASSERT_TRUE(o["certificate"].is_object());
  EXPECT_TRUE(o["certificate"]["dwell_time"].is_number());
  EXPECT_EQ(o["certificate"]["modes"].size(), 2u);
  EXPECT_TRUE(o["measured_dwell_respects_certificate"]);
  EXPECT_LE(o["certified_dwell_time_s"].get<double>(), o["morse_dwell_time_s"].get<double>());
}

TEST_F(Ch6Run, Experiment3WithoutSpeedLimitEndsAtTheLastPrediction) {
  // Without saturation Theorem 4's point of the last graph is invariant, so the run ends there.
  std::string text = slurp(ch6_config("range_switching"));
  const std::string from = "max_speed_mps = 5.0";
  ASSERT_NE(text.find(from), std::string::npos);
  text.erase(text.find(from), from.size());
  const fs::path p = dir_ / "unlimited.toml";
  std::ofstream(p) << text;
  const auto s = run(p, "unlimited");
  EXPECT_LT(s["outputs"]["final_minus_last_prediction_m"].get<double>(), 1e-3);
  EXPECT_GE(s["outputs"]["switching_times_s"].size(), 1u);
}

TEST_F(Ch6Run, BadConfigValuesNameFileLineAndKey) {
  auto r = validate_edited("exchange_rate_study", "damping_per_s = 1.0", "damping_per_s = -1.0");
  EXPECT_EQ(r.code, 2);
  const std::string shipped = slurp(ch6_config("exchange_rate_study"));
  const auto line = 1 + std::count(shipped.begin(), shipped.begin() + shipped.find("damping_per_s = 1.0"), '\n');
  EXPECT_NE(r.out.find("bad.toml:" + std::to_string(line) + ":"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("network.damping_per_s"), std::string::npos) << r.out;
  r = validate_edited("exchange_rate_study", "[3.0, 1.0, 0.3,", "[1.0, 3.0, 0.3,");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("exchange.rates_hz"), std::string::npos) << r.out;
  r = validate_edited("exchange_rate_study", "[1, 2]]   ", "[1, 5]]   ");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("network.edges"), std::string::npos) << r.out;
  r = validate_edited("static_graphs", "edges = [[0, 1], [1, 2]]", "edges = [[0, 1]]");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("case[0].edges"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("connected"), std::string::npos) << r.out;
  r = validate_edited("range_switching", "range_m = 50.0", "range_m = 0.0");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("bad.toml:21:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("switching.range_m"), std::string::npos) << r.out;
  r = validate_edited("range_switching", "final_m = [[6.84, -5.87], ", "final_m = [");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("thesis.final_m"), std::string::npos) << r.out;
}
