// Trajectory-data layer for traffic identification: the CSV schema with its
// file:line:column messages, velocity estimation and resampling, and the two readers of real
// data (Treiber's .FCdata, the Songdo drone CSV) on copies of the real files.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "mast/common/csv_table.hpp"
#include "mast/fitting/traffic_data/fcdata_reader.hpp"
#include "mast/fitting/traffic_data/songdo_reader.hpp"
#include "mast/fitting/traffic_data/trajectory_set.hpp"
#include "tests/support/error_of.hpp"

namespace mf = mast::fitting;
using mast::testing::error_of;

namespace {

// gtest-only substring check (the test target links GTest without gmock): on failure it
// prints the whole message and the part that is missing.
::testing::AssertionResult HasSubstr(const char* text_expr, const char* part_expr,
                                     const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << text_expr << " = \"" << text << "\" does not contain "
                                       << part_expr << " = \"" << part << "\"";
}

std::filesystem::path data_file(const std::string& name) {
  // The shipped copies of the real data (with their attribution) under experiments/traffic_fit/data.
  return std::filesystem::path(MAST_SOURCE_DIR) / "experiments" / "traffic_fit" / "data" / name;
}

std::string parse_error(const std::string& text) {
  return error_of([&] { mf::parse_trajectories(text, "traj.csv"); });
}

// Two vehicles with awkward decimals, class and sizes, velocities given.
mf::TrajectorySet two_vehicles() {
  mf::TrajectorySet set;
  set.source = "memory";
  for (int id : {3, 17}) {
    mf::VehicleTrajectory v;
    v.id = id;
    v.length = 4.1 + 0.1 * id;
    v.width = 1.7 + 0.01 * id;
    v.vehicle_class = id % 3;
    for (int k = 0; k < 7; ++k) {
      const double t = 0.1 * k + 1.0 / 3;
      v.t.push_back(t);
      v.x.push_back(1.75 + 0.01 * std::sin(t * id));
      v.y.push_back(id * 2.0 + 13.7 * t + 0.3 * t * t);
      v.vx.push_back(0.01 * id * std::cos(t * id));
      v.vy.push_back(13.7 + 0.6 * t);
    }
    set.vehicles.push_back(v);
  }
  return set;
}

void expect_same_vehicles(const mf::TrajectorySet& a, const mf::TrajectorySet& b) {
  ASSERT_EQ(a.vehicles.size(), b.vehicles.size());
  for (std::size_t i = 0; i < a.vehicles.size(); ++i) {
    const auto &u = a.vehicles[i], &v = b.vehicles[i];
    EXPECT_EQ(u.id, v.id);
    EXPECT_EQ(u.t, v.t);
    EXPECT_EQ(u.x, v.x);
    EXPECT_EQ(u.y, v.y);
    EXPECT_EQ(u.vx, v.vx);
    EXPECT_EQ(u.vy, v.vy);
    EXPECT_EQ(u.length, v.length);
    EXPECT_EQ(u.width, v.width);
    EXPECT_EQ(u.vehicle_class, v.vehicle_class);
  }
}

}  // namespace

TEST(TrajectorySet, RoundTripThroughCsvIsExact) {
  const auto set = two_vehicles();
  const auto csv = mf::to_table(set).to_csv();
  EXPECT_EQ(csv.rfind("id,t,x,y,vx,vy,length,width,class\n", 0), 0u);
  const auto back = mf::parse_trajectories(csv, "rt.csv");
  EXPECT_EQ(back.source, "rt.csv");
  expect_same_vehicles(set, back);
  // One row per sample after the header on line 1.
  EXPECT_EQ(back.vehicles[0].line.front(), 2u);
  EXPECT_EQ(back.vehicles[1].line.back(), 15u);
}

