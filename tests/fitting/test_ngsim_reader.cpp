// The NGSIM reader on small files written here in the published layouts (the
// data.transportation.gov export with Location, and the original whitespace release without a
// header): feet to metres, front to centre, frames to seconds, the filters, and every
// malformed input rejected at its line.
#include <gtest/gtest.h>

#include <sstream>
#include <string>

#include "mast/fitting/traffic_data/ngsim_reader.hpp"
#include "mast/fitting/traffic_data/trajectory_set.hpp"
#include "tests/support/error_of.hpp"
#include "tests/support/has_substr.hpp"

namespace mf = mast::fitting;
using mast::testing::error_of;
using mast::testing::HasSubstr;

namespace {

const std::string kHeader =
    "Vehicle_ID,Frame_ID,Total_Frames,Global_Time,Local_X,Local_Y,Global_X,Global_Y,v_length,v_Width,"
    "v_Class,v_Vel,v_Acc,Lane_ID,O_Zone,D_Zone,Int_ID,Section_ID,Direction,Movement,Preceding,Following,"
    "Space_Headway,Time_Headway,Location\n";

// One row of the export; the columns the reader does not use hold plausible values.
std::string row(int id, int frame, double x_ft, double y_ft, double length_ft, double width_ft, int cls,
                const std::string& location) {
  std::ostringstream s;
  s << id << "," << frame << ",500," << 1118846980200LL + 100LL * frame << "," << x_ft << "," << y_ft
    << ",6451203.0,1873252.0," << length_ft << "," << width_ft << "," << cls << ",40.0,0.0,2,,,,,,,0,0,0.0,0.0,"
    << location << "\n";
  return s.str();
}

mf::TrajectorySet parse(const std::string& text, const mf::NgsimOptions& o = {}) {
  std::istringstream in(text);
  return mf::parse_ngsim(in, "ngsim.csv", o);
}

std::string error(const std::string& text, const mf::NgsimOptions& o = {}) {
  return error_of([&] { parse(text, o); });
}

}  // namespace

TEST(NgsimReader, FeetFrontAndFramesBecomeMetresCentreAndSeconds) {
  // Vehicle 5's rows out of order (the export is not sorted), another location in between.
  const std::string text = kHeader + row(5, 101, 6.0, 104.0, 15.0, 6.0, 2, "us-101") +
                           row(5, 100, 6.0, 100.0, 15.0, 6.0, 2, "us-101") +
                           row(7, 100, 20.0, 50.0, 40.0, 8.5, 3, "i-80") +
                           row(5, 102, 6.5, 108.5, 15.0, 6.0, 2, "us-101") +
                           row(9, 100, 18.0, 30.0, 30.0, 8.0, 3, "us-101") +
                           row(9, 101, 18.0, 33.0, 30.0, 8.0, 3, "us-101");
  mf::NgsimOptions o;
  o.location = "us-101";
  const auto set = parse(text, o);
  ASSERT_EQ(set.vehicles.size(), 2u);
  const auto& v = set.vehicle(5);
  EXPECT_EQ(v.t, (std::vector<double>{100 / 10.0, 101 / 10.0, 102 / 10.0}));
  EXPECT_DOUBLE_EQ(v.y[0], (100.0 - 15.0 / 2) * 0.3048);
  EXPECT_DOUBLE_EQ(v.y[1], (104.0 - 15.0 / 2) * 0.3048);
  EXPECT_DOUBLE_EQ(v.y[2], (108.5 - 15.0 / 2) * 0.3048);
  EXPECT_DOUBLE_EQ(v.x[2], 6.5 * 0.3048);
  EXPECT_DOUBLE_EQ(v.length, 15.0 * 0.3048);
  EXPECT_DOUBLE_EQ(v.width, 6.0 * 0.3048);
  EXPECT_EQ(v.vehicle_class, 2);
  EXPECT_EQ(set.class_names[2], "car");
  EXPECT_EQ(v.line, (std::vector<std::size_t>{3, 2, 5}));  // sorted by frame, lines kept
  // Central difference inside: (y2 - y0) / (t2 - t0).
  EXPECT_NEAR(v.vy[1], (108.5 - 100.0) * 0.3048 / 0.2, 1e-12);
  EXPECT_DOUBLE_EQ(set.vehicle(9).y[1], (33.0 - 30.0 / 2) * 0.3048);
  EXPECT_EQ(set.road_width, 0.0);
  // Round trip through mast's CSV.
  const auto back = mf::parse_trajectories(mf::to_table(set).to_csv(), "back.csv");
  ASSERT_EQ(back.vehicles.size(), set.vehicles.size());
  for (std::size_t i = 0; i < set.vehicles.size(); ++i) {
    EXPECT_EQ(back.vehicles[i].y, set.vehicles[i].y);
    EXPECT_EQ(back.vehicles[i].vy, set.vehicles[i].vy);
    EXPECT_EQ(back.vehicles[i].length, set.vehicles[i].length);
  }
}

