// Flight-log reader for k_theta identification: schema checks with file:line messages, an exact
// round trip through CsvTable's writer, and a file as a logger would write it.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "mast/common/csv_table.hpp"
#include "mast/fitting/data/flight_log.hpp"
#include "tests/support/error_of.hpp"

namespace mf = mast::fitting;

namespace {

using mast::testing::error_of;

// Expects parse_flight_log(text) to fail with a message that contains every part.
void expect_error(const std::string& text, std::initializer_list<std::string> parts) {
  const std::string m = error_of([&] { mf::parse_flight_log(text, "log.csv"); });
  for (const auto& p : parts)
    EXPECT_NE(m.find(p), std::string::npos) << "want '" << p << "' in: " << m;
}

const std::string kHeader = "t,x,y,pitch_cmd,roll_cmd\n";

// A bang-bang pitch manoeuvre at the thesis's k_theta (errata 12 of docs/errata.md: 0.1375 m/s^2
// per degree), sampled at 100 Hz, with awkward decimals so the round trip has something to lose.
mf::FlightLog synthetic_log(int n) {
  const double k_theta = 0.1375 * 180 / 3.141592653589793;  // m/s^2 per rad
  const double beta = 7 * 3.141592653589793 / 180;          // 7 deg pitch limit, rad
  mf::FlightLog log;
  log.source = "synthetic";
  log.t.resize(n), log.x.resize(n), log.y.resize(n), log.pitch_cmd.resize(n),
      log.roll_cmd.resize(n);
  for (int i = 0; i < n; ++i) {
    const double t = 0.01 * i + 1e-7 / 3;
    log.t(i) = t;
    log.pitch_cmd(i) = t < 0.5 ? beta : -beta;
    log.roll_cmd(i) = -beta / 3;
    log.x(i) = 0.5 * k_theta * beta * t * t - 1.0 / 7;
    log.y(i) = -0.5 * k_theta * beta / 3 * t * t + 2.0 / 3;
  }
  return log;
}

}  // namespace

TEST(FlightLog, RoundTripsThroughCsvTableWriterExactly) {
  const mf::FlightLog log = synthetic_log(137);
  const std::string csv = mf::to_table(log).to_csv();
  EXPECT_EQ(csv.substr(0, kHeader.size()), kHeader);
  const mf::FlightLog back = mf::parse_flight_log(csv, "mem.csv");
  ASSERT_EQ(back.size(), log.size());
  EXPECT_EQ(back.t, log.t);
  EXPECT_EQ(back.x, log.x);
  EXPECT_EQ(back.y, log.y);
  EXPECT_EQ(back.pitch_cmd, log.pitch_cmd);
  EXPECT_EQ(back.roll_cmd, log.roll_cmd);
  EXPECT_EQ(back.source, "mem.csv");
  EXPECT_EQ(back.line.front(), 2u);
  EXPECT_EQ(back.line.back(), 138u);

  // And through a file on disk.
  const auto path = std::filesystem::path(::testing::TempDir()) / "mast_flight_log_roundtrip.csv";
  std::ofstream(path, std::ios::binary) << csv;
  const mf::FlightLog from_file = mf::read_flight_log(path);
  EXPECT_EQ(from_file.x, log.x);
  EXPECT_EQ(from_file.source, path.string());
  std::filesystem::remove(path);
}