TEST(TrajectorySet, RowsOfVehiclesMayInterleaveAndOptionalColumnsDefault) {
  const auto set = mf::parse_trajectories(
      "y,t,id,x\n0,0,9,1\n0,0,2,2\n5,1,9,1\n6,1,2,2\n7,2,2,2.5\n", "mix.csv");
  ASSERT_EQ(set.vehicles.size(), 2u);
  EXPECT_EQ(set.vehicles[0].id, 2);  // ascending id
  EXPECT_EQ(set.vehicles[0].size(), 3u);
  EXPECT_EQ(set.vehicles[0].line, (std::vector<std::size_t>{3, 5, 6}));
  EXPECT_EQ(set.vehicles[1].y, (std::vector<double>{0, 5}));
  EXPECT_EQ(set.vehicles[1].length, 4.5);
  EXPECT_EQ(set.vehicles[1].width, 1.8);
  EXPECT_EQ(set.vehicles[1].vehicle_class, 0);
  EXPECT_TRUE(set.vehicles[1].vx.empty());
  EXPECT_TRUE(set.vehicles[1].vy.empty());
  EXPECT_EQ(set.vehicle(9).line.back(), 4u);
  EXPECT_THROW(set.vehicle(4), std::out_of_range);
  // Without velocities the table has no vx, vy columns and still reads back.
  const auto back = mf::parse_trajectories(mf::to_table(set).to_csv(), "mix2.csv");
  expect_same_vehicles(set, back);
}

TEST(TrajectorySet, PerVehicleConstantsTakeTheFirstRow) {
  const auto set = mf::parse_trajectories(
      "id,t,x,y,length,width,class\n1,0,0,0,4.2,1.7,2\n1,1,0,1,4.3,1.9,2\n", "jitter.csv");
  EXPECT_EQ(set.vehicles[0].length, 4.2);
  EXPECT_EQ(set.vehicles[0].width, 1.7);
  EXPECT_EQ(set.vehicles[0].vehicle_class, 2);
}

TEST(TrajectorySet, SingleSampleNamesFileLineAndColumn) {
  const auto m = parse_error("id,t,x,y\n1,0,0,0\n1,1,0,1\n2,0,3,0\n");
  EXPECT_PRED_FORMAT2(HasSubstr, m, "traj.csv:4:");
  EXPECT_PRED_FORMAT2(HasSubstr, m, "column 'id'");
  EXPECT_PRED_FORMAT2(HasSubstr, m, "vehicle 2 has a single sample");
}

TEST(TrajectorySet, TimeBackwardsNamesBothLinesAndValues) {
  const auto m = parse_error("id,t,x,y\n1,0,0,0\n2,0,0,0\n1,0.5,0,1\n2,1,0,1\n1,0.5,0,2\n");
  EXPECT_PRED_FORMAT2(HasSubstr, m, "traj.csv:6:");
  EXPECT_PRED_FORMAT2(HasSubstr, m, "column 't'");
  EXPECT_PRED_FORMAT2(HasSubstr, m, "0.5 s is not after 0.5 s on line 4");
  EXPECT_PRED_FORMAT2(HasSubstr, m, "vehicle 1");
  const auto m2 = parse_error("id,t,x,y\n1,2,0,0\n1,1.5,0,1\n");
  EXPECT_PRED_FORMAT2(HasSubstr, m2, "traj.csv:3: column 't': 1.5 s is not after 2 s on line 2");
}

TEST(TrajectorySet, MissingColumnNamesHeaderLineAndLists) {
  const auto m = parse_error("\nid,t,y,vy\n1,0,0,0\n1,1,1,1\n");
  EXPECT_PRED_FORMAT2(HasSubstr, m, "traj.csv:2:");
  EXPECT_PRED_FORMAT2(HasSubstr, m, "missing required column 'x'");
  EXPECT_PRED_FORMAT2(HasSubstr, m, "header: id, t, y, vy");
  EXPECT_PRED_FORMAT2(HasSubstr, m, "required: id, t, x, y");
  EXPECT_PRED_FORMAT2(HasSubstr, parse_error("id,t,x,y,x\n1,0,0,0,0\n"),
                      "traj.csv:1: column 'x' appears twice");
}

TEST(TrajectorySet, NanAndInfNameLineAndColumn) {
  EXPECT_PRED_FORMAT2(HasSubstr, parse_error("id,t,x,y\n1,0,0,0\n1,1,nan,1\n"),
                      "traj.csv:3: column 'x': value nan is not finite");
  EXPECT_PRED_FORMAT2(HasSubstr, parse_error("id,t,x,y,vy\n1,0,0,0,1\n1,1,0,1,1\n1,2,0,2,NaN\n"),
                      "traj.csv:4: column 'vy'");
  EXPECT_PRED_FORMAT2(HasSubstr, parse_error("id,t,x,y\n1,0,0,0\n1,inf,0,1\n"),
                      "traj.csv:3: column 't'");
  // Text that is not a number at all is CsvTable's message, with line and column.
  EXPECT_PRED_FORMAT2(HasSubstr, parse_error("id,t,x,y\n1,0,0,0\n1,1,0,abc\n"),
                      "traj.csv:3: column 'y': 'abc' is not a number");
}

