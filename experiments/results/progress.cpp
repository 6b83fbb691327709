#include "mast/experiments/results/progress.hpp"

#include <algorithm>
#include <atomic>
#include <cstdio>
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
    : start_(other.start_), out_(other.out_), enabled_(other.enabled_), total_(other.total_), done_(other.done_),
      last_width_(other.last_width_), label_(std::move(other.label_)) {
  other.enabled_ = false;
}

Progress::~Progress() { finish(); }

void Progress::step(const std::string& detail) {
  std::lock_guard lock(m_);
  ++done_;
  print(detail);
}

void Progress::update(const std::string& detail) {
  std::lock_guard lock(m_);
  print(detail);
}

void Progress::step_with_rate() {
  std::lock_guard lock(m_);
  ++done_;
  if (!enabled_) return;
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = static_cast<double>(done_) / std::max(s, 1e-9);
  char detail[96];
  std::snprintf(detail, sizeof detail, "%.2f per s, %.0f s left", rate,
                static_cast<double>(total_ > done_ ? total_ - done_ : 0) / std::max(rate, 1e-9));
  print(detail);
}

void Progress::print(const std::string& detail) {
  if (!enabled_ || out_ == nullptr) return;
  std::string line = "[";
  line += std::to_string(done_);
  if (total_) {
    line += '/';
    line += std::to_string(total_);
  }
  line += "] ";
  line += label_;
  if (!detail.empty()) {
    line += ": ";
    line += detail;
  }
  const std::size_t width = line.size();
  if (width < last_width_) line.append(last_width_ - width, ' ');
  last_width_ = width;
  *out_ << "\r" << line << std::flush;
}

void Progress::finish() {
  std::lock_guard lock(m_);
  if (enabled_ && out_ != nullptr && last_width_ > 0) *out_ << "\n" << std::flush;
  last_width_ = 0;
}

}  // namespace mast::experiments
