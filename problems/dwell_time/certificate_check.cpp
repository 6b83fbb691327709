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

/// Positive definiteness of a symmetric integer matrix (row-major d x d, only j >= i read) by
/// Bareiss's fraction-free elimination without pivoting: after step k the pivot a_kk is the k-th
/// leading principal minor, every division is exact, and the entries stay integers of the size of
/// the minors (Hadamard: about d times the entries' bits) instead of the rationals an LDL'
/// accumulates. Positive definite iff every leading minor is positive (Sylvester's criterion).
bool bareiss_positive(std::vector<mpz_class> a, std::size_t d) {
  mpz_class previous = 1, t;
  for (std::size_t k = 0; k < d; ++k) {
    const mpz_class& pivot = a[k * d + k];
    if (sgn(pivot) <= 0) return false;
    for (std::size_t i = k + 1; i < d; ++i)
      for (std::size_t j = i; j < d; ++j) {
        mpz_class& x = a[i * d + j];
        x *= pivot;
        t = a[k * d + i] * a[k * d + j];
        x -= t;
        mpz_divexact(x.get_mpz_t(), x.get_mpz_t(), previous.get_mpz_t());
      }
    previous = pivot;
  }
  return true;
}

/// S - shift I ≻ 0, exactly: the rationals scaled by the least common multiple of their
/// denominators to integers.
bool shifted_positive(const RationalMatrix& s, const mpq_class& shift) {
  const std::size_t d = s.size();
  mpz_class scale = shift.get_den();
  for (std::size_t i = 0; i < d; ++i)
    for (std::size_t j = i; j < d; ++j) mpz_lcm(scale.get_mpz_t(), scale.get_mpz_t(), s[i][j].get_den_mpz_t());
  std::vector<mpz_class> a(d * d);
  for (std::size_t i = 0; i < d; ++i)
    for (std::size_t j = i; j < d; ++j) {
      mpq_class x = s[i][j];
      if (i == j) x -= shift;
      a[i * d + j] = x.get_num() * (scale / x.get_den());
    }
  return bareiss_positive(std::move(a), d);
}

/// Bits kept below the largest entry by grid_positive.
constexpr int grid_bits = 60;

/// A sufficient test of S - shift I ≻ 0, much cheaper than the exact one for matrices whose
/// entries span many binary orders (the exact integers would carry all of them): S is rounded
/// down to the grid h Z, h = 2^(e - grid_bits) with 2^e >= max |S_ab|, so S = h Z + D with
/// 0 <= D_ab < h and ||D||_2 <= ||D||_F < d h; then h Z - (shift + d h) I ≻ 0 implies the claim,
/// and it is decided exactly on the integers Z - ceil(shift / h + d) I.
bool grid_positive(const RationalMatrix& s, const mpq_class& shift) {
  const std::size_t d = s.size();
  double largest = 0;
  for (std::size_t i = 0; i < d; ++i)
    for (std::size_t j = i; j < d; ++j) largest = std::max(largest, std::fabs(s[i][j].get_d()));
  if (largest == 0) return shifted_positive(s, shift);
  int e = 0;
  std::frexp(largest * 2, &e);  // 2^e > 2 max |S_ab| >= the exact maximum despite get_d's rounding
  const int grid_exponent = e - grid_bits;
  // x / h for a rational x and h = 2^grid_exponent.
  const auto over_h = [&](const mpq_class& x) {
    mpq_class y;
    if (grid_exponent >= 0) mpq_div_2exp(y.get_mpq_t(), x.get_mpq_t(), static_cast<mp_bitcnt_t>(grid_exponent));
    else mpq_mul_2exp(y.get_mpq_t(), x.get_mpq_t(), static_cast<mp_bitcnt_t>(-grid_exponent));
    return y;
  };
  mpq_class c = over_h(shift) + static_cast<unsigned long>(d);
  mpz_class integer_shift;
  mpz_cdiv_q(integer_shift.get_mpz_t(), c.get_num_mpz_t(), c.get_den_mpz_t());
  std::vector<mpz_class> a(d * d);
  for (std::size_t i = 0; i < d; ++i)
    for (std::size_t j = i; j < d; ++j) {
      const mpq_class y = over_h(s[i][j]);
      mpz_fdiv_q(a[i * d + j].get_mpz_t(), y.get_num_mpz_t(), y.get_den_mpz_t());
      if (i == j) a[i * d + j] -= integer_shift;
    }
  return bareiss_positive(std::move(a), d);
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

/// The largest r >= 0 found with S - (base + r) I ≻ 0 proven (grid_positive), trying 0.9 of the
/// floating estimate gap of lambda_min(S) - base first (one elimination when it holds, which
/// implies the claim at every smaller r), then halving, then r = 0; two bisection steps refine a
/// success after halvings. Empty when not even r = 0 is proven.
std::optional<double> certified_margin(const RationalMatrix& s, const mpq_class& base, double gap) {
  double lo = -1, hi = gap > 0 ? gap : 0;
  double r = 0.9 * gap;
  for (int k = 0; k < 30 && r > 0; ++k, r /= 2) {
    if (grid_positive(s, base + exact(r))) {
      lo = r;
      break;
    }
    hi = r;
  }
  if (lo < 0) {
    if (!grid_positive(s, base)) return std::nullopt;
    lo = 0;
  }
  if (hi > lo && lo < 0.9 * gap) {
    for (int k = 0; k < 2; ++k) {
      const double mid = lo + (hi - lo) / 2;
      if (grid_positive(s, base + exact(mid))) lo = mid;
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