TEST(TrajectorySet, NonPositiveSizeAndNonIntegerIdOrClass) {
  EXPECT_PRED_FORMAT2(HasSubstr, parse_error("id,t,x,y,width\n1,0,0,0,1.8\n1,1,0,1,0\n"),
                      "traj.csv:3: column 'width': 0 m is not > 0");
  EXPECT_PRED_FORMAT2(HasSubstr, parse_error("id,t,x,y,length\n1,0,0,0,-4\n1,1,0,1,4\n"),
                      "traj.csv:2: column 'length'");
  EXPECT_PRED_FORMAT2(HasSubstr, parse_error("id,t,x,y\n1.5,0,0,0\n1.5,1,0,1\n"),
                      "traj.csv:2: column 'id': 1.5 is not an integer");
  EXPECT_PRED_FORMAT2(HasSubstr, parse_error("id,t,x,y,class\n1,0,0,0,0\n1,1,0,1,-1\n"),
                      "traj.csv:3: column 'class'");
}

TEST(TrajectorySet, EstimateVelocitiesExactForConstantVelocity) {
  mf::TrajectorySet set;
  mf::VehicleTrajectory v;
  v.id = 1;
  v.t = {0, 0.1, 0.35, 0.4, 1.0};  // uneven steps
  for (double t : v.t) v.x.push_back(2 - 0.5 * t), v.y.push_back(3 + 12.5 * t);
  set.vehicles.push_back(v);
  mf::estimate_velocities(set);
  for (std::size_t i = 0; i < v.size(); ++i) {
    EXPECT_NEAR(set.vehicles[0].vx[i], -0.5, 1e-12) << i;
    EXPECT_NEAR(set.vehicles[0].vy[i], 12.5, 1e-12) << i;
  }
}

TEST(TrajectorySet, CentralDifferencesExactForConstantAccelerationInside) {
  mf::TrajectorySet set;
  mf::VehicleTrajectory v;
  v.id = 1;
  v.t = {0, 0.1, 0.3, 0.35, 0.6, 1.0};  // uneven steps
  const auto y = [](double t) { return 1 + 8 * t + 0.5 * 1.7 * t * t; };
  for (double t : v.t) v.x.push_back(0), v.y.push_back(y(t));
  set.vehicles.push_back(v);
  mf::estimate_velocities(set);
  const auto& e = set.vehicles[0];
  for (std::size_t i = 1; i + 1 < e.size(); ++i) EXPECT_NEAR(e.vy[i], 8 + 1.7 * e.t[i], 1e-12) << i;
  // One-sided at the ends: the mean velocity of the first and last step.
  EXPECT_NEAR(e.vy.front(), (y(0.1) - y(0)) / 0.1, 1e-12);
  EXPECT_NEAR(e.vy.back(), (y(1.0) - y(0.6)) / 0.4, 1e-12);
  // Given velocities are kept.
  set.vehicles[0].vy.assign(e.size(), 42.0);
  mf::estimate_velocities(set);
  EXPECT_EQ(set.vehicles[0].vy[2], 42.0);
}

