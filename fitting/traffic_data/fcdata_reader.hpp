#pragma once
// Reader for M. Treiber's car-following data files (.FCdata, calibLevmar demo data derived from
// NGSIM): one follower and its leader, whitespace-separated columns
//   t[s] pos[m] v[m/s] lane gap[m] ID leadID leadCl
// with '#' comment lines. Conventions (docs/trajectory_schema.md):
//   - pos is the follower's FRONT bumper position along the road (NGSIM Local_Y convention);
//   - gap is the net (bumper-to-bumper) distance: leader rear minus follower front;
//   - so, with the centre positions of the trajectory frame,
//       follower y = pos - follower_length / 2,
//       leader   y = pos + gap + leader_length / 2;
//   - x = (lane - 0.5) * lane_width (centre of the lane, lane 1 at the left edge);
//   - follower vy = the v column; the leader's vy and both vx by estimate_velocities;
//   - leadCl becomes the leader's class (NGSIM: 1 motorcycle, 2 car, 3 truck), the follower's
//     class is 0 ("unknown"); class_names = {unknown, motorcycle, car, truck}.
// A change of leadID within the file splits the leader: every leadID becomes its own vehicle
// (id = leadID) with the rows where it leads. The follower ID must be the same on every line.
#include <filesystem>
#include <string>

#include "mast/fitting/traffic_data/trajectory_set.hpp"

namespace mast::fitting {

struct FcdataOptions {
  double lane_width = 3.5;       // m, > 0
  int lanes = 0;                 // road_width = lanes * lane_width; 0: the largest lane seen
  double follower_length = 4.5;  // m, > 0
  double leader_length = 4.5;    // m, > 0 (every leader)
};

/// Parses .FCdata text; throws std::invalid_argument "source:LINE: field K 'name': ..." for a
/// wrong field count, a non-numeric or non-finite field, a non-integer lane/ID/leadID/leadCl,
/// lane < 1, a follower ID that changes, time not strictly increasing (both lines), a leader
/// seen on a single line, bad options, or a file without data lines.
TrajectorySet parse_fcdata(const std::string& text, const std::string& source,
                           const FcdataOptions& options = {});
TrajectorySet read_fcdata(const std::filesystem::path& file, const FcdataOptions& options = {});

}  // namespace mast::fitting
