#pragma once
// Runs the `mast` program built with the tests (MAST_BINARY) as a user would, and returns its
// exit code and output. By default stderr is merged into `out`; with separate_stderr it goes to
// `err` (for tests that parse stdout as JSON and check the messages on stderr).
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace mast::testing {

struct MastRun {
  int code = -1;    // exit code, -1 if the program did not exit normally
  std::string out;  // stdout (and stderr unless separate_stderr)
  std::string err;  // stderr when separate_stderr
};

/// `env`: assignments put before the program, e.g. "MAST_PYTHON=/bin/false".
inline MastRun run_mast(const std::string& args, bool separate_stderr = false, const std::string& env = "") {
  namespace fs = std::filesystem;
  const fs::path err_file =
      fs::temp_directory_path() / ("mast_test_stderr_" + std::to_string(::getpid()));
  const std::string cmd = (env.empty() ? std::string() : "env " + env + " ") + std::string(MAST_BINARY) + " " + args +
                          (separate_stderr ? " 2>" + err_file.string() : std::string(" 2>&1"));
  MastRun r;
  FILE* pipe = ::popen(cmd.c_str(), "r");
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), pipe)) r.out += buf.data();
  const int status = ::pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (separate_stderr) {
    std::ifstream in(err_file);
    r.err.assign(std::istreambuf_iterator<char>(in), {});
    fs::remove(err_file);
  }
  return r;
}

}  // namespace mast::testing
