#pragma once
// Reader for highD-style drone recordings (Krajewski et al., ITSC 2018; the same layout is used
// by its sibling data sets): XX_tracks.csv with
//   frame,id,x,y,width,height,xVelocity,yVelocity,xAcceleration,...,laneId
// and beside it XX_tracksMeta.csv (id,width,height,initialFrame,finalFrame,numFrames,class,
// drivingDirection,...) and XX_recordingMeta.csv (id,frameRate,...,upperLaneMarkings,
// lowerLaneMarkings, the markings as text "8.51;12.59;16.43"). In the image frame (metres, x to
// the right, y DOWN), x,y are the bounding box's upper-left corner, width its extent along x
// (the vehicle's length) and height along y (its width). Conventions (docs/trajectory_schema.md):
//   - t = frame / frameRate; centre (x + width/2, y + height/2);
//   - drivingDirection 2 (lower carriageway) moves towards +x: y_road = x_c, and its left edge
//     (the driver's left, up the image) is the first lower marking: x_road = y_c - lower.front();
//   - drivingDirection 1 (upper carriageway) moves towards -x: y_road = x_extent - x_c, with
//     x_extent the largest x + width over the file's rows, and its left edge is the last upper
//     marking (down the image): x_road = upper.back() - y_c;
//   - velocities with the same signs: direction 2 vy = xVelocity, vx = yVelocity; direction 1
//     vy = -xVelocity, vx = -yVelocity;
//   - road_width = the chosen carriageway's last minus first marking; with both directions the
//     lower carriageway takes x in [0, W2] and the upper one is shifted by W2 next to it
//     (x_road = W2 + upper.back() - y_c; road_width = W1 + W2), both travelling along +y;
//   - length = tracksMeta width, width = tracksMeta height, class = the index of the text class
//     ("Car", "Truck") in class_names, which lists the classes in order of first appearance in
//     tracksMeta.
#include <filesystem>
#include <string>

#include "mast/fitting/traffic_data/trajectory_set.hpp"

namespace mast::fitting {

enum class HighdDirections { lower, upper, both };  // drivingDirection 2, 1, or both

struct HighdOptions {
  HighdDirections directions = HighdDirections::lower;
};

/// "2", "1" or "both" (the option's text in configs and Python) to the enum; throws
/// std::invalid_argument listing the choices.
HighdDirections highd_directions_from_text(const std::string& text);

/// The two meta files beside `tracks` (XX_tracks.csv): XX_tracksMeta.csv, XX_recordingMeta.csv.
/// Throws std::invalid_argument when the name does not end in "_tracks.csv".
std::filesystem::path highd_tracks_meta_path(const std::filesystem::path& tracks);
std::filesystem::path highd_recording_meta_path(const std::filesystem::path& tracks);

/// Reads the three files (the tracks file line by line). Throws std::invalid_argument
/// "file:LINE: column 'name': ..." for a missing meta file (naming it and the tracks file), a
/// missing column, a wrong field count, a non-numeric or non-finite field, a non-integer id or
/// frame, a drivingDirection other than 1 or 2, lane markings that are not two or more
/// increasing numbers, a non-positive frameRate, width or height, a track id without a
/// tracksMeta row, frames not strictly increasing within a vehicle (both lines), or no vehicle
/// with 2 samples in the chosen direction.
TrajectorySet read_highd(const std::filesystem::path& tracks, const HighdOptions& options = {});

}  // namespace mast::fitting
