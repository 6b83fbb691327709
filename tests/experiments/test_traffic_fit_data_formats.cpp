// The traffic_fit config's [data] with every trajectory format: reader options as config keys
// with units, and bad keys or values failing at file, line, key and value before any data are
// read; `mast fit traffic --format` takes the same format list.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "mast/experiments/config/config_table.hpp"
#include "mast/experiments/traffic_fit/traffic_fit_config.hpp"
#include "tests/support/has_substr.hpp"
#include "tests/support/run_mast.hpp"
#include "tests/support/scratch_directory.hpp"

namespace ex = mast::experiments;
using mast::testing::HasSubstr;

namespace {

std::string input_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const ex::InputError& e) {
    return e.what();
  }
  return "<no InputError>";
}

std::string config_error(const std::string& data_table, const std::string& format_override = {}) {
  const std::string text = "[experiment]\nkind = \"traffic_fit\"\n[data]\nfile = \"missing.csv\"\n" + data_table +
                           "[[calibration]]\nt0_s = 0.0\nduration_s = 0.2\n[fit]\nparameters = [\"k_y\"]\n";
  return input_error([&] {
    ex::traffic_fit::read_traffic_fit_config(ex::ConfigTable::parse(text, "fit.toml"), "", format_override);
  });
}

}  // namespace

TEST(TrafficFitDataFormats, KeysOfAnotherFormatAndBadValuesNameFileKeyAndValue) {
  EXPECT_PRED_FORMAT2(HasSubstr, config_error("format = \"ngsim\"\nlane_width_m = 3.5\n"),
                      "fit.toml:6:");
  EXPECT_PRED_FORMAT2(HasSubstr, config_error("format = \"ngsim\"\nlane_width_m = 3.5\n"),
                      "lane_width_m' = 3.5 is for format = \"fcdata\" only");
  EXPECT_PRED_FORMAT2(HasSubstr, config_error("format = \"csv\"\nmargin_m = 1.0\n"),
                      "is for format = \"songdo\" or \"fcd\" only");
  EXPECT_PRED_FORMAT2(HasSubstr, config_error("format = \"ngsim\"\nvehicle_classes = [2, 3.5]\n"),
                      "3.5 is not an integer >= 0");
  EXPECT_PRED_FORMAT2(HasSubstr, config_error("format = \"ngsim\"\nframe_rate_hz = -10\n"),
                      "frame_rate_hz' = -10 must be finite and > 0 (Hz)");
  EXPECT_PRED_FORMAT2(HasSubstr, config_error("format = \"highd\"\ndriving_direction = \"3\"\n"),
                      "highD directions '3'");
  EXPECT_PRED_FORMAT2(HasSubstr, config_error("format = \"fcd\"\nvehicle_type_lengths_m = [\"bus\"]\n"),
                      "'bus' is not TYPE=LENGTH");
  EXPECT_PRED_FORMAT2(HasSubstr, config_error("format = \"osm\"\n"), "fit.toml:5:");
  EXPECT_PRED_FORMAT2(HasSubstr, config_error("format = \"csv\"\n", "osm"),
                      "--format osm: unknown trajectory format 'osm' (formats: csv, fcdata, songdo, ngsim, highd, fcd)");
  // Good keys get as far as the data file.
  EXPECT_PRED_FORMAT2(HasSubstr, config_error("format = \"ngsim\"\nlocation = \"us-101\"\nt_min_s = 1.5\n"),
                      "missing.csv: cannot open NGSIM trajectory file");
}

TEST(TrafficFitDataFormats, NgsimFileThroughTheConfig) {
  mast::testing::ScratchDirectory dir;
  std::string rows = "Vehicle_ID,Frame_ID,Local_X,Local_Y,v_length,v_Width,v_Class,Location\n";
  for (int id : {1, 2})
    for (int f = 0; f < 30; ++f)
      rows += std::to_string(id) + "," + std::to_string(f) + "," + (id == 1 ? "6" : "18") + "," +
              std::to_string(100 * id + 4 * f) + ",15,6,2,us-101\n";
  rows += "9,0,6,5,15,6,3,i-80\n9,1,6,9,15,6,3,i-80\n";
  dir.write("ngsim.csv", rows);
  const auto config = dir.write("fit.toml", R"([experiment]
kind = "traffic_fit"
[data]
file = "ngsim.csv"
format = "ngsim"
location = "us-101"
t_max_s = 2.5
road_width_m = 12.0
[[calibration]]
t0_s = 0.0
duration_s = 2.0
[fit]
parameters = ["k_y"]
)");
  const auto c = ex::traffic_fit::read_traffic_fit_config(ex::ConfigTable::load(config), "");
  EXPECT_EQ(c.format, "ngsim");
  EXPECT_EQ(c.inputs_json["data"]["vehicles"], 2);
  ASSERT_EQ(c.calibration.size(), 1u);
  // The program takes the same list.
  const auto r = mast::testing::run_mast("fit traffic --data " + (dir.path() / "ngsim.csv").string() + " --config " +
                                             config.string() + " --format shapefile",
                                         true);
  EXPECT_NE(r.code, 0);
  EXPECT_PRED_FORMAT2(HasSubstr, r.err, "--format");
}
