#pragma once
// Progress of long work (many fits, a long certification, multi-start fits) as one line on
// stderr rewritten in place, "\r[k/n] label: detail", only when stderr is a terminal and the
// command line did not ask for quiet (--quiet, --json). Results never depend on it.
#include <chrono>
#include <cstddef>
#include <iosfwd>
#include <mutex>
#include <string>

namespace mast::experiments {

/// Whether progress lines may be shown at all (the `mast` program turns them off for --quiet,
/// --json and the commands that run configs in parallel threads). Default: allowed.
void set_progress_allowed(bool allowed);
bool progress_allowed();
/// isatty(stderr).
bool stderr_is_terminal();

class Progress {
 public:
  /// Writes to `out` only when `enabled`; `total` steps (0: unknown, "[k] label").
  Progress(std::ostream& out, bool enabled, std::size_t total, std::string label);
  /// On std::cerr, enabled when progress_allowed() and stderr_is_terminal().
  static Progress on_stderr(std::size_t total, std::string label);
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  Progress(Progress&& other) noexcept;  // the moved-from reporter prints nothing more
  ~Progress();  // finish()

  /// One more step done (or begun): rewrites the line, "\r[k/n] label: detail", padded with
  /// spaces over a longer previous line. Safe to call from several threads.
  void step(const std::string& detail = {});
  /// The current step's detail changes (a bisection inside a stage): rewrites the line, no step.
  void update(const std::string& detail);
  /// A step whose detail is the rate so far and the time left at that rate, for many equal
  /// steps (a sweep's points): "[k/n] label: 2.10 per s, 40 s left".
  void step_with_rate();
  /// Ends the line with a newline if anything was printed; later steps start a new line.
  void finish();
  bool enabled() const { return enabled_; }
  std::size_t done() const { return done_; }

 private:
  void print(const std::string& detail);  // with m_ held

  std::mutex m_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::ostream* out_;
  bool enabled_;
  std::size_t total_, done_ = 0, last_width_ = 0;
  std::string label_;
};

}  // namespace mast::experiments
