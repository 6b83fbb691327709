#pragma once
// `mast check-certificate FILE.json [--json]`: verifies every Lyapunov certificate of a file
// written by `mast certify --certificate` (format: docs/certificate_format.md) with the rigorous
// checker of problems/dwell_time/certificate_check.hpp, which needs no SDP solver.
#include <CLI/CLI.hpp>
#include <string>

namespace mast::experiments {

struct CheckCertificateArgs {
  std::string file;
  bool json = false;
};

CLI::App* add_check_certificate_command(CLI::App& app, CheckCertificateArgs& args);
/// Exit code: 0 every certificate verified, 1 one rejected (or none in the file), 2 a malformed
/// or inconsistent file (the message names the file and the JSON path), 3 an unreadable file.
int run_check_certificate_command(const CheckCertificateArgs& args);

}  // namespace mast::experiments