TEST(NgsimReader, TimeRangeAndClassesFilterRows) {
  std::string text = kHeader;
  for (int f = 0; f < 10; ++f) text += row(1, 200 + f, 5.0, 10.0 * f, 14.0, 6.0, 2, "us-101");
  for (int f = 0; f < 10; ++f) text += row(2, 200 + f, 17.0, 10.0 * f, 45.0, 8.0, 3, "us-101");
  mf::NgsimOptions o;
  o.t_min = 20.25, o.t_max = 20.6;
  auto set = parse(text, o);
  ASSERT_EQ(set.vehicles.size(), 2u);
  EXPECT_EQ(set.vehicles[0].t, (std::vector<double>{203 / 10.0, 204 / 10.0, 205 / 10.0, 206 / 10.0}));
  o.vehicle_classes = {3};
  set = parse(text, o);
  ASSERT_EQ(set.vehicles.size(), 1u);
  EXPECT_EQ(set.vehicles[0].id, 2);
  o.frame_rate = 20;  // t = frame / 20: frames 405-412 fall in [20.25, 20.6]; none here
  EXPECT_PRED_FORMAT2(HasSubstr, error(text, o), "ngsim.csv:1: no vehicle with 2 or more samples with t in [20.25, 20.6] s and classes 3");
}

TEST(NgsimReader, OriginalWhitespaceFileWithoutHeader) {
  // Vehicle_ID Frame_ID Total_Frames Global_Time Local_X Local_Y Global_X Global_Y v_Length
  // v_Width v_Class v_Vel v_Acc Lane_ID Preceding Following Space_Headway Time_Headway
  const std::string text =
      "   2   13  437 1118846980200   16.467   35.381 6451137.641 1873344.962  14.5   4.9 2  40.00  0.00 2 0 13  0.00  0.00\n"
      "   2   14  437 1118846980300   16.447   39.381 6451140.329 1873342.000  14.5   4.9 2  40.00  0.00 2 0 13  0.00  0.00\n";
  const auto set = parse(text);
  ASSERT_EQ(set.vehicles.size(), 1u);
  EXPECT_DOUBLE_EQ(set.vehicles[0].y[1], (39.381 - 14.5 / 2) * 0.3048);
  EXPECT_DOUBLE_EQ(set.vehicles[0].x[0], 16.467 * 0.3048);
  EXPECT_EQ(set.vehicles[0].t, (std::vector<double>{13 / 10.0, 14 / 10.0}));
  // A whitespace file with a header and v_Length spelled with a capital L.
  const auto with_header = parse(
      "Vehicle_ID Frame_ID Local_X Local_Y v_Length v_Width v_Class\n2 13 16.467 35.381 14.5 4.9 2\n2 14 16.447 39.381 14.5 4.9 2\n");
  EXPECT_EQ(with_header.vehicles[0].y, set.vehicles[0].y);
}

