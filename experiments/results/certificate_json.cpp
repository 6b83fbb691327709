#include "mast/experiments/results/certificate_json.hpp"

#include <cmath>

namespace mast::experiments {
namespace {

nlohmann::json check_json(const problems::LmiCertificateCheck& k) {
  return {{"min_eig_p", k.min_eig_p}, {"max_eig_lyapunov", k.max_eig_lyapunov},
          {"max_eig_jump", std::isfinite(k.max_eig_jump) ? nlohmann::json(k.max_eig_jump) : nlohmann::json()},
          {"passed", k.passed()}};
}

}  // namespace

nlohmann::json certificate_json(const problems::ModeFamily& family, const problems::DwellTimeCertificate& c) {
  using nlohmann::json;
  json j;
  j["dimension"] = family.dimension();
  j["modes"] = json::array();
  for (std::size_t s = 0; s < family.modes.size(); ++s) {
    json m = {{"name", family.names[s]},
              {"morse", {{"alpha", c.morse.modes[s].alpha}, {"chi", c.morse.modes[s].chi},
                         {"dwell_time", c.morse.modes[s].dwell_time}}}};
    if (c.lyapunov) {
      const auto& l = c.lyapunov->modes[s];
      m["lyapunov"] = {{"alpha", l.alpha}, {"chi", l.chi}, {"dwell_time", l.dwell_time}};
    }
    j["modes"].push_back(m);
  }
  j["morse"] = c.morse.dwell_time;
  j["lyapunov"] = c.lyapunov ? json(c.lyapunov->dwell_time) : json();
  j["lmi"] = c.lmi ? json(c.lmi->dwell_time) : json();
  if (c.lmi) {
    j["lmi_certificate"] = {{"margin", c.lmi->certificate.margin},
                            {"status", solvers::to_string(c.lmi->certificate.status)},
                            {"uncertified_below", c.lmi->uncertified_below},
                            {"solves", c.lmi->solves},
                            {"check", check_json(c.lmi->certificate.check)}};
  }
  j["polynomial"] = json::array();
  for (const auto& b : c.polynomial) {
    j["polynomial"].push_back({{"degree", 2 * b.half_degree},
                               {"dwell_time", b.dwell_time},
                               {"uncertified_below", b.uncertified_below},
                               {"monomials", b.monomials},
                               {"unknowns", b.unknowns},
                               {"margin", b.certificate.margin},
                               {"status", solvers::to_string(b.certificate.status)},
                               {"solves", b.solves},
                               {"cut_short", b.cut_short},
                               {"check", {{"min_eig_p", b.certificate.check.min_eig_p},
                                          {"max_eig_flow", b.certificate.check.max_eig_flow},
                                          {"max_eig_jump", b.certificate.check.max_eig_jump},
                                          {"max_slack_defect", b.certificate.check.max_slack_defect},
                                          {"passed", b.certificate.check.passed()}}}});
  }
  j["common_lyapunov"] = c.common_lyapunov
                             ? json{{"feasible", c.common_lyapunov->feasible},
                                    {"margin", c.common_lyapunov->margin},
                                    {"status", solvers::to_string(c.common_lyapunov->status)},
                                    {"check", check_json(c.common_lyapunov->check)}}
                             : json();
  j["lower_bound"] = c.lower_bound ? json(c.lower_bound->dwell_time) : json();
  if (c.lower_bound && c.lower_bound->found) {
    json names = json::array();
    for (int m : c.lower_bound->witness.modes) names.push_back(family.names[m]);
    j["witness"] = {{"modes", names}, {"durations", c.lower_bound->witness.durations},
                    {"spectral_radius", c.lower_bound->witness.spectral_radius}};
  } else {
    j["witness"] = json();
  }
  j["dwell_time"] = c.dwell_time;
  j["best"] = c.best;
  j["status"] = c.status;
  j["lmi_basis"] = c.lmi_basis.empty() ? json() : json(c.lmi_basis);
  j["skipped"] = c.skipped;

  return j;
}

nlohmann::json certificate_timing_json(const problems::DwellTimeCertificate& c) {
  nlohmann::json j;
  j["stage_seconds"] = nlohmann::json::object();
  for (const auto& [stage, seconds] : c.stage_seconds) j["stage_seconds"][stage] = seconds;
  return j;
}

}  // namespace mast::experiments
