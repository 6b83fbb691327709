#pragma once
// `mast certify FILE.toml [--json]`: every dwell-time certificate of a switched family (Morse,
// Lyapunov, Geromel-Colaneri LMI, common Lyapunov function, lower bound from unstable periodic
// switching with its witness), from problems/dwell_time/dwell_time_certificate.hpp; with
// --certificate OUT.json also the matrices behind them (lyapunov_certificate_json.hpp). The file
// schema is in experiments/consensus/mode_family_config.hpp and docs/dwell_time.md.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <string>

#include "mast/problems/dwell_time/dwell_time_certificate.hpp"

namespace mast::experiments {

struct CertifyArgs {
  std::string file;
  bool json = false;
  std::string certificate;  // --certificate OUT.json: the Lyapunov certificates, for check-certificate
  std::string bounds;       // --bounds lyapunov,lmi,polynomial,lower (empty: the file's [certificate] choice)
  double time_limit_s = 0;  // --time-limit S per search (0: the file's, else none)
};

/// The certificates named in a --bounds list ("morse" is always computed: every other bound
/// starts from it). Throws InputError naming an unknown entry and the known ones.
void select_bounds(const std::string& list, problems::DwellTimeCertificateOptions& options);

CLI::App* add_certify_command(CLI::App& app, CertifyArgs& args);
/// Exit code: 0 certified, 2 bad input (the message names file:line and key).
int run_certify_command(const CertifyArgs& args);

}  // namespace mast::experiments
