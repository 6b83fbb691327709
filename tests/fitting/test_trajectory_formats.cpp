// The one list of trajectory formats: names, option keys set from the front ends' values with
// their limits, and read_trajectory_data reading each format as its own reader does.
#include <gtest/gtest.h>

#include <string>

#include "mast/fitting/traffic_data/trajectory_formats.hpp"
#include "tests/support/error_of.hpp"
#include "tests/support/has_substr.hpp"
#include "tests/support/scratch_directory.hpp"

namespace mf = mast::fitting;
using mast::testing::error_of;
using mast::testing::HasSubstr;

TEST(TrajectoryFormats, NamesRoundTripAndUnknownOnesAreListed) {
  for (const auto& name : mf::trajectory_format_names()) EXPECT_EQ(mf::to_string(mf::trajectory_format_from_name(name)), name);
  EXPECT_EQ(mf::trajectory_format_names().size(), 6u);
  EXPECT_PRED_FORMAT2(HasSubstr, error_of([] { mf::trajectory_format_from_name("osm"); }),
                      "unknown trajectory format 'osm' (formats: csv, fcdata, songdo, ngsim, highd, fcd)");
}

TEST(TrajectoryFormats, OptionsAreSetWithTheirLimits) {
  mf::TrajectoryReaderOptions o;
  using F = mf::TrajectoryFormat;
  mf::set_reader_option(o, F::ngsim, "location", std::string("i-80"));
  mf::set_reader_option(o, F::ngsim, "vehicle_classes", std::vector<double>{2, 3});
  mf::set_reader_option(o, F::ngsim, "t_max_s", 30.0);
  mf::set_reader_option(o, F::highd, "driving_direction", std::string("both"));
  mf::set_reader_option(o, F::fcd, "vehicle_type_lengths_m", std::vector<std::string>{"truck=12.5", "bus = 14"});
  mf::set_reader_option(o, F::fcd, "road_origin_m", std::vector<double>{1, 2});
  mf::set_reader_option(o, F::fcdata, "lanes", 3.0);
  EXPECT_EQ(o.ngsim.location, "i-80");
  EXPECT_EQ(o.ngsim.vehicle_classes, (std::vector<int>{2, 3}));
  EXPECT_EQ(o.ngsim.t_max, 30.0);
  EXPECT_EQ(o.highd.directions, mf::HighdDirections::both);
  EXPECT_EQ(o.fcd.type_lengths.at("truck"), 12.5);
  EXPECT_EQ(o.fcd.type_lengths.at("bus"), 14.0);
  EXPECT_EQ(o.fcd.road_origin, (std::vector<double>{1, 2}));
  EXPECT_EQ(o.fcdata.lanes, 3);
  const auto err = [&](F f, const std::string& key, const mf::ReaderOptionValue& v) {
    return error_of([&] { mf::set_reader_option(o, f, key, v); });
  };
  EXPECT_EQ(err(F::ngsim, "frame_rate_hz", 0.0), "must be finite and > 0 (Hz)");
  EXPECT_EQ(err(F::ngsim, "vehicle_classes", std::vector<double>{1.5}), "1.5 is not an integer >= 0");
  EXPECT_EQ(err(F::fcd, "vehicle_type_lengths_m", std::vector<std::string>{"truck"}), "'truck' is not TYPE=LENGTH with a length > 0 (m)");
  EXPECT_EQ(err(F::fcd, "vehicle_type_widths_m", std::vector<std::string>{"moto=0"}), "'moto=0' is not TYPE=WIDTH with a width > 0 (m)");
  EXPECT_EQ(err(F::fcd, "vehicle_type_widths_m", std::vector<std::string>{"a=1", "a=2"}), "type 'a' is given twice");
  EXPECT_EQ(err(F::fcd, "road_direction", std::vector<double>{0, 0}), "must have a length > 0");
  EXPECT_EQ(err(F::songdo, "fps_hz", std::string("fast")), "must be a number");
  EXPECT_PRED_FORMAT2(HasSubstr, err(F::csv, "lanes", 3.0), "'lanes' is not an option of the csv format (options: none)");
  EXPECT_PRED_FORMAT2(HasSubstr, err(F::highd, "location", std::string("x")), "(options: driving_direction)");
  // Every listed key is accepted by its format (with a value of its kind).
  for (const auto& name : mf::trajectory_format_names()) {
    const F f = mf::trajectory_format_from_name(name);
    for (const auto& k : mf::reader_option_keys(f)) {
      EXPECT_FALSE(mf::formats_with_option(k.name).empty());
      mf::ReaderOptionValue v = 1.0;
      if (k.kind == mf::OptionKind::text) v = std::string(k.name == "driving_direction" ? "1" : "x");
      if (k.kind == mf::OptionKind::numbers) v = std::vector<double>{1, 1};
      if (k.kind == mf::OptionKind::integers) v = std::vector<double>{1};
      if (k.kind == mf::OptionKind::texts) v = std::vector<std::string>{"t=1"};
      EXPECT_EQ(err(f, k.name, v), "<no exception>") << name << " " << k.name;
    }
  }
}

TEST(TrajectoryFormats, ReadDispatchesToTheFormatsReader) {
  mast::testing::ScratchDirectory dir;
  const auto ngsim = dir.write("n.csv", "Vehicle_ID,Frame_ID,Local_X,Local_Y,v_length,v_Width,v_Class\n"
                                        "4,10,6,100,15,6,2\n4,11,6,104,15,6,2\n");
  mf::TrajectoryReaderOptions o;
  o.ngsim.frame_rate = 20;
  const auto set = mf::read_trajectory_data(mf::TrajectoryFormat::ngsim, ngsim, o);
  EXPECT_EQ(set.vehicles.at(0).t, (std::vector<double>{10 / 20.0, 11 / 20.0}));
  EXPECT_DOUBLE_EQ(set.vehicles.at(0).y[1], (104.0 - 15.0 / 2) * 0.3048);
  const auto csv = dir.write("t.csv", "id,t,x,y\n1,0,1,0\n1,0.1,1,1\n");
  EXPECT_EQ(mf::read_trajectory_data(mf::TrajectoryFormat::csv, csv).vehicles.at(0).y, (std::vector<double>{0, 1}));
  EXPECT_PRED_FORMAT2(HasSubstr, error_of([&] { mf::read_trajectory_data(mf::TrajectoryFormat::fcd, csv); }),
                      "t.csv:1:1: text 'id,t,x,y' outside a tag");
  EXPECT_PRED_FORMAT2(HasSubstr, error_of([&] { mf::read_trajectory_data(mf::TrajectoryFormat::highd, dir.path() / "x_tracks.csv"); }),
                      "x_recordingMeta.csv: cannot open highD recording meta file");
}
