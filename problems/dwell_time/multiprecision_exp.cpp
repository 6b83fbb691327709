#include "mast/problems/dwell_time/multiprecision_exp.hpp"

#include <mpfi.h>
#include <mpfr.h>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

namespace mast::problems {
namespace {

constexpr int taylor_degree = 30;

/// An n x n matrix of MPFI intervals at one precision (MPFI's types are C arrays: owned here).
class MpfiMatrix {
 public:
  MpfiMatrix(Eigen::Index n, mpfr_prec_t bits) : n_(n), cells_(new __mpfi_struct[static_cast<std::size_t>(n * n)]) {
    for (Eigen::Index k = 0; k < n * n; ++k) mpfi_init2(&cells_[k], bits);
  }
  ~MpfiMatrix() {
    for (Eigen::Index k = 0; k < n_ * n_; ++k) mpfi_clear(&cells_[k]);
  }
  MpfiMatrix(const MpfiMatrix&) = delete;
  MpfiMatrix& operator=(const MpfiMatrix&) = delete;
  void swap(MpfiMatrix& o) noexcept {
    std::swap(n_, o.n_);
    std::swap(cells_, o.cells_);
  }

  Eigen::Index size() const { return n_; }
  mpfi_ptr operator()(Eigen::Index i, Eigen::Index j) { return &cells_[i * n_ + j]; }
  mpfi_srcptr operator()(Eigen::Index i, Eigen::Index j) const { return &cells_[i * n_ + j]; }

 private:
  Eigen::Index n_;
  std::unique_ptr<__mpfi_struct[]> cells_;
};

/// An owned MPFI scalar and MPFR scalar.
struct Mpfi {
  explicit Mpfi(mpfr_prec_t bits) { mpfi_init2(v, bits); }
  ~Mpfi() { mpfi_clear(v); }
  Mpfi(const Mpfi&) = delete;
  Mpfi& operator=(const Mpfi&) = delete;
  mpfi_t v;
};
struct Mpfr {
  explicit Mpfr(mpfr_prec_t bits) { mpfr_init2(v, bits); }
  ~Mpfr() { mpfr_clear(v); }
  Mpfr(const Mpfr&) = delete;
  Mpfr& operator=(const Mpfr&) = delete;
  mpfr_t v;
};

/// out = x y (out distinct from x and y).
void product(const MpfiMatrix& x, const MpfiMatrix& y, MpfiMatrix& out, mpfi_ptr term) {
  const Eigen::Index n = x.size();
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) {
      mpfi_ptr s = out(i, j);
      mpfi_set_ui(s, 0);
      for (Eigen::Index k = 0; k < n; ++k) {
        mpfi_mul(term, x(i, k), y(k, j));
        mpfi_add(s, s, term);
      }
    }
}

/// An upper bound on the infinity norm (largest absolute row sum), as a double.
double norm_inf_upper(const MpfiMatrix& x, mpfr_prec_t bits) {
  Mpfr row(bits), mag(bits);
  double best = 0;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    mpfr_set_ui(row.v, 0, MPFR_RNDU);
    for (Eigen::Index j = 0; j < x.size(); ++j) {
      mpfi_mag(mag.v, x(i, j));
      mpfr_add(row.v, row.v, mag.v, MPFR_RNDU);
    }
    best = std::max(best, mpfr_get_d(row.v, MPFR_RNDU));
  }
  return best;
}

}  // namespace

MatrixEnclosure multiprecision_exp_enclosure(const Eigen::MatrixXd& a, double t, int bits) {
  if (a.rows() != a.cols())
    throw std::invalid_argument("exp enclosure: matrix is " + std::to_string(a.rows()) + "x" +
                                std::to_string(a.cols()) + ", must be square");
  if (!std::isfinite(t) || !a.allFinite())
    throw std::invalid_argument("exp enclosure: time " + std::to_string(t) + " and matrix entries must be finite");
  if (bits < 64 || bits > 1024)
    throw std::invalid_argument("exp enclosure: precision " + std::to_string(bits) + " bits, must be in [64, 1024]");
  const Eigen::Index n = a.rows();
  const auto prec = static_cast<mpfr_prec_t>(bits);
  Mpfi term(prec), scalar(prec);
  // B = A t / 2^s: A t is exact at 64 bits and more, the division by 2^s exact.
  MpfiMatrix b(n, prec);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) {
      mpfi_set_d(b(i, j), a(i, j));
      mpfi_mul_d(b(i, j), b(i, j), t);
    }
  const double norm_at = norm_inf_upper(b, prec);
  int s = 0;
  while (std::ldexp(norm_at, -s) > 0.5) {
    if (++s > 2000) throw std::invalid_argument("exp enclosure: ||A t|| is too large to scale");
  }
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) mpfi_div_2ui(b(i, j), b(i, j), static_cast<unsigned long>(s));
  const double nb = norm_inf_upper(b, prec);
  // Horner: P = I + B P / k for k = K..1 gives sum_{k<=K} B^k / k!.
  MpfiMatrix p(n, prec), bp(n, prec);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) mpfi_set_ui(p(i, j), i == j ? 1 : 0);
  for (int k = taylor_degree; k >= 1; --k) {
    product(b, p, bp, term.v);
    for (Eigen::Index i = 0; i < n; ++i)
      for (Eigen::Index j = 0; j < n; ++j) {
        mpfi_div_ui(bp(i, j), bp(i, j), static_cast<unsigned long>(k));
        if (i == j) mpfi_add_ui(bp(i, j), bp(i, j), 1);
      }
    p.swap(bp);
  }
  // ||sum_{k>K} B^k/k!||_inf <= ||B||^{K+1}/(K+1)! sum_{m>=0} (||B||/(K+2))^m, which bounds
  // every entry.
  mpfi_set_ui(scalar.v, 1);
  for (int k = 1; k <= taylor_degree + 1; ++k) {
    mpfi_mul_d(scalar.v, scalar.v, nb);
    mpfi_div_ui(scalar.v, scalar.v, static_cast<unsigned long>(k));
  }
  mpfi_set_d(term.v, nb);
  mpfi_div_ui(term.v, term.v, static_cast<unsigned long>(taylor_degree + 2));
  mpfi_ui_sub(term.v, 1, term.v);
  mpfi_div(scalar.v, scalar.v, term.v);
  Mpfr r(prec), minus_r(prec);
  mpfi_get_right(r.v, scalar.v);
  mpfr_neg(minus_r.v, r.v, MPFR_RNDD);
  mpfi_interv_fr(scalar.v, minus_r.v, r.v);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) mpfi_add(p(i, j), p(i, j), scalar.v);
  for (int k = 0; k < s; ++k) {
    product(p, p, bp, term.v);
    p.swap(bp);
  }
  MatrixEnclosure out{Eigen::MatrixXd(n, n), Eigen::MatrixXd(n, n)};
  Mpfr end(prec);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) {
      mpfi_get_left(end.v, p(i, j));
      out.lower(i, j) = mpfr_get_d(end.v, MPFR_RNDD);
      mpfi_get_right(end.v, p(i, j));
      out.upper(i, j) = mpfr_get_d(end.v, MPFR_RNDU);
      if (!std::isfinite(out.lower(i, j)) || !std::isfinite(out.upper(i, j)))
        throw std::invalid_argument("exp enclosure: entry (" + std::to_string(i) + ", " + std::to_string(j) +
                                    ") overflows a double");
    }
  return out;
}

}  // namespace mast::problems
