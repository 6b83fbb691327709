// The shipped protocol configs (experiments/protocol/) through the `mast`
// program: each runs, writes its tables and figures, and its numbers say what the thesis says
// (Table 6.1's times, Fig. 6.6's kept slot, Fig. 6.7's slots, Tables 6.2-6.3's efficiencies,
// the 15 s rule against drift); bad configs fail naming file, line and key.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "tests/support/run_mast.hpp"
#include "tests/support/shipped_config_run.hpp"
#include "tests/support/text_file.hpp"

namespace fs = std::filesystem;
using mast::testing::run_mast;
using mast::testing::slurp;

namespace {

fs::path config(const std::string& name) { return mast::testing::shipped_config("protocol", name); }

class ProtocolRun : public mast::testing::ShippedConfigRun {
 protected:
  nlohmann::json outputs(const fs::path& cfg, const std::vector<std::string>& files) {
    return run(cfg, files)["outputs"];
  }
};

TEST_F(ProtocolRun, SetupMatchesTableSixOne) {
  const auto o = outputs(config("setup"), {"setup_packets.csv", "setup_runs.csv", "setup.md", "setup.png"});
  EXPECT_NEAR(o["setup_time_s"]["mean"].get<double>(), o["thesis_setup_time_s"].get<double>(), 0.03);
  EXPECT_LT(o["max_sync_error_s"].get<double>(), 2e-3);
  EXPECT_LT(o["all_nodes_sending_s"]["max"].get<double>(), o["setup_time_s"]["max"].get<double>() + 0.5);
}

TEST_F(ProtocolRun, TimelineHasEveryNodeInItsSlot) {
  const auto o = outputs(config("timeline"), {"timeline.csv", "timeline.md", "timeline.png"});
  EXPECT_EQ(o["data_packets"], 54);
  EXPECT_EQ(o["outside_slot"], 0);
  EXPECT_EQ(o["collided_receptions"], 0);
  EXPECT_LT(o["worst_slot_error_s"].get<double>(), o["guard_s"].get<double>());
}

TEST_F(ProtocolRun, LinkBreakKeepsNodeThreeInItsSlot) {
  const auto o = outputs(config("link_break"), {"link_break.csv", "link_break.md", "link_break.png"});
  EXPECT_GT(o["frames_after_break"].get<long>(), 100);
  EXPECT_EQ(o["frames_sent"], o["frames_after_break"]);
  EXPECT_EQ(o["frames_derived"], o["frames_after_break"]);
  EXPECT_EQ(o["reference_packets_heard_after_break"], 0);
  EXPECT_EQ(o["collided_receptions"], 0);
}

TEST_F(ProtocolRun, CompleteLossStopsAfterFifteenSecondsAndCollidesPastTheDriftBound) {
  const auto o = outputs(config("complete_loss"), {"complete_loss.csv", "slot_error.csv", "slot_error.png"});
  EXPECT_TRUE(o["all_agree"].get<bool>());
  EXPECT_NEAR(o["drift_bound_ppm"].get<double>(), 18.264e-3 / 15 * 1e6, 1.0);
  bool some_collide = false, some_do_not = false;
  for (const auto& d : o["drifts"]) {
    EXPECT_LE(d["last_sent_after_loss_s"].get<double>(), 15.0 + 0.32);
    EXPECT_GT(d["sent_after_return"].get<long>(), 0);
    (d["collides"].get<bool>() ? some_collide : some_do_not) = true;
  }
  EXPECT_TRUE(some_collide);
  EXPECT_TRUE(some_do_not);
}

TEST_F(ProtocolRun, EfficiencyFollowsTheChannelAndKeepsEverySlot) {
  const auto o = outputs(config("efficiency"), {"efficiency.csv", "efficiency_runs.csv", "efficiency.md", "efficiency.png"});
  EXPECT_EQ(o["collided_receptions"], 0);
  EXPECT_TRUE(o["outages_within_bound"].get<bool>());
  EXPECT_EQ(o["all_runs"]["runs"], 18);
  for (const auto& s : o["scenarios"]) {
    EXPECT_EQ(s["eta_t"].get<double>(), 1.0) << s["name"];  // every node keeps its slot
    // Reception efficiency is 1 - the channel's loss, within the spread of 300 s runs.
    EXPECT_NEAR(s["eta_r"].get<double>(), 1 - s["channel_loss"].get<double>(), 0.006) << s["name"];
    EXPECT_LE(s["worst_outage_s"].get<double>(), s["outage_bound_s"].get<double>()) << s["name"];
  }
}

TEST_F(ProtocolRun, TdmaOutagesStayBoundedWhileCsmaOutagesGrowWithLoad) {
  const auto o = outputs(config("tdma_vs_csma"), {"comparison.csv", "outage_distribution.csv", "comparison.md",
                                              "outages.png", "outage_distribution.png"});
  EXPECT_TRUE(o["tdma_within_bound"].get<bool>());
  EXPECT_EQ(o["tdma_collided_receptions"], 0);
  EXPECT_TRUE(o["csma_worst_outage_grows_with_load"].get<bool>());
  double tdma_largest = 0, csma_largest = 0;
  for (const auto& r : o["rows"]) {
    if (r["protocol"] == "TDMA") {
      // Lossless: the worst gap is one frame (plus the slot errors).
      EXPECT_NEAR(r["worst_outage_s"].get<double>(), r["frame_s"].get<double>(), 2e-3) << r["agents"];
      tdma_largest = std::max(tdma_largest, r["worst_outage_s"].get<double>());
    } else if (r["protocol"] == "CSMA/CA") {
      csma_largest = std::max(csma_largest, r["worst_outage_s"].get<double>());
    }
  }
  EXPECT_GT(csma_largest, 2 * tdma_largest);  // at 100 agents and 10 Hz CSMA/CA saturates
}

TEST_F(ProtocolRun, ConsensusOverEveryNetworkAndTdmaPaysItsSetupTime) {
  const auto o = outputs(config("consensus_over_protocol"), {"consensus_over_protocol.csv", "disagreement.csv",
                                                         "consensus_over_protocol.md", "disagreement.png"});
  EXPECT_TRUE(o["tdma_reaches_consensus_in_every_run"].get<bool>());
  std::map<std::string, double> t;
  for (const auto& c : o["cases"]) {
    EXPECT_EQ(c["runs_reaching_consensus"], 3) << c["name"];
    t[c["name"].get<std::string>()] = c["time_to_consensus_s"].get<double>();
  }
  // The same exchange rate, but TDMA's first data packet comes after its ~3.1 s setup.
  const double delay = t.at("TDMA, lossless") - t.at("ideal exchange every 0.32 s (TDMA's rate)");
  EXPECT_GT(delay, 2.5);
  EXPECT_LT(delay, 4.0);
}

TEST_F(ProtocolRun, ABadLossProbabilityNamesFileLineAndKey) {
  std::string text = slurp(config("efficiency"));
  const std::string from = "good_to_bad = 0.0136";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(), "good_to_bad = 1.5");
  const fs::path bad = dir_ / "bad.toml";
  std::ofstream(bad) << text;
  const auto r = run_mast("run " + bad.string() + " --out " + (dir_ / "x").string());
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.out.find("bad.toml:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("good_to_bad"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("1.5"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir_ / "x"));
}

}  // namespace
