// `mast traffic-scale` on one rank and under `mpirun -n 2` and `-n 3` (the road cut into
// segments, lane_less_segments.hpp, over MPI): the same trajectories to the last digit (written
// with 17 significant digits), the same switches and overlaps, and each rank's segment, halo
// and traffic in the summary.
#include <gtest/gtest.h>

#include <cstdlib>
#include <nlohmann/json.hpp>

#include "tests/support/has_substr.hpp"
#include "tests/support/run_mast.hpp"
#include "tests/support/scratch_directory.hpp"
#include "tests/support/text_file.hpp"

using mast::testing::slurp;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

int shell(const std::string& cmd) {
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// 1,500 vehicles on 3 km for 25 s: the graphs switch, footprints overlap (about 21,700 events)
// and vehicles cross the cuts, which move with the traffic, on 2 and on 3 ranks.
const std::string kCase = " traffic-scale --vehicles 1500 --duration 25 --output-interval 5";

}  // namespace

TEST(TrafficScaleCommand, TwoAndThreeMpiRanksWriteTheOneRankTrajectories) {
  mast::testing::ScratchDirectory d;
  const std::string mast = std::string(MAST_BINARY);
  const fs::path one = d.path() / "one";
  ASSERT_EQ(shell(mast + kCase + " --threads 2 --out " + one.string() + " > " + (d.path() / "one.log").string() + " 2>&1"), 0)
      << slurp(d.path() / "one.log");
  const std::string trajectories = slurp(one / "trajectories.csv");
  EXPECT_EQ(std::count(trajectories.begin(), trajectories.end(), '\n'), 1 + 6 * 1500);  // t = 0, 5, ..., 25
  const json a = json::parse(slurp(one / "summary.json"))["outputs"];
  EXPECT_EQ(a["ranks"], 1);
  EXPECT_GT(a["graph_switches"].get<int>(), 0);
  EXPECT_GT(a["overlap_events"].get<int>(), 0);
  for (int ranks : {2, 3}) {
    SCOPED_TRACE(std::to_string(ranks) + " ranks");
    const fs::path out = d.path() / ("mpi" + std::to_string(ranks));
    const fs::path log = d.path() / ("mpi" + std::to_string(ranks) + ".log");
    // As the sweep's test: Open MPI refuses root unless told, and the ranks' leak checks stay
    // off under the sanitizer (Open MPI's plugins are unloaded at MPI_Finalize).
    ASSERT_EQ(shell("OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 "
                    "ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0 mpirun --oversubscribe -n " +
                    std::to_string(ranks) + " " + mast + kCase + " --out " + out.string() + " > " + log.string() + " 2>&1"),
              0)
        << slurp(log);
    EXPECT_PRED_FORMAT2(mast::testing::HasSubstr, slurp(log), "on " + std::to_string(ranks) + " rank(s)");
    EXPECT_EQ(slurp(out / "trajectories.csv"), trajectories);
    const json b = json::parse(slurp(out / "summary.json"))["outputs"];
    EXPECT_EQ(b["ranks"], ranks);
    for (const char* key : {"graph_updates", "vehicle_updates", "graph_switches", "max_off_road_m", "overlap_events",
                            "overlap_instants_checked", "first_overlap_t_s", "first_overlap_pair", "max_penetration_depth_m",
                            "max_penetration_pair", "min_separation_m", "min_separation_pair"})
      EXPECT_EQ(a[key], b[key]) << key;
    ASSERT_EQ(b["per_rank"].size(), static_cast<std::size_t>(ranks));
    long vehicles = 0, migrated = 0;
    for (const json& r : b["per_rank"]) {
      vehicles += r["vehicles_end"].get<long>();
      migrated += r["migrated_in"].get<long>();
      EXPECT_GT(r["halo_vehicles_per_update"].get<double>(), 0);
      EXPECT_GT(r["bytes_sent_per_update"].get<double>(), 0);
      EXPECT_GE(r["layer_rounds_per_update"].get<double>(), 1);
    }
    EXPECT_EQ(vehicles, 1500);
    EXPECT_GT(migrated, 0);  // vehicles crossed the cuts
  }
}

TEST(TrafficScaleCommand, AnUnwritableFolderStopsEveryRankBeforeTheRun) {
  // Only rank 0 writes; the others must not wait for it in the first exchange (timeout: a hang
  // fails the test instead of the CI job).
  mast::testing::ScratchDirectory d;
  const fs::path blocker = d.write("file", "a file, not a folder");
  const fs::path log = d.path() / "mpi.log";
  const int code = shell("OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 "
                         "ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0 timeout 120 mpirun --oversubscribe -n 2 " +
                         std::string(MAST_BINARY) + " traffic-scale --vehicles 600 --duration 1 --out " +
                         (blocker / "out").string() + " > " + log.string() + " 2>&1");
  EXPECT_NE(code, 0) << slurp(log);
  EXPECT_NE(code, 124) << "timed out: " << slurp(log);
  EXPECT_PRED_FORMAT2(mast::testing::HasSubstr, slurp(log), "cannot create the output folder");
}

TEST(TrafficScaleCommand, BadInputIsRefusedBeforeTheRun) {
  const auto interval = mast::testing::run_mast("traffic-scale --vehicles 100 --output-interval 0.15 --out /nonexistent/x");
  EXPECT_EQ(interval.code, 2) << interval.out;
  EXPECT_PRED_FORMAT2(mast::testing::HasSubstr, interval.out, "output_interval = 0.15 s must be a positive multiple of step");
  const auto vehicles = mast::testing::run_mast("traffic-scale --vehicles 0");
  EXPECT_EQ(vehicles.code, 2) << vehicles.out;
  EXPECT_PRED_FORMAT2(mast::testing::HasSubstr, vehicles.out, "--vehicles");
}
