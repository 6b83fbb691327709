// The highD reader on a small recording written here in the published layout (XX_tracks.csv,
// XX_tracksMeta.csv, XX_recordingMeta.csv): corner to centre, frames to seconds, both driving
// directions into the road frame of travel, and every malformed input rejected at its line.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "mast/common/text.hpp"
#include "mast/fitting/traffic_data/highd_reader.hpp"
#include "mast/fitting/traffic_data/trajectory_set.hpp"
#include "tests/support/error_of.hpp"
#include "tests/support/has_substr.hpp"
#include "tests/support/scratch_directory.hpp"

namespace mf = mast::fitting;
using mast::testing::error_of;
using mast::testing::HasSubstr;

namespace {

const std::string kRecording =
    "id,frameRate,locationId,speedLimit,month,weekDay,startTime,duration,totalDrivenDistance,totalDrivenTime,"
    "numVehicles,numCars,numTrucks,upperLaneMarkings,lowerLaneMarkings\n"
    "1,25,2,-1.00,09,Tue,08:38,1047.12,411901.12,17988.96,2,1,1,8.51;12.59;16.43,21.00;24.96;28.80\n";
const std::string kMetaHeader =
    "id,width,height,initialFrame,finalFrame,numFrames,class,drivingDirection,traveledDistance,minXVelocity,"
    "maxXVelocity,meanXVelocity,minDHW,minTHW,minTTC,numLaneChanges\n";
const std::string kMeta = kMetaHeader +
                          "1,4.85,2.12,1,3,3,Car,2,2.40,30.00,30.00,30.00,-1,-1,-1,0\n"
                          "2,16.30,2.55,1,3,3,Truck,1,2.20,27.50,27.50,27.50,-1,-1,-1,0\n";
const std::string kTracksHeader =
    "frame,id,x,y,width,height,xVelocity,yVelocity,xAcceleration,yAcceleration,frontSightDistance,"
    "backSightDistance,dhw,thw,ttc,precedingXVelocity,precedingId,followingId,leftPrecedingId,"
    "leftAlongsideId,leftFollowingId,rightPrecedingId,rightAlongsideId,rightFollowingId,laneId\n";
std::string track(int frame, int id, double x, double y, double w, double h, double xv, double yv) {
  return std::to_string(frame) + "," + std::to_string(id) + "," + mast::common::shortest(x) + "," +
         mast::common::shortest(y) + "," + mast::common::shortest(w) + "," + mast::common::shortest(h) + "," +
         mast::common::shortest(xv) + "," + mast::common::shortest(yv) +
         ",0.00,0.00,400.00,10.00,0.00,0.00,0.00,0.00,0,0,0,0,0,0,0,0,3\n";
}
const std::string kTracks = kTracksHeader + track(1, 1, 10.0, 22.0, 4.85, 2.12, 30.0, 0.1) +
                            track(2, 1, 11.2, 22.0, 4.85, 2.12, 30.0, 0.1) +
                            track(3, 1, 12.4, 22.0, 4.85, 2.12, 30.0, 0.1) +
                            track(1, 2, 300.0, 13.0, 16.3, 2.55, -27.5, -0.2) +
                            track(2, 2, 298.9, 13.0, 16.3, 2.55, -27.5, -0.2) +
                            track(3, 2, 297.8, 13.0, 16.3, 2.55, -27.5, -0.2);

class HighdReader : public ::testing::Test {
 protected:
  std::filesystem::path write(const std::string& tracks = kTracks, const std::string& meta = kMeta,
                              const std::string& recording = kRecording) {
    dir_.write("01_tracksMeta.csv", meta);
    dir_.write("01_recordingMeta.csv", recording);
    return dir_.write("01_tracks.csv", tracks);
  }
  std::string error(const std::filesystem::path& p, const mf::HighdOptions& o = {}) {
    return error_of([&] { mf::read_highd(p, o); });
  }
  mast::testing::ScratchDirectory dir_;
};

}  // namespace

TEST_F(HighdReader, LowerCarriagewayByDefault) {
  const auto set = mf::read_highd(write());
  ASSERT_EQ(set.vehicles.size(), 1u);
  const auto& v = set.vehicles[0];
  EXPECT_EQ(v.id, 1);
  EXPECT_EQ(v.t, (std::vector<double>{1 / 25.0, 2 / 25.0, 3 / 25.0}));
  EXPECT_DOUBLE_EQ(v.y[0], 10.0 + 4.85 / 2);
  EXPECT_DOUBLE_EQ(v.y[2], 12.4 + 4.85 / 2);
  EXPECT_DOUBLE_EQ(v.x[0], 22.0 + 2.12 / 2 - 21.00);
  EXPECT_EQ(v.vy[0], 30.0);
  EXPECT_EQ(v.vx[0], 0.1);
  EXPECT_EQ(v.length, 4.85);
  EXPECT_EQ(v.width, 2.12);
  EXPECT_DOUBLE_EQ(set.road_width, 28.80 - 21.00);
  EXPECT_EQ(set.class_names, (std::vector<std::string>{"Car", "Truck"}));
  EXPECT_EQ(v.vehicle_class, 0);
  EXPECT_EQ(v.line, (std::vector<std::size_t>{2, 3, 4}));
  // Round trip through mast's CSV.
  const auto back = mf::parse_trajectories(mf::to_table(set).to_csv(), "back.csv");
  EXPECT_EQ(back.vehicles[0].x, v.x);
  EXPECT_EQ(back.vehicles[0].vy, v.vy);
}

