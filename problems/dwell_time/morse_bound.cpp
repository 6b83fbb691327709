#include "mast/problems/dwell_time/morse_bound.hpp"

#include <Eigen/Eigenvalues>
#include <complex>
#include <Eigen/SVD>
#include <cmath>
#include <algorithm>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>

namespace mast::problems {
namespace {

constexpr double kGolden = 0.6180339887498949;

// Golden-section maximisation of f on [lo, hi].
double golden_max(const std::function<double(double)>& f, double lo, double hi, double rel_tol,
                  double* best_x) {
  double a = lo, b = hi, c = b - kGolden * (b - a), d = a + kGolden * (b - a);
  double fc = f(c), fd = f(d);
  for (int it = 0; it < 200 && (b - a) > rel_tol * std::max(std::abs(a), std::abs(b)) + 1e-300; ++it) {
    if (fc > fd) {
      b = d, d = c, fd = fc, c = b - kGolden * (b - a), fc = f(c);
    } else {
      a = c, c = d, fc = fd, d = a + kGolden * (b - a), fd = f(d);
    }
  }
  const double x = fc > fd ? c : d;
  if (best_x) *best_x = x;
  return std::max(fc, fd);
}

// ||M||_2; 2x2 blocks (the consensus modes after diagonalising L) in closed form:
// sigma_max^2 = (|M|_F^2 + sqrt(|M|_F^4 - 4 det^2)) / 2.
double largest_singular_value(const Eigen::MatrixXd& m) {
  if (m.rows() == 2 && m.cols() == 2) {
    const double f = m.squaredNorm(), d = m.determinant();
    return std::sqrt(0.5 * (f + std::sqrt(std::max(f * f - 4 * d * d, 0.0))));
  }
  // sqrt(lambda_max(M'M)): the largest eigenvalue of the Gram matrix carries a relative error of
  // order machine epsilon, as the largest singular value does (only small singular values lose
  // accuracy this way), at a fraction of a Jacobi SVD's cost for large modes.
  const Eigen::MatrixXd gram = m.transpose() * m;
  const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(gram, Eigen::EigenvaluesOnly).eigenvalues();
  return std::sqrt(std::max(ev(ev.size() - 1), 0.0));
}

double log_norm_exp(const Eigen::MatrixXd& a, double t) {
  return std::log(largest_singular_value((a * t).exp()));
}

}  // namespace

double spectral_abscissa(const Eigen::MatrixXd& a) { return a.eigenvalues().real().maxCoeff(); }

double slowest_time_constant(const std::vector<Eigen::MatrixXd>& modes) {
  double out = 0;
  for (const auto& a : modes) out = std::max(out, 1 / -spectral_abscissa(a));
  return out;
}

void require_hurwitz(const Eigen::MatrixXd& a, const std::string& name) {
  if (a.rows() != a.cols() || a.rows() < 1 || !a.allFinite())
    throw std::invalid_argument(name + ": the matrix must be square, non-empty and finite");
  const Eigen::VectorXcd ev = a.eigenvalues();
  Eigen::Index k = 0;
  ev.real().maxCoeff(&k);
  if (!(ev(k).real() < 0)) {
    std::ostringstream m;
    m << name << " is not Hurwitz: its rightmost eigenvalue is " << ev(k).real()
      << (ev(k).imag() >= 0 ? " + " : " - ") << std::abs(ev(k).imag()) << "i (real part must be < 0)";
    throw std::invalid_argument(m.str());
  }
}

namespace {

// alpha(chi) = sup_t ln||e^{At}|| + chi t for one matrix. The function can have many local
// maxima (the norm of an oscillatory mode ripples), so: a uniform grid fine enough for the
// fastest rotation and the decay, up to the time after which ln||e^{At}|| <= ln kappa(V) + a t
// can no longer beat the best value found; every grid-local maximum is refined by golden section.
class TransientScan {
 public:
  explicit TransientScan(const Eigen::MatrixXd& a) : a_(a), abscissa_(spectral_abscissa(a)) {
    Eigen::ComplexEigenSolver<Eigen::MatrixXcd> eig(a.cast<std::complex<double>>());
    const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXcd>(eig.eigenvectors()).singularValues();
    log_kappa_ = std::log(std::min(sv(0) / std::max(sv(sv.size() - 1), 1e-300), 1e12));
    const double scale = 1 / -abscissa_;  // the mode's time scale, s
    const double omega = eig.eigenvalues().imag().cwiseAbs().maxCoeff();
    step_ = std::min(scale, omega > 0 ? 2 * M_PI / omega : scale) / 40;
    step_exp_ = (a * step_).exp();
    power_ = Eigen::MatrixXd::Identity(a.rows(), a.cols());
    log_norm_.push_back(0);
  }
  double abscissa() const { return abscissa_; }

