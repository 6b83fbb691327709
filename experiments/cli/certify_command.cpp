#include "mast/experiments/cli/certify_command.hpp"

#include <iomanip>
#include <iostream>

#include "mast/experiments/consensus/mode_family_config.hpp"
#include "mast/experiments/results/certificate_json.hpp"
#include "mast/experiments/results/lyapunov_certificate_json.hpp"
#include "mast/experiments/results/output_directory.hpp"
#include "mast/experiments/results/provenance.hpp"
#include "mast/experiments/results/progress.hpp"

namespace mast::experiments {
CLI::App* add_certify_command(CLI::App& app, CertifyArgs& args) {
  auto* cmd = app.add_subcommand("certify", "Dwell-time certificates of a family of switched linear modes "
                                            "([[modes]] A = [[..]] or a generated [family])");
  cmd->add_option("file", args.file, "Mode family (TOML)")->required();
  cmd->add_flag("--json", args.json, "Print one JSON object");
  cmd->add_option("--certificate", args.certificate,
                  "Also write the Lyapunov certificates (P_i, slacks, T) to this JSON file, for `mast check-certificate`");
  return cmd;
}

int run_certify_command(const CertifyArgs& args) {
  ModeFamilyConfig cfg = load_mode_family(args.file);
  // At most five certificates and the polynomial degrees, each a line on a terminal: a large family takes minutes.
  Progress progress = Progress::on_stderr(5 + static_cast<int>(cfg.options.polynomial_half_degrees.size()), "certify");
  cfg.options.on_stage = [&](const std::string& stage) { progress.step(stage); };
  const auto c = problems::certify_dwell_time(cfg.family, cfg.options);
  progress.finish();
  if (!args.certificate.empty())
    write_lyapunov_certificates(args.certificate, problems::lyapunov_certificates(cfg.family, c));
  const auto j = certificate_json(cfg.family, c);
  if (args.json) {
    nlohmann::json out = j;
    out["provenance"] = provenance(read_file(args.file).value_or(""), 0);  // the mode family is the config
    out["schema_version"] = schema_version;
    std::cout << std::setprecision(10) << out.dump(2) << "\n";
    return 0;
  }
  const auto show = [](const nlohmann::json& v) { return v.is_null() ? std::string("not computed") : v.dump() + " s"; };
  std::cout << args.file << ": " << cfg.family.modes.size() << " modes of dimension " << cfg.family.dimension() << "\n"
            << "  morse (a)            " << show(j["morse"]) << "\n"
            << "  lyapunov (b)         " << show(j["lyapunov"]) << "\n"
            << "  lmi (c)              " << show(j["lmi"]) << "\n"
            ;
  for (const auto& p : j["polynomial"])
    std::cout << "  polynomial degree " << std::left << std::setw(3) << p["degree"].get<int>() << std::right
              << show(p["dwell_time"]) << "\n";
  std::cout << "  common lyapunov (d)  "
            << (j["common_lyapunov"].is_null() ? "not computed"
                                               : j["common_lyapunov"]["feasible"].get<bool>() ? "feasible" : "infeasible")
            << "\n"
            << "  lower bound (e)      " << show(j["lower_bound"]) << "\n";
  if (!j["witness"].is_null()) std::cout << "  witness              " << j["witness"].dump() << "\n";
  if (!c.lmi_basis.empty() && c.lmi_basis != "full") std::cout << "  lmi over a " << c.lmi_basis << "\n";
  for (const auto& s : c.skipped) std::cout << "  skipped: " << s << "\n";
  std::cout << "  dwell time " << c.dwell_time << " s (" << c.best << "): " << c.status << "\n";
  return 0;
}

}  // namespace mast::experiments
