#include "mast/dynamics/consensus/sampled_consensus.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <stdexcept>
#include <string>

#include "mast/dynamics/consensus/consensus_network.hpp"
#include "mast/dynamics/integrators/rk4.hpp"

namespace mast::dynamics {
namespace {

std::vector<double> nonzero_modes(const Eigen::MatrixXd& L) {
  consensus_weights(L);  // throws unless zero is simple (connected)
  const Eigen::VectorXcd mu = L.eigenvalues();
  double top = 0;
  for (Eigen::Index i = 0; i < mu.size(); ++i) top = std::max(top, std::abs(mu(i)));
  std::vector<double> out;
  for (Eigen::Index i = 0; i < mu.size(); ++i)
    if (std::abs(mu(i)) > 1e-9 * std::max(top, 1.0)) out.push_back(mu(i).real());
  return out;
}

double radius(const Eigen::Matrix2d& m) { return m.eigenvalues().cwiseAbs().maxCoeff(); }

}  // namespace

Eigen::Matrix2d sampled_consensus_mode(double mu, double gamma, double h) {
  if (!(gamma > 0) || !(h > 0) || !(mu >= 0) || !std::isfinite(mu))
    throw std::invalid_argument("sampled consensus: need damping > 0, period > 0 and mu >= 0 (got " +
                                std::to_string(gamma) + ", " + std::to_string(h) + ", " +
                                std::to_string(mu) + ")");
  const double e = std::exp(-gamma * h);
  const double c = -std::expm1(-gamma * h) / gamma;  // (1 - e) / gamma, accurate for small h
  Eigen::Matrix2d phi;
  phi << 1 - mu * (h - c) / gamma, c, -mu * c, e;
  return phi;
}

double sampled_consensus_spectral_radius(const Eigen::MatrixXd& L, double gamma, double h) {
  double worst = 0;
  for (double mu : nonzero_modes(L)) worst = std::max(worst, radius(sampled_consensus_mode(mu, gamma, h)));
  return worst;
}

CriticalExchange critical_exchange(const Eigen::MatrixXd& L, double gamma, double max_period) {
  const std::vector<double> modes = nonzero_modes(L);
  const auto rho = [&](double h, double* which) {
    double worst = 0;
    for (double mu : modes) {
      const double r = radius(sampled_consensus_mode(mu, gamma, h));
      if (r > worst) {
        worst = r;
        if (which) *which = mu;
      }
    }
    return worst;
  };
  double lo = 1e-6;
  if (rho(lo, nullptr) >= 1)
    throw std::invalid_argument("sampled consensus: unstable already at h = 1e-6 s");
  const int grid = 2000;
  for (int k = 1; k <= grid; ++k) {
    const double hi = 1e-6 * std::pow(max_period / 1e-6, static_cast<double>(k) / grid);
    if (rho(hi, nullptr) < 1) {
      lo = hi;
      continue;
    }
    double a = lo, b = hi;  // rho(a) < 1 <= rho(b)
    while (b - a > 1e-10 * b) {
      const double m = 0.5 * (a + b);
      (rho(m, nullptr) < 1 ? a : b) = m;
    }
    CriticalExchange out;
    out.period = b;
    out.rate = 1 / b;
    rho(b, &out.mu);
    return out;
  }
  throw std::invalid_argument("sampled consensus: the spectral radius stays below 1 up to h = " +
                              std::to_string(max_period) + " s: no critical exchange rate above " +
                              std::to_string(1 / max_period) + " Hz");
}

SampledConsensusTrace simulate_sampled_consensus(const Eigen::MatrixXd& L, double gamma, double h,
                                                 const Eigen::VectorXd& p0, const Eigen::VectorXd& v0,
                                                 int periods, int substeps) {
  const Eigen::Index n = L.rows();
  if (p0.size() != n || v0.size() != n || substeps < 1 || periods < 0 || !(h > 0) || !(gamma > 0))
    throw std::invalid_argument("sampled consensus: bad sizes, period, damping or step count");
  Eigen::VectorXd x(2 * n);
  x << p0, v0;
  SampledConsensusTrace trace;
  for (int k = 0; k < periods; ++k) {
    const Eigen::VectorXd held = -L * x.head(n);  // the coupling from this exchange
    const auto f = [&](double, const Eigen::VectorXd& s) {
      Eigen::VectorXd d(2 * n);
      d << s.tail(n), held - gamma * s.tail(n);
      return d;
    };
    x = rk4_final_state(f, 0.0, x, h, substeps);
    const Eigen::VectorXd p = x.head(n);
    trace.disagreement.push_back((p.array() - p.mean()).abs().maxCoeff());
    trace.speed.push_back(x.tail(n).cwiseAbs().maxCoeff());
  }
  return trace;
}

}  // namespace mast::dynamics
