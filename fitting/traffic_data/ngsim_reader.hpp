#pragma once
// Reader for NGSIM vehicle trajectories (US-101, I-80, Lankershim, Peachtree; FHWA, U.S. public
// domain): columns Vehicle_ID, Frame_ID, Total_Frames, Global_Time, Local_X, Local_Y, Global_X,
// Global_Y, v_length, v_Width, v_Class, v_Vel, v_Acc, Lane_ID, ..., Preceding, Following,
// Space_Headway, Time_Headway[, Location]. The header decides the layout: comma-separated (the
// data.transportation.gov export, with a text Location such as "us-101") or whitespace-separated;
// a file whose first line is numbers has no header and the 18 columns of the original release,
// in the order above without Location. Column names are matched without regard to case
// (v_Length and v_length both occur). Conventions (docs/trajectory_schema.md):
//   - feet to metres by 0.3048 (exact); t = Frame_ID / frame_rate (10 Hz; Global_Time, ms, is
//     the same clock as an epoch and is not used);
//   - Local_Y is the FRONT centre along the road, so the schema's centre is
//     y = (Local_Y - v_length / 2) * 0.3048; x = Local_X * 0.3048, lateral from the left edge
//     of the section (taken as the centre's, the vehicle being along the road);
//   - length = v_length, width = v_Width (ft to m), class = v_Class (1 motorcycle, 2 car,
//     3 truck): the vehicle's first kept row; class_names = {unknown, motorcycle, car, truck};
//   - the rows of a vehicle may come in any order (the export is not sorted): they are sorted
//     by Frame_ID, and two rows of one (Vehicle_ID, Frame_ID) are an error naming both lines;
//   - velocities by estimate_velocities (v_Vel is a speed, not a component along the road);
//   - Preceding (the leader's id) is not kept: the fits find leaders from the observed graphs;
//   - vehicles left with fewer than 2 samples by the filters are dropped; road_width is 0.
#include <filesystem>
#include <istream>
#include <limits>
#include <string>
#include <vector>

#include "mast/fitting/traffic_data/trajectory_set.hpp"

namespace mast::fitting {

inline constexpr double kFootInMetres = 0.3048;

struct NgsimOptions {
  std::string location;     // keep the rows of this Location; "": the file must hold one location
  double frame_rate = 10;   // Hz, > 0
  double t_min = -std::numeric_limits<double>::infinity();  // s: keep t_min <= t <= t_max
  double t_max = std::numeric_limits<double>::infinity();   // s
  std::vector<int> vehicle_classes;  // keep rows of these v_Class values; empty: every class
};

/// Reads the stream line by line (never the whole file in memory). Throws std::invalid_argument
/// "source:LINE: column 'Name': ..." for a missing column (header line; lists header and
/// required), a wrong field count, a non-numeric or non-finite field, a non-integer id, frame or
/// class, a non-positive length or width, a duplicate (Vehicle_ID, Frame_ID) (both lines), a
/// location that no row has or several locations without the option (lists the locations),
/// bad options, or no vehicle with 2 samples after the filters.
TrajectorySet parse_ngsim(std::istream& in, const std::string& source, const NgsimOptions& options = {});
TrajectorySet read_ngsim(const std::filesystem::path& file, const NgsimOptions& options = {});

}  // namespace mast::fitting
