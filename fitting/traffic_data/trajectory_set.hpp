#pragma once
// Multi-vehicle trajectories on a road, in the frame of the lane-less model (thesis 8.1-8.3):
// y along the road (direction of travel), x across it from the left edge.
// Schema of the CSV form: docs/trajectory_schema.md.
//
//   required columns: id, t (s), x (m, across), y (m, along)
//   optional columns: vx, vy (m/s), length, width (m, > 0), class (integer >= 0)
//
// Rows may come in any order; a vehicle's rows are gathered by id and must have strictly
// increasing t in file order. Readers of other formats (trajectory_formats.hpp: Treiber's
// .FCdata, the Songdo drone CSV, NGSIM, highD, SUMO FCD) produce the same structure.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "mast/common/csv_table.hpp"

namespace mast::fitting {

/// Required columns of the trajectory CSV, in the order to_table() writes them.
inline constexpr const char* kTrajectoryColumns[] = {"id", "t", "x", "y"};

struct VehicleTrajectory {
  int id = 0;                        // as in the data
  std::vector<double> t;             // s, strictly increasing, at least 2 samples
  std::vector<double> x, y;          // m, across / along the road
  std::vector<double> vx, vy;        // m/s, from the data or estimated (estimate_velocities)
  double length = 4.5, width = 1.8;  // m
  int vehicle_class = 0;
  std::vector<std::size_t> line;  // source line of each sample (0 if built in memory)

  std::size_t size() const { return t.size(); }
};

struct TrajectorySet {
  std::string source;                       // file name, for messages of later stages
  double road_width = 0;                    // m; 0 when the data do not say (configs give it)
  std::vector<VehicleTrajectory> vehicles;  // ascending id
  std::vector<std::string> class_names;     // optional
  // Optional: names[id] is the data's own name of vehicle `id` where the format names vehicles
  // by text (SUMO FCD: ids 0, 1, ... in order of first appearance); empty otherwise.
  std::vector<std::string> names;

  /// The vehicle with this id; throws std::out_of_range naming the id and the source.
  const VehicleTrajectory& vehicle(int id) const;
};

/// Parses the CSV schema above. Throws std::invalid_argument "source:LINE: ..." naming the
/// line and column for: a missing or duplicated required column (header line), NaN or
/// infinite values, a non-integer id or class, a non-positive length or width, a vehicle whose
/// time does not increase (both lines and values), a vehicle with a single sample (its line).
TrajectorySet parse_trajectories(const std::string& text, const std::string& source);
TrajectorySet read_trajectories(const std::filesystem::path& file);

/// The set as a table with the columns id, t, x, y, vx, vy, length, width, class (one row per
/// sample, vehicles in ascending id); CsvTable::to_csv of it parses back to the same set.
common::CsvTable to_table(const TrajectorySet& set);

/// Fills vx, vy where they are empty, by differences of the positions without smoothing:
/// central differences inside, one-sided at the ends (exact for motion at constant velocity).
void estimate_velocities(TrajectorySet& set);

/// Linear interpolation of x, y (and vx, vy when present; else estimated afterwards) onto the
/// grid t0 + k dt of every vehicle's own span (first grid point at or after its first sample,
/// last at or before its last); vehicles with fewer than 2 grid points are dropped. Throws
/// std::invalid_argument for dt <= 0 or not finite.
TrajectorySet resample(const TrajectorySet& set, double dt, double t0 = 0);

}  // namespace mast::fitting
