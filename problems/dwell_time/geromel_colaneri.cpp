#include "mast/problems/dwell_time/geromel_colaneri.hpp"

#include <Eigen/Eigenvalues>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>

#include "mast/problems/dwell_time/dwell_time_bisection.hpp"
#include "mast/problems/dwell_time/morse_bound.hpp"
#include "mast/solvers/sdp/lmi_problem.hpp"

namespace mast::problems {
namespace {

using solvers::LmiExpression;

std::string mode_name(const std::vector<std::string>& names, std::size_t s) {
  return s < names.size() && !names[s].empty() ? names[s] : "mode " + std::to_string(s + 1);
}

void require_family(const std::vector<Eigen::MatrixXd>& modes, const std::vector<std::string>& names) {
  if (modes.empty()) throw std::invalid_argument("dwell time: the family has no modes");
  for (std::size_t s = 0; s < modes.size(); ++s) {
    require_hurwitz(modes[s], mode_name(names, s));
    if (modes[s].rows() != modes[0].rows())
      throw std::invalid_argument(mode_name(names, s) + " has size " + std::to_string(modes[s].rows()) +
                                  "; every mode must have the size of the first, " +
                                  std::to_string(modes[0].rows()));
  }
}

double min_eig(const Eigen::MatrixXd& m) {
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(m, Eigen::EigenvaluesOnly).eigenvalues()(0);
}
double max_eig(const Eigen::MatrixXd& m) {
  const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(m, Eigen::EigenvaluesOnly).eigenvalues();
  return ev(ev.size() - 1);
}

// One P of the margin problem: a full symmetric variable, or sum_k y_k B_k over a basis.
class LyapunovMatrix {
 public:
  LyapunovMatrix(solvers::LmiProblem& lmi, int n, const std::string& name, const std::vector<Eigen::MatrixXd>* basis)
      : basis_(basis) {
    if (!basis_) {
      full_ = lmi.add_symmetric(n, name);
      return;
    }
    for (std::size_t k = 0; k < basis_->size(); ++k) y_.push_back(lmi.add_scalar(name + "[" + std::to_string(k) + "]"));
  }
  // expression += s M'P M (M = I when empty).
  void add(LmiExpression& e, double s, const Eigen::MatrixXd& m = {}) const {
    if (!basis_) {
      if (m.size() == 0) e.matrix(full_, s);
      else e.congruence(full_, m, s);
      return;
    }
    for (std::size_t k = 0; k < y_.size(); ++k)
      e.scalar(y_[k], m.size() == 0 ? Eigen::MatrixXd(s * (*basis_)[k])
                                    : Eigen::MatrixXd(s * m.transpose() * (*basis_)[k] * m));
  }
  // expression += s (A'P + P A).
  void add_lyapunov(LmiExpression& e, const Eigen::MatrixXd& a, double s) const {
    if (!basis_) {
      e.lyapunov(full_, a, s);
      return;
    }
    for (std::size_t k = 0; k < y_.size(); ++k) {
      const Eigen::MatrixXd& b = (*basis_)[k];
      e.scalar(y_[k], Eigen::MatrixXd(s * (a.transpose() * b + b * a)));
    }
  }
  bool structured() const { return basis_ != nullptr; }
  // 1x1 expression += s trace(P), for a basis.
  void add_trace(LmiExpression& e, double s) const {
    for (std::size_t k = 0; k < y_.size(); ++k)
      e.scalar(y_[k], Eigen::MatrixXd::Constant(1, 1, s * (*basis_)[k].trace()));
  }
  Eigen::MatrixXd value(const solvers::LmiProblem& lmi, const Eigen::VectorXd& y) const {
    if (!basis_) return lmi.value(full_, y);
    Eigen::MatrixXd p = Eigen::MatrixXd::Zero((*basis_)[0].rows(), (*basis_)[0].cols());
    for (std::size_t k = 0; k < y_.size(); ++k) p += lmi.value(y_[k], y) * (*basis_)[k];
    return p;
  }

