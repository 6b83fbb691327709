#include "mast/problems/dwell_time/lyapunov_certificate.hpp"

namespace mast::problems {
namespace {

LyapunovCertificate quadratic(const ModeFamily& family, const std::string& method, double dwell_time,
                              const std::vector<Eigen::MatrixXd>& p) {
  LyapunovCertificate c;
  c.method = method;
  c.modes = family.modes;
  c.names = family.names;
  c.dwell_time = dwell_time;
  c.half_degree = 1;
  c.p = p;
  const int n = family.dimension();
  for (std::size_t i = 0; i < family.modes.size(); ++i) c.flow_slack.push_back(Eigen::MatrixXd::Zero(n, n));
  if (p.size() > 1) {
    for (std::size_t i = 0; i < family.modes.size(); ++i)
      for (std::size_t j = 0; j < family.modes.size(); ++j)
        if (i != j) c.jumps.push_back({static_cast<int>(i), static_cast<int>(j), Eigen::MatrixXd::Zero(n, n)});
  }
  return c;
}

}  // namespace

std::vector<LyapunovCertificate> lyapunov_certificates(const ModeFamily& family, const DwellTimeCertificate& c) {
  std::vector<LyapunovCertificate> out;
  if (c.common_lyapunov && c.common_lyapunov->feasible)
    out.push_back(quadratic(family, "common lyapunov", 0, {c.common_lyapunov->p}));
  if (c.lmi && c.lmi->certificate.certified && family.modes.size() > 1)
    out.push_back(quadratic(family, "geromel-colaneri", c.lmi->dwell_time, c.lmi->certificate.p));
  for (const auto& b : c.polynomial) {
    if (!b.certificate.certified) continue;
    LyapunovCertificate k;
    k.method = "polynomial lyapunov";
    k.modes = family.modes;
    k.names = family.names;
    k.dwell_time = b.dwell_time;
    k.half_degree = b.half_degree;
    k.p = b.certificate.p;
    k.flow_slack = b.certificate.flow_slack;
    std::size_t next = 0;
    for (std::size_t i = 0; i < family.modes.size(); ++i)
      for (std::size_t j = 0; j < family.modes.size(); ++j)
        if (i != j) k.jumps.push_back({static_cast<int>(i), static_cast<int>(j), b.certificate.jump_slack[next++]});
    out.push_back(std::move(k));
  }
  return out;
}

}  // namespace mast::problems