TEST(FlightLog, ReadsALoggerFileWithExtraColumnsInAnotherOrder) {
  // As an onboard logger writes it: CRLF, extra channels, columns in its own order, spaces,
  // a blank line mid-file, no trailing newline.
  const std::string text =
      "stamp_us, roll_cmd ,z,t,yaw,pitch_cmd,y,x,vbat\r\n"
      "1702459200000000,0.0122,1.002,0.00,0.0,0.1222,0.000,0.000,4.11\r\n"
      "1702459200010000,0.0122,1.001,0.01,0.0,0.1222,0.0001,0.0005,4.11\r\n"
      "\r\n"
      "1702459200020000,-0.0122,0.999,0.02,0.001,-0.1222,0.0003,0.0019,4.10\r\n"
      "1702459200030000,-0.0122,1.000,0.03,-0.001,-0.1222,0.0006,0.0043,4.10";
  const mf::FlightLog log = mf::parse_flight_log(text, "flight_07.csv");
  ASSERT_EQ(log.size(), 4);
  EXPECT_EQ(log.t, (Eigen::Vector4d() << 0.00, 0.01, 0.02, 0.03).finished());
  EXPECT_EQ(log.x, (Eigen::Vector4d() << 0.000, 0.0005, 0.0019, 0.0043).finished());
  EXPECT_EQ(log.y, (Eigen::Vector4d() << 0.000, 0.0001, 0.0003, 0.0006).finished());
  EXPECT_EQ(log.pitch_cmd, (Eigen::Vector4d() << 0.1222, 0.1222, -0.1222, -0.1222).finished());
  EXPECT_EQ(log.roll_cmd, (Eigen::Vector4d() << 0.0122, 0.0122, -0.0122, -0.0122).finished());
  EXPECT_EQ(log.line, (std::vector<std::size_t>{2, 3, 5, 6}));  // the blank line 4 is skipped
}

TEST(FlightLog, MissingColumnIsNamedOnTheHeaderLine) {
  expect_error("t,x,y,roll_cmd\n0,0,0,0\n1,0,0,0\n2,0,0,0\n",
               {"log.csv:1: missing required column 'pitch_cmd'", "header: t, x, y, roll_cmd",
                "required: t, x, y, pitch_cmd, roll_cmd"});
  // The header is wherever the first non-blank line is.
  expect_error("\n\nt,x,pitch_cmd,roll_cmd\n0,0,0,0\n", {"log.csv:3: missing required column 'y'"});
  // Names are exact: 'X' is not 'x'.
  expect_error("t,X,y,pitch_cmd,roll_cmd\n0,0,0,0,0\n", {"log.csv:1: missing required column 'x'"});
  expect_error("t,x,y,pitch_cmd,roll_cmd,t\n0,0,0,0,0,0\n",
               {"log.csv:1: column 't' appears twice (fields 1 and 6)"});
}

TEST(FlightLog, WrongFieldCountNamesTheLine) {
  expect_error(kHeader + "0,0,0,0,0\n0.1,0,0,0\n0.2,0,0,0,0\n",
               {"log.csv:3: 4 fields, header has 5"});
  expect_error(kHeader + "0,0,0,0,0\n0.1,0,0,0,0\n\n0.2,0,0,0,0,9\n",
               {"log.csv:5: 6 fields, header has 5"});
}

TEST(FlightLog, NonNumericFieldNamesLineColumnAndText) {
  expect_error(kHeader + "0,0,0,0,0\n0.1,abc,0,0,0\n0.2,0,0,0,0\n",
               {"log.csv:3: column 'x': 'abc' is not a number"});
  expect_error(kHeader + "0,0,0,0,0\n0.1,0,0,,0\n0.2,0,0,0,0\n",
               {"log.csv:3: column 'pitch_cmd': '' is not a number"});
  expect_error(kHeader + "0,0,0,0,0\n0.1,0,0,0,0\n0.2,0,0,0,0.1rad\n",
               {"log.csv:4: column 'roll_cmd': '0.1rad' is not a number"});
}

