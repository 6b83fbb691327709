#include "mast/experiments/results/output_directory.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <csignal>
#include <fcntl.h>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <unistd.h>

namespace mast::experiments {
namespace fs = std::filesystem;
namespace {

[[noreturn]] void fail_errno(const std::string& what, const fs::path& path) {
  throw IoError(what + " " + path.string() + ": " + std::strerror(errno));
}

// renameat2(RENAME_EXCHANGE) swaps two paths in one step; glibc 2.36 declares it in <stdio.h>.
bool exchange(const fs::path& a, const fs::path& b) {
  return ::renameat2(AT_FDCWD, a.c_str(), AT_FDCWD, b.c_str(), RENAME_EXCHANGE) == 0;
}

// Staging folders "<prefix><pid>" (and "<prefix><pid>.previous") left by runs that were killed:
// removed when that process no longer exists. A live process's folder is never touched.
void remove_stale_staging(const fs::path& parent, const std::string& prefix) {
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(parent, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    std::string digits = name.substr(prefix.size());
    if (const auto dot = digits.find('.'); dot != std::string::npos) {
      if (digits.substr(dot) != ".previous") continue;
      digits.resize(dot);
    }
    if (digits.empty() || digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos) continue;
    const pid_t pid = static_cast<pid_t>(std::stol(digits));
    if (pid == ::getpid() || ::kill(pid, 0) == 0 || errno != ESRCH) continue;
    std::error_code remove_ec;
    fs::remove_all(entry.path(), remove_ec);
  }
}

}  // namespace

void write_file_atomically(const fs::path& path, const std::string& content) {
  const fs::path tmp = path.parent_path() / ("." + path.filename().string() + ".tmp-" +
                                             std::to_string(::getpid()));
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail_errno("cannot create", tmp);
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int saved = errno;
      ::close(fd);
      ::unlink(tmp.c_str());
      errno = saved;
      fail_errno("cannot write", tmp);
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    ::unlink(tmp.c_str());
    fail_errno("cannot flush", tmp);
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    ::unlink(tmp.c_str());
    fail_errno("cannot rename into", path);
  }
}

StagedOutput::StagedOutput(fs::path destination) : destination_(std::move(destination)) {
  if (destination_.filename().empty()) destination_ = destination_.parent_path();
  fs::path parent = destination_.parent_path();
  if (parent.empty()) parent = ".";
  fs::create_directories(parent);
  const std::string prefix = "." + destination_.filename().string() + ".partial-";
  staging_ = parent / (prefix + std::to_string(::getpid()));
  remove_stale_staging(parent, prefix);
  fs::remove_all(staging_);
  fs::create_directory(staging_);
}

StagedOutput::~StagedOutput() {
  if (!committed_) {
    std::error_code ec;
    fs::remove_all(staging_, ec);
  }
}

void StagedOutput::write(const std::string& name, const std::string& content) const {
  write_file_atomically(staging_ / name, content);
}

void StagedOutput::commit_to(const fs::path& destination) {
  if (fs::exists(destination)) {
    if (!fs::is_directory(destination)) {
      throw IoError("output path " + destination.string() + " exists and is not a folder");
    }
    if (exchange(staging_, destination)) {
      committed_ = true;
      std::error_code ec;
      fs::remove_all(staging_, ec);  // now holds the previous results; a leftover is harmless
      return;
    }
    if (errno != EINVAL && errno != ENOSYS) fail_errno("cannot swap results into", destination);
    // The file system cannot exchange: move the old folder aside first, then replace it.
    const fs::path aside = staging_.string() + ".previous";
    if (::rename(destination.c_str(), aside.c_str()) != 0) fail_errno("cannot move aside", destination);
    if (::rename(staging_.c_str(), destination.c_str()) != 0) {
      const int saved = errno;
      ::rename(aside.c_str(), destination.c_str());  // put the previous results back
      errno = saved;
      fail_errno("cannot move results to", destination);
    }
    committed_ = true;
    std::error_code ec;
    fs::remove_all(aside, ec);
    return;
  }
  if (::rename(staging_.c_str(), destination.c_str()) != 0) fail_errno("cannot move results to", destination);
  committed_ = true;
}

std::optional<std::string> read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  return std::string(std::istreambuf_iterator<char>(in), {});
}

}  // namespace mast::experiments