TEST_F(HighdReader, UpperCarriagewayIsFlippedSoThatYGrowsAlongTravel) {
  mf::HighdOptions o;
  o.directions = mf::HighdDirections::upper;
  const auto set = mf::read_highd(write(), o);
  ASSERT_EQ(set.vehicles.size(), 1u);
  const auto& v = set.vehicles[0];
  EXPECT_EQ(v.id, 2);
  const double x_extent = 300.0 + 16.3;  // the largest x + width of the file's rows
  EXPECT_DOUBLE_EQ(v.y[0], x_extent - (300.0 + 16.3 / 2));
  EXPECT_DOUBLE_EQ(v.y[1], x_extent - (298.9 + 16.3 / 2));
  EXPECT_GT(v.y[1], v.y[0]);
  EXPECT_DOUBLE_EQ(v.x[0], 16.43 - (13.0 + 2.55 / 2));
  EXPECT_EQ(v.vy[0], 27.5);
  EXPECT_EQ(v.vx[0], 0.2);
  EXPECT_EQ(v.vehicle_class, 1);
  EXPECT_DOUBLE_EQ(set.road_width, 16.43 - 8.51);

  o.directions = mf::HighdDirections::both;
  const auto both = mf::read_highd(write(), o);
  ASSERT_EQ(both.vehicles.size(), 2u);
  EXPECT_DOUBLE_EQ(both.vehicles[1].x[0], (28.80 - 21.00) + 16.43 - (13.0 + 2.55 / 2));
  EXPECT_DOUBLE_EQ(both.vehicles[0].x[0], 22.0 + 2.12 / 2 - 21.00);
  EXPECT_DOUBLE_EQ(both.road_width, (28.80 - 21.00) + (16.43 - 8.51));
  EXPECT_EQ(mf::highd_directions_from_text("both"), mf::HighdDirections::both);
  EXPECT_PRED_FORMAT2(HasSubstr, error_of([] { mf::highd_directions_from_text("3"); }), "highD directions '3'");
}

TEST_F(HighdReader, MissingMetaFileAndBadNameAreNamed) {
  const auto p = write();
  std::filesystem::remove(dir_.path() / "01_recordingMeta.csv");
  EXPECT_PRED_FORMAT2(HasSubstr, error(p), "01_recordingMeta.csv: cannot open highD recording meta file beside");
  dir_.write("01_recordingMeta.csv", kRecording);
  std::filesystem::remove(dir_.path() / "01_tracksMeta.csv");
  EXPECT_PRED_FORMAT2(HasSubstr, error(p), "01_tracksMeta.csv: cannot open highD tracks meta file beside");
  EXPECT_PRED_FORMAT2(HasSubstr, error(dir_.write("tracks.csv", kTracks)), "tracks.csv: a highD tracks file is named XX_tracks.csv");
}

TEST_F(HighdReader, MalformedInputNamesFileLineAndColumn) {
  std::string no_xv = kTracks;
  no_xv.replace(no_xv.find("xVelocity"), 9, "xSpeed");
  EXPECT_PRED_FORMAT2(HasSubstr, error(write(no_xv)), "01_tracks.csv:1: missing required column 'xVelocity'");
  std::string nan_x = kTracks;
  nan_x.replace(nan_x.find("2,1,11.2,"), 9, "2,1,eleven,");
  EXPECT_PRED_FORMAT2(HasSubstr, error(write(nan_x)), "01_tracks.csv:3: column 'x': 'eleven' is not a number");
  const std::string backwards = kTracksHeader + track(1, 1, 10.0, 22.0, 4.85, 2.12, 30.0, 0.1) +
                                track(3, 1, 11.2, 22.0, 4.85, 2.12, 30.0, 0.1) +
                                track(2, 1, 12.4, 22.0, 4.85, 2.12, 30.0, 0.1);
  EXPECT_PRED_FORMAT2(HasSubstr, error(write(backwards)),
                      "01_tracks.csv:4: column 'frame': 2 is not after frame 3 on line 3 (vehicle 1)");
  EXPECT_PRED_FORMAT2(HasSubstr, error(write(kTracks + track(4, 9, 1, 1, 1, 1, 1, 1))),
                      "01_tracks.csv:8: column 'id': vehicle 9 has no row in 01_tracksMeta.csv");
  std::string dir3 = kMeta;
  dir3.replace(dir3.find(",Car,2,"), 7, ",Car,3,");
  EXPECT_PRED_FORMAT2(HasSubstr, error(write(kTracks, dir3)),
                      "01_tracksMeta.csv:2: column 'drivingDirection': 3 is not 1 (towards -x) or 2 (towards +x)");
  std::string marks = kRecording;
  marks.replace(marks.find("12.59"), 5, std::string(1, 'x'));
  EXPECT_PRED_FORMAT2(HasSubstr, error(write(kTracks, kMeta, marks)),
                      "01_recordingMeta.csv:2: column 'upperLaneMarkings': '8.51;x;16.43' is not two or more increasing numbers");
  std::string rate = kRecording;
  rate.replace(rate.find("1,25,"), 5, "1,0,");
  EXPECT_PRED_FORMAT2(HasSubstr, error(write(kTracks, kMeta, rate)), "01_recordingMeta.csv:2: column 'frameRate': 0 Hz is not > 0");
  EXPECT_PRED_FORMAT2(HasSubstr, error(write(kTracks, kMeta + "1,4,2,1,3,3,Car,2,0,0,0,0,0,0,0,0\n")),
                      "01_tracksMeta.csv:4: column 'id': vehicle 1 again; first on line 2");
  EXPECT_PRED_FORMAT2(HasSubstr, error(write(kTracksHeader + track(1, 2, 1, 1, 1, 1, 1, 1))),
                      "01_tracks.csv:1: no vehicle with 2 or more samples in drivingDirection 2");
}
