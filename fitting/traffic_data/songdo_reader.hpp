#pragma once
// Reader for the Songdo drone trajectories (geo-trax CSV; Fonod et al., Transp. Res. C 2025):
// header Vehicle_ID,Timestamp,Frame_Number,Ortho_X,Ortho_Y,Local_X,Local_Y,Latitude,Longitude,
// Vehicle_Length,Vehicle_Width,Vehicle_Class,Vehicle_Speed,Vehicle_Acceleration,Road_Section,
// Lane_Number,Visibility; strings and empty fields occur (the shared CSV tokenizer keeps them).
//
// Only the rows of one Road_Section are kept. Conventions (docs/trajectory_schema.md):
//   - t = Frame_Number / fps (the Timestamp column is the same clock rounded to 1 ms);
//   - road axis e = principal direction (principal_road_axis of road_axis.hpp) of the section's Local_X/Local_Y points (EPSG:5186 m),
//     oriented along the mean motion (sum of the vehicles' last-minus-first displacements);
//   - y = (p - c).e - min over the section's points, so y >= 0 from the most upstream point;
//   - x = left_edge - (p - c).n with n the left normal of e (e turned +90 deg) and left_edge the
//     largest (p - c).n + width/2 over the section's footprints plus `margin`; x grows to the
//     right of the direction of travel, from the left edge;
//   - road_width = the option if > 0, else the lateral extent of the footprints (widths across
//     the axis) plus `margin` on each side;
//   - length, width, class: the vehicle's first non-empty Vehicle_Length/Width/Class in the
//     section (defaults 4.5 m, 1.8 m, 0 if all are empty); class_names from geo-trax:
//     0 car, 1 bus, 2 truck, 3 motorcycle;
//   - velocities by estimate_velocities (Vehicle_Speed is km/h, smoothed and often empty);
//   - vehicles with fewer than 2 samples in the section are dropped.
#include <filesystem>
#include <string>

#include "mast/fitting/traffic_data/trajectory_set.hpp"

namespace mast::fitting {

struct SongdoOptions {
  std::string road_section = "1_2";  // Road_Section value to keep
  double fps = 29.97;                // Hz, > 0: frame rate of the video
  double road_width = 0;             // m; 0: lateral extent of the footprints + 2 margin
  double margin = 0.5;               // m, >= 0: added outside the footprints at each edge
};

/// Where the road frame sits in Local_X/Local_Y (EPSG:5186, m): a point p maps to
/// y = (p - centre).axis - y_min and x = left_edge - (p - centre).normal.
struct SongdoProjection {
  double centre_x = 0, centre_y = 0;  // mean of the section's points
  double axis_x = 0, axis_y = 0;      // unit direction of travel
  double normal_x = 0, normal_y = 0;  // unit left normal (axis turned +90 deg)
  double y_min = 0, left_edge = 0;    // m
};

/// Parses the CSV text; throws std::invalid_argument "source:LINE: column 'Name': ..." for a
/// missing column (header line; lists header and required), a wrong field count, a
/// non-numeric/non-finite/empty required field, a non-integer id/frame/class, a non-positive
/// length/width, frames not strictly increasing within a vehicle (both lines), bad options, or
/// no vehicle with 2 samples in the section (lists the sections that exist).
TrajectorySet parse_songdo(const std::string& text, const std::string& source,
                           const SongdoOptions& options = {},
                           SongdoProjection* projection = nullptr);
TrajectorySet read_songdo(const std::filesystem::path& file, const SongdoOptions& options = {},
                          SongdoProjection* projection = nullptr);

}  // namespace mast::fitting
