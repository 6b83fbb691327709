#include "mast/problems/dwell_time/interval_enclosure.hpp"

#include "mast/problems/dwell_time/multiprecision_exp.hpp"

#include <boost/numeric/interval.hpp>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace mast::problems {
namespace {

// Outward rounding without touching the rounding mode (Boost's rounding-mode policies need
// -frounding-math to keep the compiler from moving operations across the mode switches; this one
// needs nothing). IEEE 754 rounds each +, -, *, / and sqrt correctly to nearest, and the rounding
// error of that result is itself a double computed exactly by an error-free transformation:
// TwoSum for sums, a fused multiply-add for products, quotients and square roots. Its sign says
// on which side of the rounded result the exact one lies: the bound steps one ulp outward on that
// side only, and not at all when the result is exact (zeros, sqrt(1), division by 1 stay exact).
// Where the transformation is not exact (overflow, or results near the subnormal range) both
// sides step one ulp, which is always an enclosure; overflow gives +-inf on the far side.
struct UlpOutwardRounding : boost::numeric::interval_lib::rounded_arith_exact<double> {
  static double down(double x) { return std::nextafter(x, -std::numeric_limits<double>::infinity()); }
  static double up(double x) { return std::nextafter(x, std::numeric_limits<double>::infinity()); }
  // Above this magnitude the error of a product, quotient or square root is a normal double.
  static bool safe(double x) { return std::isfinite(x) && std::fabs(x) > 0x1p-960; }
  // The exact result is r + e with e of the sign given (-1, 0, +1), or 2 when unknown.
  static double lower_of(double r, int e) { return e == 0 || e == 1 ? r : down(r); }
  static double upper_of(double r, int e) { return e == 0 || e == -1 ? r : up(r); }
  static int sign(double e) { return (e > 0) - (e < 0); }

  static int sum_error(double x, double y, double s) {
    if (!std::isfinite(s)) return 2;
    const double b = s - x;
    return sign((x - (s - b)) + (y - b));  // TwoSum: x + y = s + that, exactly
  }
  static int product_error(double x, double y, double p) {
    if (x == 0 || y == 0) return 0;
    if (!safe(p)) return 2;
    return sign(std::fma(x, y, -p));
  }
  static int quotient_error(double x, double y, double q) {
    if (x == 0) return 0;
    if (!safe(q) || !safe(x)) return 2;
    // x / y - q = (x - q y) / y, and x - q y is exact.
    return sign(std::fma(-q, y, x)) * sign(y);
  }

  double add_down(double x, double y) { const double s = x + y; return lower_of(s, sum_error(x, y, s)); }
  double add_up(double x, double y) { const double s = x + y; return upper_of(s, sum_error(x, y, s)); }
  double sub_down(double x, double y) { const double s = x - y; return lower_of(s, sum_error(x, -y, s)); }
  double sub_up(double x, double y) { const double s = x - y; return upper_of(s, sum_error(x, -y, s)); }
  double mul_down(double x, double y) { const double p = x * y; return lower_of(p, product_error(x, y, p)); }
  double mul_up(double x, double y) { const double p = x * y; return upper_of(p, product_error(x, y, p)); }
  double div_down(double x, double y) { const double q = x / y; return lower_of(q, quotient_error(x, y, q)); }
  double div_up(double x, double y) { const double q = x / y; return upper_of(q, quotient_error(x, y, q)); }
  static int root_error(double x, double r) {
    if (x == 0) return 0;
    if (!safe(x) || !safe(r)) return 2;
    return sign(std::fma(-r, r, x));  // x - r^2 exact; sqrt(x) > r iff it is positive
  }
  double sqrt_down(double x) {
    if (x <= 0) return 0.0;
    const double r = std::sqrt(x);
    return std::max(0.0, lower_of(r, root_error(x, r)));
  }
  double sqrt_up(double x) {
    if (x <= 0) return 0.0;
    const double r = std::sqrt(x);
    return upper_of(r, root_error(x, r));
  }
};

using Interval = boost::numeric::interval<
    double, boost::numeric::interval_lib::policies<UlpOutwardRounding, boost::numeric::interval_lib::checking_base<double>>>;

}  // namespace
}  // namespace mast::problems

// Eigen stores intervals in its matrices (power_vector.hpp's templates take Eigen matrices); all
// arithmetic on them below is written as explicit loops, so only the traits are needed.
namespace Eigen {
template <>
struct NumTraits<mast::problems::Interval> : GenericNumTraits<mast::problems::Interval> {
  using Real = mast::problems::Interval;
  using NonInteger = mast::problems::Interval;
  using Nested = mast::problems::Interval;
  using Literal = mast::problems::Interval;
  enum { IsComplex = 0, IsInteger = 0, IsSigned = 1, RequireInitialization = 1, ReadCost = 2, AddCost = 4, MulCost = 8 };
};
}  // namespace Eigen