TEST(TrajectorySet, ResampleLinearTrackExact) {
  mf::TrajectorySet set;
  set.source = "lin";
  set.road_width = 7;
  mf::VehicleTrajectory v;
  v.id = 5;
  v.t = {0.03, 0.21, 0.5, 0.77, 1.26};
  for (double t : v.t) v.x.push_back(1.5 + 0.2 * t), v.y.push_back(-4 + 9 * t);
  v.line = {2, 3, 4, 5, 6};
  set.vehicles.push_back(v);
  mf::VehicleTrajectory tiny;  // no grid point of 0.25 s inside [0.51, 0.74]: dropped
  tiny.id = 6;
  tiny.t = {0.51, 0.74};
  tiny.x = {0, 0};
  tiny.y = {0, 1};
  set.vehicles.push_back(tiny);
  const auto r = mf::resample(set, 0.25, 0.0);
  EXPECT_EQ(r.road_width, 7);
  ASSERT_EQ(r.vehicles.size(), 1u);
  const auto& w = r.vehicles[0];
  ASSERT_EQ(w.size(), 5u);  // 0.25, 0.5, 0.75, 1.0, 1.25
  for (std::size_t k = 0; k < w.size(); ++k) {
    const double t = 0.25 * static_cast<double>(k + 1);
    EXPECT_NEAR(w.t[k], t, 1e-15);
    EXPECT_NEAR(w.x[k], 1.5 + 0.2 * t, 1e-12);
    EXPECT_NEAR(w.y[k], -4 + 9 * t, 1e-12);
    EXPECT_NEAR(w.vy[k], 9, 1e-12);
    EXPECT_NEAR(w.vx[k], 0.2, 1e-12);
  }
  EXPECT_EQ(w.line[0], 3u);  // the sample at or before 0.25 s
  EXPECT_PRED_FORMAT2(HasSubstr, error_of([&] { mf::resample(set, 0.0); }), "dt = 0");
  EXPECT_PRED_FORMAT2(HasSubstr, error_of([&] { mf::resample(set, std::nan("")); }), "dt = nan");
}

TEST(FcdataReader, RealFileFollowerAndLeader) {
  const auto set = mf::read_fcdata(data_file("veh24.FCdata"));
  ASSERT_EQ(set.vehicles.size(), 2u);
  const auto& leader = set.vehicle(11);
  const auto& follower = set.vehicle(24);
  // 24.9 s to 86.1 s in 0.1 s steps; data starts on line 4 after three comment lines.
  ASSERT_EQ(follower.size(), 613u);
  ASSERT_EQ(leader.size(), 613u);
  EXPECT_EQ(follower.line.front(), 4u);
  EXPECT_EQ(follower.line.back(), 616u);
  for (std::size_t i = 0; i + 1 < follower.size(); ++i) {
    EXPECT_NEAR(follower.t[i + 1] - follower.t[i], 0.1, 1e-9) << i;
  }
  EXPECT_DOUBLE_EQ(follower.t.front(), 24.9);
  EXPECT_DOUBLE_EQ(follower.t.back(), 86.1);
  // Follower speed is the v column; lane 2 of 3.5 m lanes; road of 2 lanes.
  EXPECT_DOUBLE_EQ(follower.vy[0], 4.001);
  EXPECT_DOUBLE_EQ(follower.vy[1], 3.777);
  EXPECT_DOUBLE_EQ(follower.vy.back(), 8.444);
  EXPECT_DOUBLE_EQ(follower.x[0], 5.25);
  EXPECT_DOUBLE_EQ(set.road_width, 7.0);
  EXPECT_DOUBLE_EQ(follower.y[0], 50.309 - 4.5 / 2);
  EXPECT_EQ(leader.vehicle_class, 2);
  // gap = leader rear - follower front reproduces the file's gap column.
  const double gaps[] = {23.410, 23.504, 23.553};
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR((leader.y[i] - leader.length / 2) - (follower.y[i] + follower.length / 2), gaps[i],
                1e-9);
  }
  EXPECT_NEAR((leader.y.back() - leader.length / 2) - (follower.y.back() + follower.length / 2),
              6.257, 1e-9);
  // The leader's speed is estimated and plausible (a few m/s, as the follower's).
  EXPECT_EQ(leader.vy.size(), leader.size());
  EXPECT_NEAR(leader.vy[300], follower.vy[300], 3.0);
}

