#include "mast/experiments/cli/certify_command.hpp"

#include <iomanip>
#include <iostream>

#include "mast/experiments/config/config_error.hpp"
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
  cmd->add_option("--bounds", args.bounds,
                  "Comma-separated bounds to compute besides morse: lyapunov, lmi (with the common Lyapunov test), "
                  "polynomial, lower (default: the file's [certificate] keys, all of them unless turned off)");
  cmd->add_option("--time-limit", args.time_limit_s,
                  "Wall time, s, for each of the lmi, polynomial and lower-bound searches; one cut short keeps its "
                  "best certified value and says so")
      ->check(CLI::NonNegativeNumber);
  return cmd;
}

void select_bounds(const std::string& list, problems::DwellTimeCertificateOptions& o) {
  o.lyapunov = o.lmi = o.lower_bound = false;
  std::vector<int> degrees = o.polynomial_half_degrees;
  o.polynomial_half_degrees.clear();
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t end = std::min(list.find(',', start), list.size());
    const std::string name = list.substr(start, end - start);
    if (name == "lyapunov") o.lyapunov = true;
    else if (name == "lmi") o.lmi = true;
    else if (name == "polynomial") o.polynomial_half_degrees = degrees;
    else if (name == "lower") o.lower_bound = true;
    else if (name != "morse")
      throw InputError("--bounds: unknown bound '" + name + "'; known: morse, lyapunov, lmi, polynomial, lower");
    start = end + 1;
  }
  if (!o.polynomial_half_degrees.empty() && !o.lmi)
    throw InputError("--bounds: polynomial needs lmi (its bisection starts from the LMI's certificate)");
}

int run_certify_command(const CertifyArgs& args) {
  ModeFamilyConfig cfg = load_mode_family(args.file);
  if (!args.bounds.empty()) select_bounds(args.bounds, cfg.options);
  if (args.time_limit_s > 0) cfg.options.time_limit_s = args.time_limit_s;
  // One line per certificate and polynomial degree on a terminal, rewritten at each bisection
  // step: a large family takes minutes.
  Progress progress = Progress::on_stderr(5 + cfg.options.polynomial_half_degrees.size(), "certify");
  std::string stage_now;
  cfg.options.on_stage = [&](const std::string& stage) {
    stage_now = stage;
    progress.step(stage);
  };
  cfg.options.on_step = [&](const std::string& step) { progress.update(stage_now + ": " + step); };
  const auto c = problems::certify_dwell_time(cfg.family, cfg.options);
  progress.finish();
  if (!args.certificate.empty())
    write_lyapunov_certificates(args.certificate, problems::lyapunov_certificates(cfg.family, c));
  const auto j = certificate_json(cfg.family, c);
  if (args.json) {
    nlohmann::json out = j;
    out.update(certificate_timing_json(c));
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
