#include "problems/dwell_time/morse_bound.hpp"

#include <Eigen/Eigenvalues>
#include <complex>
#include <Eigen/SVD>
#include <cmath>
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

double log_norm_exp(const Eigen::MatrixXd& a, double t) {
  const Eigen::MatrixXd e = (a * t).exp();
  return std::log(Eigen::JacobiSVD<Eigen::MatrixXd>(e).singularValues()(0));
}

}  // namespace

double spectral_abscissa(const Eigen::MatrixXd& a) { return a.eigenvalues().real().maxCoeff(); }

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

MorseBound morse_bound(const Eigen::MatrixXd& a, const std::string& name) {
  require_hurwitz(a, name);
  const double abscissa = spectral_abscissa(a);  // < 0
  const double scale = 1 / -abscissa;              // the mode's time scale, s
  // alpha(chi) = sup_t ln||e^{At}|| + chi t. The function can have many local maxima (the norm
  // of an oscillatory mode ripples), so: a uniform grid fine enough for the fastest rotation and
  // the decay, up to the time after which ln||e^{At}|| <= ln kappa(V) + a t can no longer beat the
  // best value found; every grid-local maximum is refined by golden section.
  Eigen::ComplexEigenSolver<Eigen::MatrixXcd> eig(a.cast<std::complex<double>>());
  const Eigen::MatrixXcd V = eig.eigenvectors();
  const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXcd>(V).singularValues();
  const double log_kappa = std::log(std::min(sv(0) / std::max(sv(sv.size() - 1), 1e-300), 1e12));
  const double omega = eig.eigenvalues().imag().cwiseAbs().maxCoeff();
  const double step = std::min(scale, omega > 0 ? 2 * M_PI / omega : scale) / 40;
  // exp(A k step) by repeated multiplication with exp(A step): one product per grid point.
  const Eigen::MatrixXd step_exp = (a * step).exp();
  const auto alpha_of = [&](double chi, double* t_peak) {
    const auto g = [&](double t) { return log_norm_exp(a, t) + chi * t; };
    // Beyond t_end: ln kappa + (a + chi) t < 0 <= best, since a + chi < 0.
    const double t_end = std::min((log_kappa + 1) / -(abscissa + chi), 2e4 * step);
    const long steps = std::max<long>(2, static_cast<long>(std::ceil(t_end / step)));
    Eigen::MatrixXd e = Eigen::MatrixXd::Identity(a.rows(), a.cols());
    double best = 0, best_t = 0, prev2 = -1e300, prev = 0;  // g(0) = 0
    for (long k = 1; k <= steps + 1; ++k) {
      e = step_exp * e;
      const double t = k * step;
      const double v = std::log(Eigen::JacobiSVD<Eigen::MatrixXd>(e).singularValues()(0)) + chi * t;
      if (prev > prev2 && prev >= v && k >= 2) {  // grid-local maximum at (k - 1) step
        double tm = (k - 1) * step;
        const double vm = golden_max(g, (k - 2) * step, t, 1e-12, &tm);
        if (vm > best) best = vm, best_t = tm;
      }
      if (v > best) best = v, best_t = t;
      prev2 = prev;
      prev = v;
    }
    if (t_peak) *t_peak = best_t;
    return best;
  };
  // Minimise alpha(chi) / chi over chi in (0, -abscissa): maximise its negative.
  double u_best = 0.5;
  golden_max([&](double u) { const double chi = -abscissa * u; return -alpha_of(chi, nullptr) / chi; },
             1e-6, 1 - 1e-6, 1e-9, &u_best);
  MorseBound out;
  out.chi = -abscissa * u_best;
  out.alpha = alpha_of(out.chi, &out.peak_time);
  out.dwell_time = out.alpha / out.chi;
  return out;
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
