#pragma once
// Where a result came from: enough to reproduce it (version, revision, config hash, seed,
// library versions, compiler and build type, the command line, the data files read) and to
// tell two runs apart.
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace mast::experiments {

/// The top-level "schema_version" of summary.json and of the JSON of `mast fit` and
/// `mast certify --json`: raised whenever a field is renamed, moved or changes meaning (adding a
/// field keeps it).
inline constexpr int schema_version = 1;

const char* mast_version();
const char* git_revision();  // generated at build time (cmake/write_revision.cmake)
/// "gcc 12.2.0", "clang 14.0.6": the compiler of this build, from its predefined macros.
std::string compiler();
/// CMAKE_BUILD_TYPE of this build ("Release", "Debug", ...; "unknown" when none was set).
const char* build_type();

/// The command line recorded in provenance: the `mast` program sets its argv (joined by
/// spaces, arguments with spaces or quotes single-quoted); "library call" when never set.
void set_command_line(int argc, const char* const* argv);
void set_command_line(const std::string& line);
std::string command_line();

/// {"path", "sha256", "bytes"} of a data file a run reads; throws InputError when it cannot be
/// read.
nlohmann::json data_file_record(const std::filesystem::path& file);

/// Collects the data files read on this thread while it lives: a run's config is loaded inside
/// one, and whatever reads a data file calls record_data_file. Scopes nest (the innermost
/// collects); not copyable.
class DataFileLog {
 public:
  DataFileLog();
  ~DataFileLog();
  DataFileLog(const DataFileLog&) = delete;
  DataFileLog& operator=(const DataFileLog&) = delete;
  /// The records in the order read, each file once.
  const nlohmann::json& files() const { return files_; }

 private:
  friend void record_data_file(const std::filesystem::path& file);
  nlohmann::json files_ = nlohmann::json::array();
  DataFileLog* outer_;
};

/// Adds data_file_record(file) to this thread's innermost DataFileLog (none: does nothing).
void record_data_file(const std::filesystem::path& file);

/// {"mast_version", "git_revision", "config_sha256", "seed", "started_utc", "libraries": {...},
///  "compiler", "build_type", "command_line", "data_files": [data_file_record...]}
nlohmann::json provenance(const std::string& config_text, std::uint64_t seed,
                          const nlohmann::json& data_files = nlohmann::json::array());

}  // namespace mast::experiments
