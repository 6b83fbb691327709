#include "mast/experiments/results/provenance.hpp"

#include <chrono>
#include <ctime>
#include <mutex>

#include "mast/common/text.hpp"
#include "mast/experiments/config/config_error.hpp"
#include "mast/experiments/results/output_directory.hpp"
#include "mast/experiments/results/sha256.hpp"
#include "mast/solvers/library_versions.hpp"
#include "mast/version.hpp"

#ifndef MAST_BUILD_TYPE
#define MAST_BUILD_TYPE "unknown"
#endif

namespace mast::experiments {
namespace {

thread_local DataFileLog* current_log = nullptr;

std::mutex command_line_mutex;
std::string& recorded_command_line() {
  static std::string line = "library call";
  return line;
}

// An argument as a shell would need it: bare when it has no special characters.
std::string quoted(const std::string& arg) {
  if (!arg.empty() && arg.find_first_of(" \t\n'\"\\$`*?[]{}()<>|&;#~") == std::string::npos) return arg;
  return common::shell_quote(arg);
}

}  // namespace

const char* mast_version() { return MAST_VERSION_STRING; }

std::string compiler() {
#if defined(__clang__)
  return "clang " + std::to_string(__clang_major__) + "." + std::to_string(__clang_minor__) + "." +
         std::to_string(__clang_patchlevel__);
#elif defined(__GNUC__)
  return "gcc " + std::to_string(__GNUC__) + "." + std::to_string(__GNUC_MINOR__) + "." +
         std::to_string(__GNUC_PATCHLEVEL__);
#else
  return "unknown";
#endif
}

const char* build_type() { return MAST_BUILD_TYPE[0] != '\0' ? MAST_BUILD_TYPE : "unknown"; }

void set_command_line(int argc, const char* const* argv) {
  std::string line;
  for (int i = 0; i < argc; ++i) line += (i ? " " : "") + quoted(argv[i]);
  set_command_line(line);
}

void set_command_line(const std::string& line) {
  const std::lock_guard<std::mutex> lock(command_line_mutex);
  recorded_command_line() = line;
}

std::string command_line() {
  const std::lock_guard<std::mutex> lock(command_line_mutex);
  return recorded_command_line();
}

nlohmann::json data_file_record(const std::filesystem::path& file) {
  const auto content = read_file(file);
  if (!content) throw InputError(file.string() + ": cannot read data file");
  return {{"path", file.string()}, {"sha256", sha256_hex(*content)}, {"bytes", content->size()}};
}

DataFileLog::DataFileLog() : outer_(current_log) { current_log = this; }
DataFileLog::~DataFileLog() { current_log = outer_; }

void record_data_file(const std::filesystem::path& file) {
  if (current_log == nullptr) return;
  nlohmann::json record = data_file_record(file);
  for (const auto& r : current_log->files_)
    if (r == record) return;
  current_log->files_.push_back(std::move(record));
}

nlohmann::json provenance(const std::string& config_text, std::uint64_t seed, const nlohmann::json& data_files) {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char stamp[32];
  std::tm utc{};
  gmtime_r(&now, &utc);
  std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%SZ", &utc);
  nlohmann::json libs;
  for (const auto& [name, version] : solvers::library_versions()) libs[name] = version;
  return {{"mast_version", mast_version()},
          {"git_revision", git_revision()},
          {"config_sha256", sha256_hex(config_text)},
          {"seed", seed},
          {"started_utc", stamp},
          {"libraries", libs},
          {"compiler", compiler()},
          {"build_type", build_type()},
          {"command_line", command_line()},
          {"data_files", data_files.is_null() ? nlohmann::json::array() : data_files}};
}

}  // namespace mast::experiments