TEST(NgsimReader, MalformedInputNamesLineAndColumn) {
  const std::string good = kHeader + row(5, 100, 6.0, 100.0, 15.0, 6.0, 2, "us-101") +
                           row(5, 101, 6.0, 104.0, 15.0, 6.0, 2, "us-101");
  // Missing column: the header line, the header and the required columns listed.
  std::string no_y = good;
  no_y.replace(no_y.find("Local_Y"), 7, "Local_Z");
  EXPECT_PRED_FORMAT2(HasSubstr, error(no_y), "ngsim.csv:1: missing required column 'Local_Y' (header: Vehicle_ID, Frame_ID");
  // Non-numeric field.
  std::string bad = good + row(5, 102, 6.0, 108.0, 15.0, 6.0, 2, "us-101");
  bad.replace(bad.rfind(",6,108,"), 7, ",abc,108,");
  EXPECT_PRED_FORMAT2(HasSubstr, error(bad), "ngsim.csv:4: column 'Local_X': 'abc' is not a number");
  // Duplicate (Vehicle_ID, Frame_ID): both lines.
  EXPECT_PRED_FORMAT2(HasSubstr, error(good + row(5, 100, 6.0, 101.0, 15.0, 6.0, 2, "us-101")),
                      "ngsim.csv:4: column 'Frame_ID': vehicle 5 has frame 100 twice, on lines 2 and 4");
  // Unknown location: the ones present listed; several without the option.
  const std::string two = good + row(8, 100, 6.0, 10.0, 15.0, 6.0, 2, "i-80") + row(8, 101, 6.0, 14.0, 15.0, 6.0, 2, "i-80");
  mf::NgsimOptions o;
  o.location = "peachtree";
  EXPECT_PRED_FORMAT2(HasSubstr, error(two, o), "ngsim.csv:1: column 'Location': no row of location 'peachtree' (locations: i-80, us-101)");
  EXPECT_PRED_FORMAT2(HasSubstr, error(two), "ngsim.csv:1: column 'Location': rows of 2 locations (i-80, us-101)");
  o.location = "i-80";
  EXPECT_EQ(parse(two, o).vehicles.at(0).id, 8);
  // No Location column to select from.
  EXPECT_PRED_FORMAT2(HasSubstr, error("Vehicle_ID,Frame_ID,Local_X,Local_Y,v_length,v_Width,v_Class\n1,1,1,1,1,1,1\n", o),
                      "ngsim.csv:1: no column 'Location' to select location 'i-80'");
  // Non-positive length, non-integer frame, wrong field count, non-finite value.
  EXPECT_PRED_FORMAT2(HasSubstr, error(good + row(5, 102, 6.0, 108.0, 0.0, 6.0, 2, "us-101")),
                      "ngsim.csv:4: column 'v_length': 0 ft is not > 0");
  std::string frac = good;
  frac.replace(frac.find("5,101,"), 6, "5,101.5,");
  EXPECT_PRED_FORMAT2(HasSubstr, error(frac), "ngsim.csv:3: column 'Frame_ID': 101.5 is not an integer >= 0");
  EXPECT_PRED_FORMAT2(HasSubstr, error(good + "5,102,500\n"), "ngsim.csv:4: 3 fields, header has 25");
  std::string inf = good;
  inf.replace(inf.find(",104,"), 5, ",inf,");
  EXPECT_PRED_FORMAT2(HasSubstr, error(inf), "ngsim.csv:3: column 'Local_Y': value inf is not finite");
  // Bad options.
  mf::NgsimOptions r;
  r.frame_rate = 0;
  EXPECT_PRED_FORMAT2(HasSubstr, error(good, r), "ngsim.csv: NGSIM option frame_rate = 0 Hz must be finite and > 0");
  r = {};
  r.t_min = 5, r.t_max = 1;
  EXPECT_PRED_FORMAT2(HasSubstr, error(good, r), "need t_min <= t_max");
  EXPECT_PRED_FORMAT2(HasSubstr, error(""), "ngsim.csv: empty file");
}
