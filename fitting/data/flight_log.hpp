#pragma once
// Flight logs for k_theta identification (thesis 3.3.3, (3.17): x''^L = k_theta,x theta_p and
// likewise y''^L = k_theta,y theta_r with yaw held at 0). Schema: docs/flight_log_schema.md.
//
// A log is a CSV file with a header row naming at least the columns
//   t (s), x (m, X^L north, driven by pitch), y (m, Y^L east, driven by roll),
//   pitch_cmd (rad), roll_cmd (rad)
// in any order; other columns are allowed and ignored. Parsing is CsvTable's; this layer checks
// what a log must satisfy and names file:line, column and value in every message.
#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "mast/common/csv_table.hpp"

namespace mast::fitting {

/// The columns every flight log must have, in the order to_table() writes them.
inline constexpr std::array<const char*, 5> kFlightLogColumns = {"t", "x", "y", "pitch_cmd",
                                                                 "roll_cmd"};
/// Fewest samples accepted: an acceleration needs two successive differences.
inline constexpr std::size_t kFlightLogMinSamples = 3;
/// Largest |pitch_cmd|, |roll_cmd| accepted (rad): beyond a quarter turn the value is almost
/// certainly in degrees, and the small-angle model (3.17) is meaningless anyway.
inline constexpr double kFlightLogMaxAttitude = std::numbers::pi / 2;

struct FlightLog {
  std::string source;             ///< file name, for messages of later stages
  Eigen::VectorXd t;              ///< time (s), strictly increasing
  Eigen::VectorXd x;              ///< X^L position, north (m); driven by pitch_cmd
  Eigen::VectorXd y;              ///< Y^L position, east (m); driven by roll_cmd
  Eigen::VectorXd pitch_cmd;      ///< commanded pitch theta_p* (rad)
  Eigen::VectorXd roll_cmd;       ///< commanded roll theta_r* (rad)
  std::vector<std::size_t> line;  ///< source line of each sample (0 if built in memory)

  Eigen::Index size() const { return t.size(); }
};

/// Checks a parsed table and copies the five columns out. Throws std::invalid_argument
/// "source:LINE: ..." for: a missing or duplicated required column (header line), a NaN or
/// infinite value or an attitude command beyond kFlightLogMaxAttitude (its line, column and
/// value), a time not strictly after the previous one (both lines and values), fewer than
/// kFlightLogMinSamples rows (the last line read).
FlightLog flight_log_from_table(const common::CsvTable& table, const std::string& source);

/// CsvTable::parse (which reports wrong field counts and non-numeric fields by line and
/// column), then flight_log_from_table.
FlightLog parse_flight_log(const std::string& text, const std::string& source);

/// Reads and parses a file; messages name it as given. Throws std::invalid_argument if it
/// cannot be opened.
FlightLog read_flight_log(const std::filesystem::path& file);

/// The log as a table with the kFlightLogColumns, for CsvTable::to_csv (round-trip exact).
/// Throws std::invalid_argument if the vectors differ in length.
common::CsvTable to_table(const FlightLog& log);

}  // namespace mast::fitting