TEST(FcdataReader, LeaderChangeSplitsAndOptionsApply) {
  const std::string text =
      "# t pos v lane gap ID leadID leadCl\n"
      "0.0 10 5 1 20 7 3 2\n"
      "0.1 10.5 5 1 20 7 3 2\n"
      "0.2 11 5 2 15 7 9 3\n"
      "0.3 11.5 5 2 15 7 9 3\n";
  mf::FcdataOptions opt;
  opt.lanes = 3;
  opt.lane_width = 3.0;
  opt.follower_length = 4.0;
  opt.leader_length = 10.0;
  const auto set = mf::parse_fcdata(text, "x.FCdata", opt);
  ASSERT_EQ(set.vehicles.size(), 3u);
  EXPECT_EQ(set.vehicles[0].id, 3);
  EXPECT_EQ(set.vehicles[1].id, 7);
  EXPECT_EQ(set.vehicles[2].id, 9);
  EXPECT_EQ(set.vehicle(9).line, (std::vector<std::size_t>{4, 5}));
  EXPECT_DOUBLE_EQ(set.vehicle(9).y[0], 11 + 15 + 5.0);
  EXPECT_DOUBLE_EQ(set.vehicle(7).y[0], 10 - 2.0);
  EXPECT_DOUBLE_EQ(set.vehicle(7).x[2], 4.5);
  EXPECT_DOUBLE_EQ(set.road_width, 9.0);
  EXPECT_EQ(set.vehicle(9).vehicle_class, 3);
}

TEST(FcdataReader, ErrorsNameFileLineAndField) {
  const auto err = [](const std::string& text) {
    return error_of([&] { mf::parse_fcdata(text, "bad.FCdata"); });
  };
  EXPECT_PRED_FORMAT2(HasSubstr, err("#c\n0 1 2 1 5 7 3 2\n0.1 1 2 1 nan 7 3 2\n"),
                      "bad.FCdata:3: field 5 'gap[m]': value nan is not finite");
  EXPECT_PRED_FORMAT2(HasSubstr, err("0 1 2 1 5 7 3 2\n0.1 1 2 1 5 7 3\n"),
                      "bad.FCdata:2: 7 fields, expected 8");
  EXPECT_PRED_FORMAT2(HasSubstr, err("0 1 2 1 5 7 3 2\n0 1 2 1 5 7 3 2\n"),
                      "bad.FCdata:2: field 1 't[s]': 0 s is not after 0 s on line 1");
  EXPECT_PRED_FORMAT2(HasSubstr, err("0 1 2 1 5 7 3 2\n0.1 1 2 1.5 5 7 3 2\n"),
                      "bad.FCdata:2: field 4 'lane'");
  EXPECT_PRED_FORMAT2(HasSubstr, err("0 1 2 1 5 7 3 2\n0.1 1 2 1 5 8 3 2\n"),
                      "bad.FCdata:2: field 6 'ID'");
  EXPECT_PRED_FORMAT2(HasSubstr, err("0 1 2 1 5 7 3 2\n0.1 1 2 1 5 7 3 2\n0.2 1 2 1 5 7 4 2\n"),
                      "bad.FCdata:3: field 7 'leadID': leader 4 appears on this line only");
  EXPECT_PRED_FORMAT2(HasSubstr, err("0 1 2 1 x 7 3 2\n"),
                      "bad.FCdata:1: field 5 'gap[m]': 'x' is not a number");
}

TEST(SongdoReader, RealFileSection12) {
  mf::SongdoProjection proj;
  const auto set = mf::read_songdo(data_file("U_video_cut.csv"), {}, &proj);
  // Section 1_2 holds 32 vehicles, all on the same approach (14 of them for the whole 5 s).
  ASSERT_EQ(set.vehicles.size(), 32u);
  EXPECT_EQ(set.class_names.size(), 4u);
  EXPECT_GT(set.road_width, 10.0);
  EXPECT_LT(set.road_width, 30.0);
  int forward = 0, full = 0;
  for (const auto& v : set.vehicles) {
    double mean_vy = 0;
    for (double s : v.vy) mean_vy += s;
    mean_vy /= static_cast<double>(v.size());
    forward += mean_vy > 0;
    full += v.size() == 150;
    for (std::size_t i = 0; i < v.size(); ++i) {
      EXPECT_GE(v.x[i], 0.0) << v.id;
      EXPECT_LE(v.x[i], set.road_width) << v.id;
      EXPECT_GE(v.y[i], 0.0) << v.id;
    }
    EXPECT_GT(v.length, 0);
    EXPECT_GT(v.width, 0);
  }
  EXPECT_EQ(forward, 32);
  EXPECT_EQ(full, 14);
  // Vehicle 1 is on line 2 (frame 0) and in section 1_2 for all 150 frames at 29.97 Hz.
  const auto& v1 = set.vehicle(1);
  EXPECT_EQ(v1.line.front(), 2u);
  EXPECT_EQ(v1.size(), 150u);
  EXPECT_NEAR(v1.t.back(), 149 / 29.97, 1e-12);
  EXPECT_EQ(v1.length, 5.19);
  EXPECT_EQ(v1.width, 2.21);
  // The axis is a unit vector and the bus (65) and motorcycle (132) keep their classes.
  EXPECT_NEAR(std::hypot(proj.axis_x, proj.axis_y), 1.0, 1e-12);
  EXPECT_EQ(set.vehicle(65).vehicle_class, 1);
  EXPECT_EQ(set.vehicle(132).vehicle_class, 3);
  EXPECT_EQ(set.class_names[3], "motorcycle");
}