namespace mast::problems {
namespace {

using IMatrix = Eigen::Matrix<Interval, -1, -1>;

IMatrix to_interval(const Eigen::MatrixXd& m) {
  IMatrix out(m.rows(), m.cols());
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j) out(i, j) = Interval(m(i, j));
  return out;
}

IMatrix zeros(Eigen::Index r, Eigen::Index c) { return IMatrix::Constant(r, c, Interval(0.0)); }

IMatrix product(const IMatrix& x, const IMatrix& y) {
  IMatrix out = zeros(x.rows(), y.cols());
  for (Eigen::Index i = 0; i < x.rows(); ++i)
    for (Eigen::Index j = 0; j < y.cols(); ++j) {
      Interval s(0.0);
      for (Eigen::Index k = 0; k < x.cols(); ++k) s += x(i, k) * y(k, j);
      out(i, j) = s;
    }
  return out;
}

IMatrix transpose(const IMatrix& x) {
  IMatrix out(x.cols(), x.rows());
  for (Eigen::Index i = 0; i < x.rows(); ++i)
    for (Eigen::Index j = 0; j < x.cols(); ++j) out(j, i) = x(i, j);
  return out;
}

IMatrix sum(const IMatrix& x, const IMatrix& y) {
  IMatrix out(x.rows(), x.cols());
  for (Eigen::Index i = 0; i < x.rows(); ++i)
    for (Eigen::Index j = 0; j < x.cols(); ++j) out(i, j) = x(i, j) + y(i, j);
  return out;
}

IMatrix difference(const IMatrix& x, const IMatrix& y) {
  IMatrix out(x.rows(), x.cols());
  for (Eigen::Index i = 0; i < x.rows(); ++i)
    for (Eigen::Index j = 0; j < x.cols(); ++j) out(i, j) = x(i, j) - y(i, j);
  return out;
}

MatrixEnclosure bounds(const IMatrix& x) {
  MatrixEnclosure out{Eigen::MatrixXd(x.rows(), x.cols()), Eigen::MatrixXd(x.rows(), x.cols())};
  for (Eigen::Index i = 0; i < x.rows(); ++i)
    for (Eigen::Index j = 0; j < x.cols(); ++j) {
      out.lower(i, j) = x(i, j).lower();
      out.upper(i, j) = x(i, j).upper();
    }
  return out;
}

/// sqrt(c_a), each enclosing the irrational weight of the power vector (c_a is an exact double:
/// PowerVector keeps it below 2^53).
std::vector<Interval> interval_weights(const PowerVector& v) {
  std::vector<Interval> w;
  for (std::uint64_t c : v.multinomials()) {
    const double exact = static_cast<double>(c);
    if (static_cast<std::uint64_t>(exact) != c)
      throw std::invalid_argument("interval weights: multinomial " + std::to_string(c) + " is not exact in double");
    w.push_back(boost::numeric::sqrt(Interval(exact)));
  }
  return w;
}

/// exp(A t) entrywise, from the multiple-precision enclosure (multiprecision_exp.hpp): double
/// interval squarings widen too fast for large non-normal modes.
IMatrix interval_exp(const Eigen::MatrixXd& a, double t) {
  const MatrixEnclosure e = multiprecision_exp_enclosure(a, t);
  IMatrix out(a.rows(), a.cols());
  for (Eigen::Index i = 0; i < a.rows(); ++i)
    for (Eigen::Index j = 0; j < a.cols(); ++j) out(i, j) = Interval(e.lower(i, j), e.upper(i, j));
  return out;
}

IMatrix interval_lifted_exp(const PowerVector& v, const Eigen::MatrixXd& a, double t) {
  return lift(v, interval_exp(a, t), interval_weights(v));
}

void check_size(const char* what, const Eigen::MatrixXd& m, const PowerVector& v) {
  if (m.rows() != v.size() || m.cols() != v.size())
    throw std::invalid_argument(std::string(what) + " is " + std::to_string(m.rows()) + "x" + std::to_string(m.cols()) +
                                ", the power vector has " + std::to_string(v.size()) + " entries");
}

}  // namespace

bool MatrixEnclosure::contains(const Eigen::MatrixXd& m) const {
  if (m.rows() != lower.rows() || m.cols() != lower.cols()) return false;
  return (lower.array() <= m.array()).all() && (m.array() <= upper.array()).all();
}

double MatrixEnclosure::max_width() const { return lower.size() == 0 ? 0.0 : (upper - lower).maxCoeff(); }

MatrixEnclosure exp_enclosure(const Eigen::MatrixXd& a, double t) { return multiprecision_exp_enclosure(a, t); }

MatrixEnclosure lifted_exp_enclosure(const PowerVector& v, const Eigen::MatrixXd& a, double t) {
  return bounds(interval_lifted_exp(v, a, t));
}

MatrixEnclosure extended_matrix_enclosure(const PowerVector& v, const Eigen::MatrixXd& a) {
  return bounds(extended_matrix(v, to_interval(a), interval_weights(v)));
}

MatrixEnclosure flow_enclosure(const PowerVector& v, const Eigen::MatrixXd& a, const Eigen::MatrixXd& p,
                               const Eigen::MatrixXd& slack) {
  check_size("flow inequality: P", p, v);
  check_size("flow inequality: slack", slack, v);
  const IMatrix ext = extended_matrix(v, to_interval(a), interval_weights(v));
  const IMatrix ip = to_interval(p);
  return bounds(sum(sum(product(transpose(ext), ip), product(ip, ext)), to_interval(slack)));
}

MatrixEnclosure jump_enclosure(const PowerVector& v, const Eigen::MatrixXd& a_from, double t,
                               const Eigen::MatrixXd& p_from, const Eigen::MatrixXd& p_to,
                               const Eigen::MatrixXd& slack) {
  check_size("jump inequality: P of the mode left", p_from, v);
  check_size("jump inequality: P of the mode entered", p_to, v);
  check_size("jump inequality: slack", slack, v);
  const IMatrix e = interval_lifted_exp(v, a_from, t);
  const IMatrix image = product(transpose(e), product(to_interval(p_to), e));
  return bounds(sum(difference(image, to_interval(p_from)), to_interval(slack)));
}

double slack_defect_bound(const PowerVector& v, const Eigen::MatrixXd& slack) {
  check_size("slack", slack, v);
  Interval total(0.0);
  for (const Interval& c : represented_coefficients(v, to_interval(slack), interval_weights(v)))
    total += Interval(boost::numeric::norm(c));
  return total.upper();
}

}  // namespace mast::problems
