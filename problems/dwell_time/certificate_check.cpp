#include "mast/problems/dwell_time/certificate_check.hpp"

#include <gmpxx.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>

#include "mast/problems/dwell_time/interval_enclosure.hpp"
#include "mast/problems/dwell_time/power_vector.hpp"

namespace mast::problems {
namespace {

using RationalMatrix = std::vector<std::vector<mpq_class>>;

// Every finite double is a dyadic rational, and mpq_class converts it exactly.
mpq_class exact(double x) { return mpq_class(x); }

/// LDL' without pivoting: a symmetric S is positive definite iff every pivot is positive (the
/// pivots are the ratios of consecutive leading principal minors, Sylvester's criterion).
bool ldl_pivots_positive(RationalMatrix s) {
  const std::size_t d = s.size();
  for (std::size_t k = 0; k < d; ++k) {
    if (sgn(s[k][k]) <= 0) return false;
    for (std::size_t i = k + 1; i < d; ++i) {
      if (sgn(s[i][k]) == 0) continue;
      const mpq_class f = s[i][k] / s[k][k];
      for (std::size_t j = k + 1; j < d; ++j) s[i][j] -= f * s[k][j];
    }
  }
  return true;
}

/// S - shift I ≻ 0, exactly.
bool shifted_positive(const RationalMatrix& s, const mpq_class& shift) {
  RationalMatrix t = s;
  for (std::size_t k = 0; k < t.size(); ++k) t[k][k] -= shift;
  return ldl_pivots_positive(std::move(t));
}

RationalMatrix symmetric_part(const Eigen::MatrixXd& m) {
  const auto d = static_cast<std::size_t>(m.rows());
  RationalMatrix out(d, std::vector<mpq_class>(d));
  for (std::size_t i = 0; i < d; ++i)
    for (std::size_t j = 0; j < d; ++j) {
      out[i][j] = (exact(m(i, j)) + exact(m(j, i))) / 2;
    }
  return out;
}

double smallest_eigenvalue(const RationalMatrix& s) {
  const auto d = static_cast<Eigen::Index>(s.size());
  Eigen::MatrixXd m(d, d);
  for (Eigen::Index i = 0; i < d; ++i)
    for (Eigen::Index j = 0; j < d; ++j) m(i, j) = s[i][j].get_d();
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(m, Eigen::EigenvaluesOnly).eigenvalues()(0);
}

/// A double q with q^2 >= x, checked exactly.
double sqrt_upper(const mpq_class& x) {
  double q = std::sqrt(x.get_d());
  while (exact(q) * exact(q) < x) q = std::nextafter(q, std::numeric_limits<double>::infinity());
  return q;
}

/// The largest r >= 0 found with S - (base + r) I ≻ 0 proven, starting from 0.9 of the floating
/// estimate gap of lambda_min(S) - base, halving until proven, then bisecting a few steps towards
/// the last unproven value. Empty when not even r = 0 is proven.
std::optional<double> certified_margin(const RationalMatrix& s, const mpq_class& base, double gap) {
  if (!shifted_positive(s, base)) return std::nullopt;
  double lo = 0, hi = gap > 0 ? gap : 0;
  double r = 0.9 * gap;
  for (int k = 0; k < 60 && r > 0; ++k, r /= 2) {
    if (shifted_positive(s, base + exact(r))) {
      lo = r;
      break;
    }
    hi = r;
  }
  if (lo > 0) {
    for (int k = 0; k < 6 && hi > lo; ++k) {
      const double mid = lo + (hi - lo) / 2;
      if (shifted_positive(s, base + exact(mid))) lo = mid;
      else hi = mid;
    }
  }
  return lo;
}

/// "M ≺ 0" for the enclosure of M and the slack defect delta.
InequalityCheck check_negative(const std::string& name, const MatrixEnclosure& m, double delta) {
  InequalityCheck out;
  out.name = name;
  out.slack_defect = delta;
  if (!m.lower.allFinite() || !m.upper.allFinite() || !std::isfinite(delta)) {
    out.margin = -std::numeric_limits<double>::infinity();
    out.enclosure_radius = std::numeric_limits<double>::infinity();
    return out;
  }
  const auto d = static_cast<std::size_t>(m.lower.rows());
  // -Mc and R of the symmetric part (x'Mx depends on it alone), exactly.
  RationalMatrix minus_center(d, std::vector<mpq_class>(d));
  mpq_class radius_squares = 0;
  for (std::size_t i = 0; i < d; ++i)
    for (std::size_t j = 0; j < d; ++j) {
      const auto ii = static_cast<Eigen::Index>(i), jj = static_cast<Eigen::Index>(j);
      const mpq_class lo = (exact(m.lower(ii, jj)) + exact(m.lower(jj, ii))) / 2;
      const mpq_class hi = (exact(m.upper(ii, jj)) + exact(m.upper(jj, ii))) / 2;
      minus_center[i][j] = -(lo + hi) / 2;
      const mpq_class r = (hi - lo) / 2;
      radius_squares += r * r;
    }
  out.enclosure_radius = sqrt_upper(radius_squares);
  const mpq_class base = exact(out.enclosure_radius) + exact(delta);
  const double gap = smallest_eigenvalue(minus_center) - out.enclosure_radius - delta;
  const auto margin = certified_margin(minus_center, base, gap);
  out.passed = margin.has_value();
  out.margin = margin ? *margin : std::min(gap, 0.0);
  return out;
}

InequalityCheck check_positive(const std::string& name, const Eigen::MatrixXd& p) {
  InequalityCheck out;
  out.name = name;
  const RationalMatrix s = symmetric_part(p);
  const double lambda = smallest_eigenvalue(s);
  const auto margin = certified_margin(s, mpq_class(0), lambda);
  out.passed = margin.has_value();
  out.margin = margin ? *margin : std::min(lambda, 0.0);
  return out;
}

std::string mode_label(std::size_t i) { return "mode " + std::to_string(i + 1); }

void check_matrix(const std::string& what, const Eigen::MatrixXd& m, Eigen::Index size) {
  if (m.rows() != size || m.cols() != size)
    throw std::invalid_argument("certificate: " + what + " is " + std::to_string(m.rows()) + "x" +
                                std::to_string(m.cols()) + ", expected " + std::to_string(size) + "x" +
                                std::to_string(size));
  for (Eigen::Index i = 0; i < size; ++i)
    for (Eigen::Index j = 0; j < size; ++j)
      if (!std::isfinite(m(i, j)))
        throw std::invalid_argument("certificate: " + what + " entry (" + std::to_string(i) + ", " +
                                    std::to_string(j) + ") is " + std::to_string(m(i, j)) + ", must be finite");
}

void check_structure(const LyapunovCertificate& c) {
  if (c.modes.empty()) throw std::invalid_argument("certificate: no mode");
  const Eigen::Index n = c.modes[0].rows();
  if (n < 1) throw std::invalid_argument("certificate: mode 1 is empty");
  for (std::size_t i = 0; i < c.modes.size(); ++i) check_matrix(mode_label(i) + " A", c.modes[i], n);
  if (!c.names.empty() && c.names.size() != c.modes.size())
    throw std::invalid_argument("certificate: " + std::to_string(c.names.size()) + " names for " +
                                std::to_string(c.modes.size()) + " modes");
  if (c.half_degree < 1) throw std::invalid_argument("certificate: half degree N = " + std::to_string(c.half_degree) + ", must be >= 1");
  if (!std::isfinite(c.dwell_time) || c.dwell_time < 0)
    throw std::invalid_argument("certificate: dwell time T = " + std::to_string(c.dwell_time) + ", must be finite and >= 0");
  const std::uint64_t length = power_vector_size(static_cast<int>(n), c.half_degree);
  const PowerVector v(static_cast<int>(n), c.half_degree);  // throws above its size limit
  const auto d = static_cast<Eigen::Index>(length);
  const std::size_t m = c.modes.size();
  if (c.p.size() != m && c.p.size() != 1)
    throw std::invalid_argument("certificate: " + std::to_string(c.p.size()) + " matrices P for " + std::to_string(m) +
                                " modes, expected one per mode or one common");
  for (std::size_t i = 0; i < c.p.size(); ++i) check_matrix("P[" + std::to_string(i) + "]", c.p[i], d);
  if (c.flow_slack.size() != m)
    throw std::invalid_argument("certificate: " + std::to_string(c.flow_slack.size()) + " flow slacks for " +
                                std::to_string(m) + " modes, expected one per mode");
  for (std::size_t i = 0; i < m; ++i) check_matrix("flow slack of " + mode_label(i), c.flow_slack[i], d);
  if (c.p.size() == 1) {
    if (!c.jumps.empty())
      throw std::invalid_argument("certificate: one common P with " + std::to_string(c.jumps.size()) +
                                  " switch inequalities, expected none");
    return;
  }
  std::set<std::pair<int, int>> seen;
  for (std::size_t k = 0; k < c.jumps.size(); ++k) {
    const auto& j = c.jumps[k];
    const std::string where = "certificate: switch " + std::to_string(k) + " (from " + std::to_string(j.from) + " to " +
                              std::to_string(j.to) + ")";
    if (j.from < 0 || j.to < 0 || j.from >= static_cast<int>(m) || j.to >= static_cast<int>(m))
      throw std::invalid_argument(where + ": mode index out of range 0.." + std::to_string(m - 1));
    if (j.from == j.to) throw std::invalid_argument(where + ": from a mode to itself");
    if (!seen.insert({j.from, j.to}).second) throw std::invalid_argument(where + ": pair given twice");
    check_matrix("slack of switch " + std::to_string(k), j.slack, d);
  }
  if (seen.size() != m * (m - 1))
    throw std::invalid_argument("certificate: " + std::to_string(seen.size()) + " switch inequalities for " +
                                std::to_string(m) + " modes, expected every ordered pair, " +
                                std::to_string(m * (m - 1)));
}

}  // namespace

bool positive_definite_exactly(const Eigen::MatrixXd& s, double shift) {
  if (s.rows() != s.cols()) throw std::invalid_argument("positive_definite_exactly: matrix is not square");
  if (!s.allFinite() || !std::isfinite(shift)) throw std::invalid_argument("positive_definite_exactly: entries must be finite");
  return shifted_positive(symmetric_part(s), exact(shift));
}

CertificateVerdict verify_certificate(const LyapunovCertificate& c) {
  check_structure(c);
  const PowerVector v(static_cast<int>(c.modes[0].rows()), c.half_degree);
  const std::size_t m = c.modes.size();
  const bool common = c.p.size() == 1;
  const auto& p_of = [&](std::size_t i) -> const Eigen::MatrixXd& { return common ? c.p[0] : c.p[i]; };
  CertificateVerdict out;
  for (std::size_t i = 0; i < c.p.size(); ++i)
    out.inequalities.push_back(check_positive("positivity P[" + (common ? std::string("common") : mode_label(i)) + "]", c.p[i]));
  for (std::size_t i = 0; i < m; ++i)
    out.inequalities.push_back(check_negative("flow in " + mode_label(i), flow_enclosure(v, c.modes[i], p_of(i), c.flow_slack[i]),
                                              slack_defect_bound(v, c.flow_slack[i])));
  if (!common) {
    for (const auto& j : c.jumps) {
      const auto from = static_cast<std::size_t>(j.from), to = static_cast<std::size_t>(j.to);
      out.inequalities.push_back(check_negative(
          "switch " + mode_label(from) + " -> " + mode_label(to),
          jump_enclosure(v, c.modes[from], c.dwell_time, c.p[from], c.p[to], j.slack), slack_defect_bound(v, j.slack)));
    }
  }
  out.verified = true;
  out.smallest_margin = std::numeric_limits<double>::infinity();
  for (const auto& q : out.inequalities) {
    if (!q.passed && !out.first_failure) out.first_failure = q;
    out.verified = out.verified && q.passed;
    if (q.margin < out.smallest_margin) {
      out.smallest_margin = q.margin;
      out.smallest_at = q.name;
    }
  }
  return out;
}

}  // namespace mast::problems
