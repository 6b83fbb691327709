#include "mast/experiments/results/progress.hpp"

#include <atomic>
#include <iostream>
#include <unistd.h>

namespace mast::experiments {
namespace {
std::atomic<bool> allowed{true};
}  // namespace

void set_progress_allowed(bool a) { allowed = a; }
bool progress_allowed() { return allowed; }
bool stderr_is_terminal() { return isatty(STDERR_FILENO) == 1; }

Progress::Progress(std::ostream& out, bool enabled, std::size_t total, std::string label)
    : out_(&out), enabled_(enabled), total_(total), label_(std::move(label)) {}

Progress Progress::on_stderr(std::size_t total, std::string label) {
  return Progress(std::cerr, progress_allowed() && stderr_is_terminal(), total, std::move(label));
}

Progress::Progress(Progress&& other) noexcept
    : out_(other.out_), enabled_(other.enabled_), total_(other.total_), done_(other.done_),
      last_width_(other.last_width_), label_(std::move(other.label_)) {
  other.enabled_ = false;
}

Progress::~Progress() { finish(); }

void Progress::step(const std::string& detail) {
  ++done_;
  if (!enabled_ || out_ == nullptr) return;
  std::string line = "[" + std::to_string(done_) + (total_ ? "/" + std::to_string(total_) : "") + "] " + label_;
  if (!detail.empty()) line += ": " + detail;
  const std::size_t width = line.size();
  if (width < last_width_) line.append(last_width_ - width, ' ');
  last_width_ = width;
  *out_ << "\r" << line << std::flush;
}

void Progress::finish() {
  if (enabled_ && out_ != nullptr && last_width_ > 0) *out_ << "\n" << std::flush;
  last_width_ = 0;
}

}  // namespace mast::experiments
