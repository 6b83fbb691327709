#include "mast/experiments/cli/check_certificate_command.hpp"

#include <chrono>
#include <iostream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "mast/experiments/cli/exit_status.hpp"
#include "mast/experiments/config/config_error.hpp"
#include "mast/experiments/results/json_number.hpp"
#include "mast/experiments/results/lyapunov_certificate_json.hpp"
#include "mast/problems/dwell_time/certificate_check.hpp"

namespace mast::experiments {
namespace {

nlohmann::json inequality_json(const problems::InequalityCheck& q) {
  return {{"name", q.name},
          {"passed", q.passed},
          {"margin", number_or_null(q.margin)},
          {"enclosure_radius", number_or_null(q.enclosure_radius)},
          {"slack_defect", number_or_null(q.slack_defect)}};
}

}  // namespace

CLI::App* add_check_certificate_command(CLI::App& app, CheckCertificateArgs& args) {
  auto* cmd = app.add_subcommand("check-certificate",
                                 "Verify the Lyapunov certificates of a file from `mast certify --certificate`, "
                                 "rigorously (interval enclosures, exact integer positivity tests), without an SDP solver");
  cmd->add_option("file", args.file, "Certificate file (JSON)")->required();
  cmd->add_flag("--json", args.json, "Print one JSON object");
  return cmd;
}

int run_check_certificate_command(const CheckCertificateArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  const auto certificates = read_lyapunov_certificates(args.file);
  std::vector<problems::CertificateVerdict> verdicts;
  for (std::size_t k = 0; k < certificates.size(); ++k) {
    try {
      verdicts.push_back(problems::verify_certificate(certificates[k]));
    } catch (const std::invalid_argument& e) {
      throw InputError(args.file + ": certificates[" + std::to_string(k) + "]: " + e.what());
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  bool all = !certificates.empty();
  for (const auto& v : verdicts) all = all && v.verified;

  if (args.json) {
    nlohmann::json list = nlohmann::json::array();
    for (std::size_t k = 0; k < verdicts.size(); ++k) {
      const auto& v = verdicts[k];
      nlohmann::json ineq = nlohmann::json::array();
      for (const auto& q : v.inequalities) ineq.push_back(inequality_json(q));
      list.push_back({{"method", certificates[k].method},
                      {"half_degree", certificates[k].half_degree},
                      {"dwell_time", certificates[k].dwell_time},
                      {"verified", v.verified},
                      {"smallest_margin", number_or_null(v.smallest_margin)},
                      {"smallest_at", v.smallest_at},
                      {"first_failure", v.first_failure ? inequality_json(*v.first_failure) : nlohmann::json()},
                      {"inequalities", std::move(ineq)}});
    }
    std::cout << nlohmann::json{{"file", args.file}, {"verified", all}, {"seconds", seconds}, {"certificates", std::move(list)}}
                     .dump(2)
              << "\n";
    return all ? exit_ok : exit_failed;
  }
  std::cout << args.file << ": " << certificates.size() << " certificate" << (certificates.size() == 1 ? "" : "s") << "\n";
  if (certificates.empty()) std::cout << "  none to check: nothing is verified\n";
  for (std::size_t k = 0; k < verdicts.size(); ++k) {
    const auto& c = certificates[k];
    const auto& v = verdicts[k];
    std::cout << "  " << c.method << " (N = " << c.half_degree << ", T = " << c.dwell_time << " s): ";
    if (v.verified) std::cout << "verified, smallest margin " << v.smallest_margin << " at " << v.smallest_at << "\n";
    else std::cout << "REJECTED: " << v.first_failure->name << " fails, margin " << v.first_failure->margin << "\n";
  }
  return all ? exit_ok : exit_failed;
}

}  // namespace mast::experiments