 private:
  const std::vector<Eigen::MatrixXd>* basis_ = nullptr;
  solvers::SymmetricVariable full_;
  std::vector<solvers::ScalarVariable> y_;
};

// maximise t s.t. I ⪰ P_s ⪰ t I, A_s'P_s + P_s A_s ⪯ -t I and, with jumps, the jump LMIs at T.
// One P for every mode when `common`. Over a basis (large modes, where each block costs dense
// products of its full size in every interior-point iteration) two blocks per P are dropped:
// P_s ≻ 0 follows from the decrease LMI since A_s is Hurwitz (and is still checked), and the
// normalisation is trace(P_s) <= n, a 1x1 block.
struct MarginProblem {
  solvers::LmiProblem lmi;
  solvers::ScalarVariable t;
  std::vector<LyapunovMatrix> p;
};

MarginProblem margin_problem(const std::vector<Eigen::MatrixXd>& modes, const std::vector<std::string>& names,
                             bool common, double dwell_time, const LyapunovBasis& basis) {
  const int n = static_cast<int>(modes[0].rows());
  if (!basis.empty() && basis.per_mode.size() != modes.size())
    throw std::invalid_argument("Geromel-Colaneri: " + std::to_string(basis.per_mode.size()) +
                                " Lyapunov bases for " + std::to_string(modes.size()) + " modes");
  MarginProblem m;
  m.t = m.lmi.add_scalar("t");
  m.lmi.add_objective(m.t, -1);
  const std::size_t count = common ? 1 : modes.size();
  for (std::size_t s = 0; s < count; ++s) {
    const std::string pn = common ? "P" : "P[" + mode_name(names, s) + "]";
    const std::vector<Eigen::MatrixXd>* b = basis.empty() ? nullptr : (common ? &basis.common : &basis.per_mode[s]);
    m.p.emplace_back(m.lmi, n, pn, b);
    if (m.p.back().structured()) {
      LmiExpression trace(1);
      m.p.back().add_trace(trace.identity(n), -1);
      m.lmi.add_lmi("trace " + pn + " <= n", trace);
      continue;
    }
    LmiExpression lower(n), upper(n);
    m.p.back().add(lower, 1);
    m.lmi.add_lmi(pn + " >= t I", lower.scalar(m.t, -1));
    m.p.back().add(upper.identity(1), -1);
    m.lmi.add_lmi(pn + " <= I", upper);
  }
  for (std::size_t s = 0; s < modes.size(); ++s) {
    LmiExpression e(n);
    m.p[common ? 0 : s].add_lyapunov(e, modes[s], -1);
    m.lmi.add_lmi("decrease in " + mode_name(names, s), e.scalar(m.t, -1));
  }
  if (!common) {
    for (std::size_t i = 0; i < modes.size(); ++i) {
      const Eigen::MatrixXd e = (modes[i] * dwell_time).exp();
      for (std::size_t j = 0; j < modes.size(); ++j) {
        if (i == j) continue;
        LmiExpression jump(n);
        m.p[i].add(jump, 1);
        m.p[j].add(jump, -1, e);
        m.lmi.add_lmi("switch " + mode_name(names, i) + " -> " + mode_name(names, j), jump.scalar(m.t, -1));
      }
    }
  }
  return m;
}

}  // namespace

LmiCertificateCheck check_lmi_certificate(const std::vector<Eigen::MatrixXd>& modes,
                                          const std::vector<Eigen::MatrixXd>& p, double dwell_time) {
  if (p.size() != 1 && p.size() != modes.size())
    throw std::invalid_argument("LMI certificate: " + std::to_string(p.size()) + " matrices P for " +
                                std::to_string(modes.size()) + " modes (need one, or one per mode)");
  const auto pick = [&](std::size_t s) -> const Eigen::MatrixXd& { return p[p.size() == 1 ? 0 : s]; };
  LmiCertificateCheck c;
  c.min_eig_p = std::numeric_limits<double>::infinity();
  c.max_eig_lyapunov = -std::numeric_limits<double>::infinity();
  c.max_eig_jump = -std::numeric_limits<double>::infinity();
  for (const auto& ps : p) c.min_eig_p = std::min(c.min_eig_p, min_eig(0.5 * (ps + ps.transpose())));
  for (std::size_t s = 0; s < modes.size(); ++s) {
    const Eigen::MatrixXd l = modes[s].transpose() * pick(s) + pick(s) * modes[s];
    c.max_eig_lyapunov = std::max(c.max_eig_lyapunov, max_eig(0.5 * (l + l.transpose())));
  }
  if (p.size() > 1) {
    for (std::size_t i = 0; i < modes.size(); ++i) {
      const Eigen::MatrixXd e = (modes[i] * dwell_time).exp();
      for (std::size_t j = 0; j < modes.size(); ++j) {
        if (i == j) continue;
        const Eigen::MatrixXd d = e.transpose() * p[j] * e - p[i];
        c.max_eig_jump = std::max(c.max_eig_jump, max_eig(0.5 * (d + d.transpose())));
      }
    }
  }
  return c;
}

GeromelColaneriTest geromel_colaneri_test(const std::vector<Eigen::MatrixXd>& modes, double dwell_time,
                                          const GeromelColaneriOptions& o,
                                          const std::vector<std::string>& names) {
  require_family(modes, names);
  if (!(dwell_time >= 0) || !std::isfinite(dwell_time)) {
    std::ostringstream m;
    m << "Geromel-Colaneri: dwell time " << dwell_time << " s must be finite and >= 0";
    throw std::invalid_argument(m.str());
  }
  const LyapunovBasis basis =
      o.basis.empty() ? o.basis : jump_image_bases(modes, o.basis, dwell_time, o.jump_image_levels);
  auto problem = margin_problem(modes, names, false, dwell_time, basis);
  const auto r = solvers::solve_lmi(problem.lmi, o.lmi);
  GeromelColaneriTest out;
  out.status = r.status;
  out.message = r.solver_message;
  out.iterations = r.iterations;
  for (const auto& b : basis.per_mode) out.unknowns.push_back(b.size());
  if (!r.success()) return out;
  out.margin = problem.lmi.value(problem.t, r.y);
  for (const auto& pv : problem.p) out.p.push_back(pv.value(problem.lmi, r.y));
  out.check = check_lmi_certificate(modes, out.p, dwell_time);
  out.certified = out.margin > o.margin_tolerance && out.check.passed();
  return out;
}

// Feasibility is monotone in T (bisect_dwell_time): if P_i certify T, they certify every T' = T + s, because
//   exp(A_i'T') P_j exp(A_i T') = exp(A_i's) [exp(A_i'T) P_j exp(A_i T)] exp(A_i s)
//                               ≺ exp(A_i's) P_i exp(A_i s) ⪯ P_i,
// the last step since d/ds exp(A_i's) P_i exp(A_i s) = exp(A_i's)(A_i'P_i + P_i A_i)exp(A_i s) ≺ 0.
// The numerical test (margin > tolerance, strict check) is monotone only up to that tolerance, so
// the bisection keeps the invariant "hi is certified" and returns hi: whatever happens near the
// threshold, the reported T carries a certificate that was checked independently.
GeromelColaneriBound geromel_colaneri_bound(const std::vector<Eigen::MatrixXd>& modes,
                                            const GeromelColaneriOptions& o,
                                            const std::vector<std::string>& names) {
  require_family(modes, names);
  if (!(o.relative_tolerance > 0) || o.max_doublings < 0 || o.max_bisections < 0 || !(o.upper_bound >= 0) ||
      !std::isfinite(o.upper_bound))
    throw std::invalid_argument("Geromel-Colaneri: need relative_tolerance > 0, a finite upper_bound >= 0 "
                                "and max_doublings, max_bisections >= 0");
  GeromelColaneriBound out;
  const std::function<GeromelColaneriTest(double)> test = [&](double tau) {
    auto r = geromel_colaneri_test(modes, tau, o, names);
    ++out.solves;
    out.total_iterations += r.iterations;
    if (o.on_step) {
      std::ostringstream s;
      s << "T = " << tau << " s " << (r.certified ? "certified" : "not certified");
      o.on_step(s.str());
    }
    return r;
  };
  if (modes.size() == 1) {  // no switching: the Lyapunov LMI alone, dwell time 0
    out.certificate = test(0);
    if (!out.certificate.certified)
      throw std::runtime_error("Geromel-Colaneri: no Lyapunov certificate for the single mode (" +
                               out.certificate.message + ")");
    return out;
  }
  // T = 0 is never certified for two or more modes (P_j ≺ P_i and P_i ≺ P_j), so lo = 0 is an
  // uncertified end without a solve. The upper end: the caller's (e.g. the Morse bound, a valid
  // dwell time though not necessarily one these LMIs certify), else the slowest mode's time
  // constant; either is doubled until certified. (Computing the Morse bound here would cost
  // seconds; one LMI solve costs about a millisecond for small modes.)
  const auto b = bisection_settings(o, "Geromel-Colaneri", slowest_time_constant(modes));
  auto r = bisect_dwell_time<GeromelColaneriTest>(b, test, message_and_margin<GeromelColaneriTest>);
  out.dwell_time = r.certified;
  out.uncertified_below = r.uncertified_below;
  out.cut_short = r.cut_short;
  out.certificate = std::move(r.at);
  return out;
}

CommonLyapunov common_lyapunov(const std::vector<Eigen::MatrixXd>& modes, const GeromelColaneriOptions& o,
                               const std::vector<std::string>& names) {
  require_family(modes, names);
  auto problem = margin_problem(modes, names, true, 0, o.basis);
  const auto r = solvers::solve_lmi(problem.lmi, o.lmi);
  CommonLyapunov out;
  out.status = r.status;
  out.message = r.solver_message;
  out.iterations = r.iterations;
  out.dwell_time = std::numeric_limits<double>::infinity();
  if (!r.success()) return out;
  out.margin = problem.lmi.value(problem.t, r.y);
  out.p = problem.p[0].value(problem.lmi, r.y);
  out.check = check_lmi_certificate(modes, {out.p}, 0);
  out.feasible = out.margin > o.margin_tolerance && out.check.passed();
  if (out.feasible) out.dwell_time = 0;
  return out;
}

}  // namespace mast::problems