  double alpha(double chi, double* t_peak) const {
    const auto g = [&](double t) { return log_norm_exp(a_, t) + chi * t; };
    // Beyond t_end: ln kappa + (a + chi) t < 0 <= g(0), since a + chi < 0.
    const double t_end = std::min((log_kappa_ + 1) / -(abscissa_ + chi), kMaxSteps * step_);
    const long steps = std::max<long>(2, static_cast<long>(std::ceil(t_end / step_)));
    extend(steps + 1);
    // Grid-local maxima, then golden-section refinement of the few highest: refining moves a
    // value by O(step^2), far less than the gaps between ripples' peaks.
    std::vector<std::pair<double, long>> peaks;  // (value, k)
    for (long k = 1; k <= steps; ++k) {
      const double v = log_norm_[k] + chi * k * step_;
      if (v >= log_norm_[k - 1] + chi * (k - 1) * step_ && v >= log_norm_[k + 1] + chi * (k + 1) * step_)
        peaks.emplace_back(v, k);
    }
    std::sort(peaks.begin(), peaks.end(), std::greater<>());
    double best = 0, best_t = 0;  // g(0) = 0
    for (std::size_t i = 0; i < std::min<std::size_t>(peaks.size(), 3); ++i) {
      const long k = peaks[i].second;
      double tm = k * step_;
      const double vm = std::max(peaks[i].first, golden_max(g, (k - 1) * step_, (k + 1) * step_, 1e-12, &tm));
      if (vm > best) best = vm, best_t = vm > peaks[i].first ? tm : k * step_;
    }
    if (t_peak) *t_peak = best_t;
    return best;
  }

 private:
  // ln||exp(A k step)|| is computed once for every chi, as far as the largest chi needs it, by
  // repeated multiplication with exp(A step).
  void extend(long last) const {
    while (static_cast<long>(log_norm_.size()) <= last) {
      power_ = step_exp_ * power_;
      log_norm_.push_back(std::log(largest_singular_value(power_)));
    }
  }

  static constexpr long kMaxSteps = 20000;
  Eigen::MatrixXd a_, step_exp_;
  mutable Eigen::MatrixXd power_;
  mutable std::vector<double> log_norm_;  // ln||exp(A k step)||, k = 0, 1, ...
  double abscissa_ = 0, log_kappa_ = 0, step_ = 0;
};

// The tightest (alpha, chi) for norms bounded by the largest of several scans: alpha(chi) is the
// largest of their alphas, and chi ranges up to the slowest decay among them.
MorseBound morse_of_scans(const std::vector<TransientScan>& scans) {
  double abscissa = -1e300;
  for (const auto& s : scans) abscissa = std::max(abscissa, s.abscissa());  // < 0
  const auto alpha_of = [&](double chi, double* t_peak) {
    double best = 0, best_t = 0;
    for (const auto& s : scans) {
      double t = 0;
      const double v = s.alpha(chi, &t);
      if (v > best) best = v, best_t = t;
    }
    if (t_peak) *t_peak = best_t;
    return best;
  };
  // Minimise alpha(chi) / chi over chi in (0, -abscissa): maximise its negative.
  double u_best = 0.5;
  golden_max([&](double u) { const double chi = -abscissa * u; return -alpha_of(chi, nullptr) / chi; },
             1e-6, 1 - 1e-6, 1e-7, &u_best);
  MorseBound out;
  out.chi = -abscissa * u_best;
  out.alpha = alpha_of(out.chi, &out.peak_time);
  out.dwell_time = out.alpha / out.chi;
  return out;
}

}  // namespace

MorseBound morse_bound(const Eigen::MatrixXd& a, const std::string& name) {
  require_hurwitz(a, name);
  return morse_of_scans({TransientScan(a)});
}

MorseBound morse_bound_of_blocks(const std::vector<Eigen::MatrixXd>& blocks, const std::string& name) {
  if (blocks.empty()) throw std::invalid_argument(name + ": no blocks");
  std::vector<TransientScan> scans;
  for (std::size_t k = 0; k < blocks.size(); ++k) {
    require_hurwitz(blocks[k], name + " (block " + std::to_string(k + 1) + ")");
    scans.emplace_back(blocks[k]);
  }
  return morse_of_scans(scans);
}

FamilyMorseBound morse_bound(const std::vector<Eigen::MatrixXd>& modes,
                             const std::vector<std::string>& names) {
  if (modes.empty()) throw std::invalid_argument("dwell time: the family has no modes");
  FamilyMorseBound out;
  for (std::size_t s = 0; s < modes.size(); ++s) {
    const std::string name = s < names.size() && !names[s].empty() ? names[s] : "mode " + std::to_string(s + 1);
    out.modes.push_back(morse_bound(modes[s], name));
    out.dwell_time = std::max(out.dwell_time, out.modes.back().dwell_time);
  }
  return out;
}

}  // namespace mast::problems
