#pragma once
// How the `mast` command line ends: its exit codes, and an error as text on stderr or, with
// --json, as one JSON object on stdout (the message, and the file, line and column it names).
#include <nlohmann/json.hpp>
#include <string>

namespace mast::experiments {

enum ExitCode : int {
  exit_ok = 0,
  exit_failed = 1,     // a run, check or solve that failed (its status is printed and recorded)
  exit_bad_input = 2,  // a flag, config or data file that is malformed or out of range
  exit_io = 3,         // a file that cannot be read or written (permissions, disk full)
  exit_internal = 4,   // anything else: a bug in mast, to be reported
};

/// {"error": {"message", "exit_code", "file", "line", "column"}}; the location comes from the
/// message's "file:line:column: " or "file:line: " prefix (null where the message has none).
nlohmann::json error_json(const std::string& message, int exit_code);

/// Prints the error (stderr "mast: message", or error_json on stdout) and returns exit_code.
int report_error(bool json, int exit_code, const std::string& message);

}  // namespace mast::experiments
