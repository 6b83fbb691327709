#pragma once
// Results are written into a staging folder beside the destination and swapped into place only
// when the run has finished, so a killed or failed run never leaves a half-written result and
// never overwrites a good one. Single files are written with write-then-rename.
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>

namespace mast::experiments {

/// A results file or folder that cannot be created, written or moved into place (the CLI's exit
/// code 3). The message names the path and the system's reason.
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Writes `content` to `path` through a temporary file in the same folder and rename(2).
void write_file_atomically(const std::filesystem::path& path, const std::string& content);

/// The whole content of `path`, or nothing when it cannot be opened.
std::optional<std::string> read_file(const std::filesystem::path& path);

class StagedOutput {
 public:
  /// Creates `<parent>/.<name>.partial-<pid>` for a destination `<parent>/<name>`, after
  /// removing the staging folders of earlier runs into the same destination whose process is
  /// gone (killed runs).
  explicit StagedOutput(std::filesystem::path destination);
  StagedOutput(const StagedOutput&) = delete;
  StagedOutput& operator=(const StagedOutput&) = delete;
  /// Removes the staging folder unless commit() succeeded.
  ~StagedOutput();

  const std::filesystem::path& staging() const { return staging_; }
  const std::filesystem::path& destination() const { return destination_; }
  void write(const std::string& name, const std::string& content) const;
  /// Moves the staging folder to the destination (exchanging atomically with an existing one,
  /// which is then removed).
  void commit() { commit_to(destination_); }
  /// The same into another folder beside the destination (e.g. "<out>.failed").
  void commit_to(const std::filesystem::path& destination);

 private:
  std::filesystem::path destination_;
  std::filesystem::path staging_;
  bool committed_ = false;
};

}  // namespace mast::experiments
