#pragma once
// Every trajectory format mast reads, in one place: the names the CLI (--format), the
// traffic_fit config ([data] format) and the Python module (read_trajectories) accept, each
// format's options under the keys those front ends use (units in the names), and one function
// that reads a file in any of them into the TrajectorySet of trajectory_set.hpp.
#include <filesystem>
#include <string>
#include <variant>
#include <vector>

#include "mast/fitting/traffic_data/fcd_reader.hpp"
#include "mast/fitting/traffic_data/fcdata_reader.hpp"
#include "mast/fitting/traffic_data/highd_reader.hpp"
#include "mast/fitting/traffic_data/ngsim_reader.hpp"
#include "mast/fitting/traffic_data/songdo_reader.hpp"
#include "mast/fitting/traffic_data/trajectory_set.hpp"

namespace mast::fitting {

enum class TrajectoryFormat { csv, fcdata, songdo, ngsim, highd, fcd };

/// "csv", "fcdata", "songdo", "ngsim", "highd", "fcd", in the order of the enum.
const std::vector<std::string>& trajectory_format_names();
std::string to_string(TrajectoryFormat format);
/// Throws std::invalid_argument "unknown trajectory format 'x' (formats: csv, ...)".
TrajectoryFormat trajectory_format_from_name(const std::string& name);

/// The options of every reader; read_trajectory_data uses those of its format.
struct TrajectoryReaderOptions {
  FcdataOptions fcdata;
  SongdoOptions songdo;
  NgsimOptions ngsim;
  HighdOptions highd;
  FcdOptions fcd;
};

/// A reader option as the front ends spell it.
enum class OptionKind { number, integer, text, numbers, integers, texts };
struct ReaderOptionKey {
  std::string name;  // e.g. "lane_width_m"
  OptionKind kind;
  std::string meaning;  // unit, default and meaning, for help texts
};
/// The option keys of a format (csv has none).
const std::vector<ReaderOptionKey>& reader_option_keys(TrajectoryFormat format);
/// The format whose keys include `key`, for "is for format = ... only" messages; csv if none.
std::vector<TrajectoryFormat> formats_with_option(const std::string& key);

using ReaderOptionValue = std::variant<double, std::string, std::vector<double>, std::vector<std::string>>;
/// Sets one option of `format` from its front-end key. Throws std::invalid_argument naming the
/// value and the limit for an unknown key, a value of the wrong kind, or one out of range
/// (e.g. "must be > 0 (m)"); callers add the file and key.
void set_reader_option(TrajectoryReaderOptions& options, TrajectoryFormat format, const std::string& key,
                       const ReaderOptionValue& value);

/// Reads `path` in `format`. Errors are the reader's std::invalid_argument (file:line: ...).
TrajectorySet read_trajectory_data(TrajectoryFormat format, const std::filesystem::path& path,
                                   const TrajectoryReaderOptions& options = {});

}  // namespace mast::fitting