TEST(SongdoReader, SectionFilterAndErrors) {
  const std::string header =
      "Vehicle_ID,Timestamp,Frame_Number,Ortho_X,Ortho_Y,Local_X,Local_Y,Latitude,Longitude,"
      "Vehicle_Length,Vehicle_Width,Vehicle_Class,Vehicle_Speed,Vehicle_Acceleration,"
      "Road_Section,Lane_Number,Visibility\n";
  const auto row = [](int id, int frame, double x, double y, const std::string& w,
                      const std::string& sec) {
    return std::to_string(id) + ",2022-10-07 17:52:13.500," + std::to_string(frame) + ",0,0," +
           std::to_string(x) + "," + std::to_string(y) + ",0,0,5," + w + ",0,,," + sec + ",1,1\n";
  };
  const std::string good = header + row(1, 0, 0, 0, "2", "A") + row(1, 1, 10, 0, "2", "A") +
                           row(2, 0, 0, 3, "2", "A") + row(2, 1, 10, 3, "2", "A") +
                           row(2, 2, 20, 3, "2", "B") + row(3, 0, 5, 5, "2", "A");
  mf::SongdoOptions opt;
  opt.road_section = "A";
  opt.fps = 10;
  const auto set = mf::parse_songdo(good, "s.csv", opt);
  ASSERT_EQ(set.vehicles.size(), 2u);  // vehicle 3 has one sample in A: dropped
  EXPECT_EQ(set.vehicle(2).size(), 2u);
  EXPECT_DOUBLE_EQ(set.vehicle(2).t[1], 0.1);
  // Axis along +Local_X (motion), left normal +Local_Y: vehicle 2 (Local_Y = 3) is on the left.
  EXPECT_NEAR(set.vehicle(1).y[1], 10.0, 1e-12);
  EXPECT_NEAR(set.vehicle(1).vy[0], 100.0, 1e-9);
  EXPECT_NEAR(set.vehicle(2).x[0], 1.0 + 0.5, 1e-12);  // half width + margin
  EXPECT_NEAR(set.vehicle(1).x[0], 4.5, 1e-12);
  EXPECT_NEAR(set.road_width, 3 + 2 + 1, 1e-12);
  const auto err = [&](const std::string& text) {
    return error_of([&] { mf::parse_songdo(text, "s.csv", opt); });
  };
  EXPECT_PRED_FORMAT2(HasSubstr, err(header + row(1, 0, 0, 0, "0", "A")),
                      "s.csv:2: column 'Vehicle_Width': 0 m is not > 0");
  EXPECT_PRED_FORMAT2(HasSubstr,
                      err(header + row(1, 0, 0, 0, "2", "A") + row(1, 0, 1, 0, "2", "A")),
                      "s.csv:3: column 'Frame_Number': 0 is not after frame 0 on line 2");
  EXPECT_PRED_FORMAT2(HasSubstr, err(header + row(1, 0, 0, 0, "nan", "A")),
                      "s.csv:2: column 'Vehicle_Width': value nan is not finite");
  EXPECT_EQ(err(good), "<no exception>");  // sanity: good is good
  opt.road_section = "Z";
  EXPECT_PRED_FORMAT2(HasSubstr, err(good),
                      "s.csv:1: column 'Road_Section': no vehicle with 2 or more "
                      "samples in section 'Z' (sections: A, B)");
  EXPECT_PRED_FORMAT2(HasSubstr, err("Vehicle_ID,Frame_Number\n1,0\n"),
                      "s.csv:1: missing required column 'Local_X'");
}
