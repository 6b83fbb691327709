#pragma once
// Reader for SUMO's floating-car-data output (sumo --fcd-output):
//   <fcd-export><timestep time="0.00"><vehicle id="veh0" x="..." y="..." angle="..." type="..."
//   speed="..." pos="..." lane="..." slope="..."/>...</timestep>...</fcd-export>
// read as a stream by a small tag and attribute scanner (comments, the XML declaration,
// persons and containers are skipped; no XML library). In the network's Cartesian metres, x,y
// are the FRONT bumper's centre; angle is the heading in degrees clockwise from north (+y), so
// the heading vector is h = (sin angle, cos angle). Conventions (docs/trajectory_schema.md):
//   - vehicle ids are text: they become 0, 1, ... in order of first appearance, and
//     set.names[id] keeps the text;
//   - the centre is front - length/2 h, with length the option's per-type length, else the
//     default length (5 m, SUMO's default vType); width the per-type width, else the default
//     width (1.8 m);
//   - velocity = speed h, projected like the positions;
//   - road frame: with road_origin and road_direction, the origin is a point of the road's
//     LEFT edge and the direction the direction of travel: y = (c - o).e, x = -(c - o).n (n the
//     left normal), road_width = the option, else the footprints' largest x + width/2 plus
//     margin; without them, the principal axis of the centres as for the Songdo reader
//     (principal_road_axis): y from the most upstream point, x from the footprints' left edge
//     plus margin;
//   - class = the index of the vehicle's type in class_names (types in order of first
//     appearance); vehicles with a single sample are dropped (their names stay).
#include <filesystem>
#include <istream>
#include <map>
#include <string>
#include <vector>

#include "mast/fitting/traffic_data/trajectory_set.hpp"

namespace mast::fitting {

struct FcdOptions {
  std::vector<double> road_origin;     // m, {x, y} on the left edge; empty: principal axis
  std::vector<double> road_direction;  // {dx, dy} of travel, any length > 0; empty with road_origin
  double default_length = 5.0;         // m, > 0: vehicles of types not in type_lengths
  double default_width = 1.8;          // m, > 0
  std::map<std::string, double> type_lengths;  // m, > 0, per vType id
  std::map<std::string, double> type_widths;   // m, > 0, per vType id (FCD has no width)
  double road_width = 0;               // m; 0: from the footprints
  double margin = 0.5;                 // m, >= 0: added outside the footprints
};

/// Reads the stream line by line. Throws std::invalid_argument "source:LINE[:COLUMN]: ..." for a
/// broken tag or attribute (no '=', unquoted or unterminated value, unknown entity), a tag or
/// comment not closed by the end, closing tags that do not match, a root other than
/// <fcd-export>, a <vehicle> outside a <timestep>, a missing, non-numeric or non-finite
/// attribute, timestep times not strictly increasing (both lines), a vehicle twice at one time
/// (both lines), bad options, or no vehicle with 2 samples.
TrajectorySet parse_fcd(std::istream& in, const std::string& source, const FcdOptions& options = {});
TrajectorySet read_fcd(const std::filesystem::path& file, const FcdOptions& options = {});

}  // namespace mast::fitting