TEST(FlightLog, NanAndInfinityNameLineColumnAndValue) {
  expect_error(kHeader + "0,0,0,0,0\n0.1,0,nan,0,0\n0.2,0,0,0,0\n",
               {"log.csv:3: column 'y': value nan is not finite"});
  expect_error(kHeader + "0,0,0,0,0\n0.1,0,0,0,0\n0.2,inf,0,0,0\n",
               {"log.csv:4: column 'x': value inf is not finite"});
  expect_error(kHeader + "0,0,0,0,0\n0.1,0,0,0,0\n0.2,0,0,0,-infinity\n",
               {"log.csv:4: column 'roll_cmd': value -inf is not finite"});
  expect_error(kHeader + "NaN,0,0,0,0\n0.1,0,0,0,0\n0.2,0,0,0,0\n",
               {"log.csv:2: column 't': value nan is not finite"});
  // A NaN in an ignored column is not the log's business.
  EXPECT_NO_THROW(
      mf::parse_flight_log("t,x,y,pitch_cmd,roll_cmd,temp\n0,0,0,0,0,nan\n"
                           "0.1,0,0,0,0,nan\n0.2,0,0,0,0,nan\n",
                           "log.csv"));
}

TEST(FlightLog, TimeMustStrictlyIncrease) {
  expect_error(
      kHeader + "0,0,0,0,0\n0.1,0,0,0,0\n0.1,0,0,0,0\n0.3,0,0,0,0\n",
      {"log.csv:4: column 't': 0.1 s is not after 0.1 s on line 3", "strictly increasing"});
  expect_error(kHeader + "0,0,0,0,0\n0.2,0,0,0,0\n\n0.15,0,0,0,0\n",
               {"log.csv:5: column 't': 0.15 s is not after 0.2 s on line 3"});
}

TEST(FlightLog, NeedsThreeSamples) {
  expect_error(kHeader + "0,0,0,0,0\n0.1,0,0,0,0\n",
               {"log.csv:3: flight log ends with 2 samples; at least 3"});
  expect_error(kHeader, {"log.csv:1: flight log ends with 0 samples"});
  EXPECT_EQ(
      mf::parse_flight_log(kHeader + "0,0,0,0,0\n0.1,0,0,0,0\n0.2,0,0,0,0\n", "log.csv").size(), 3);
}

TEST(FlightLog, AttitudeInDegreesIsCaught) {
  expect_error(kHeader + "0,0,0,0,0\n0.1,0,0,7,0\n0.2,0,0,0,0\n",
               {"log.csv:3: column 'pitch_cmd': 7 rad is beyond the limit +-pi/2 rad"});
  expect_error(kHeader + "0,0,0,0,0\n0.1,0,0,0,0\n0.2,0,0,0,-1.6\n",
               {"log.csv:4: column 'roll_cmd': -1.6 rad"});
}

TEST(FlightLog, UnreadableFileIsNamed) {
  const std::string m = error_of([] { mf::read_flight_log("/nonexistent/flight_99.csv"); });
  EXPECT_NE(m.find("/nonexistent/flight_99.csv: cannot open flight log"), std::string::npos) << m;
}

TEST(FlightLog, ToTableRejectsRaggedLogs) {
  mf::FlightLog log = synthetic_log(5);
  log.roll_cmd.resize(4);
  const std::string m = error_of([&] { mf::to_table(log); });
  EXPECT_NE(m.find("column 'roll_cmd' has 4 samples, 't' has 5"), std::string::npos) << m;
}

// The two lookups flight logs added to CsvTable (shared): source lines of header and rows.
TEST(CsvTableLines, HeaderAndRowLinesFollowTheText) {
  const mast::common::CsvTable t = mast::common::CsvTable::parse("\n a,b\n1,2\n \t\n3,4\r\n\r\n5,6", "m.csv");
  EXPECT_EQ(t.header_line(), 2u);
  ASSERT_EQ(t.rows(), 3u);
  EXPECT_EQ(t.source_line(0), 3u);
  EXPECT_EQ(t.source_line(1), 5u);
  EXPECT_EQ(t.source_line(2), 7u);
  EXPECT_THROW(t.source_line(3), std::out_of_range);
  mast::common::CsvTable mem({"a"});
  mem.add_row({1.0});
  EXPECT_EQ(mem.header_line(), 0u);
  EXPECT_EQ(mem.source_line(0), 0u);
}
