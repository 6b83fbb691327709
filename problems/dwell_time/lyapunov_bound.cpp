#include "mast/problems/dwell_time/lyapunov_bound.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "mast/problems/dwell_time/lyapunov_equation.hpp"
#include "mast/problems/dwell_time/morse_bound.hpp"
#include "mast/solvers/sdp/lmi_solve.hpp"

namespace mast::problems {
namespace {

struct Decay {
  double alpha = std::numeric_limits<double>::infinity();
  double chi = 0;
  Eigen::MatrixXd p;
};

// What P certifies, measured with Eigen: alpha = ln sqrt(cond P), chi = -lambda_max(P^{-1/2}
// (A'P + PA) P^{-1/2}) / 2.
Decay certified_decay(const Eigen::MatrixXd& a, const Eigen::MatrixXd& p) {
  Decay d;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> ep(0.5 * (p + p.transpose()));
  const Eigen::VectorXd lam = ep.eigenvalues();
  if (!(lam.minCoeff() > 0)) return d;
  const Eigen::MatrixXd inv_sqrt = ep.eigenvectors() * lam.cwiseSqrt().cwiseInverse().asDiagonal() *
                                   ep.eigenvectors().transpose();
  const Eigen::MatrixXd m = inv_sqrt * (a.transpose() * p + p * a) * inv_sqrt;
  d.chi = -0.5 * Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(0.5 * (m + m.transpose())).eigenvalues().maxCoeff();
  d.alpha = 0.5 * std::log(lam.maxCoeff() / lam.minCoeff());
  d.p = p;
  return d;
}

// The smallest-kappa P for decay rate chi, and what it certifies.
Decay decay_at(const Eigen::MatrixXd& a, double chi, int* solves) {
  const int n = static_cast<int>(a.rows());
  solvers::LmiProblem lmi;
  const auto p = lmi.add_symmetric(n, "P");
  const auto kappa = lmi.add_scalar("kappa");
  lmi.add_objective(kappa, 1);
  lmi.add_lmi("P >= I", solvers::LmiExpression(n).matrix(p).identity(-1));
  lmi.add_lmi("kappa I >= P", solvers::LmiExpression(n).scalar(kappa).matrix(p, -1));
  lmi.add_lmi("decay", solvers::LmiExpression(n).lyapunov(p, a, -1).matrix(p, -2 * chi));
  ++*solves;
  const auto r = solvers::solve_lmi(lmi);
  if (!r.success()) return {};
  return certified_decay(a, lmi.value(p, r.y));
}

// Above the SDP's size: P from (A + chi I)'P + P (A + chi I) = -I, a valid P for decay rate chi
// though not the one of smallest condition number.
Decay decay_from_equation(const Eigen::MatrixXd& a, double chi) {
  const Eigen::MatrixXd id = Eigen::MatrixXd::Identity(a.rows(), a.cols());
  return certified_decay(a, solve_lyapunov_equation(a + chi * id, id));
}

constexpr double kGolden = 0.6180339887498949;

LyapunovModeBound bound_of_blocks(const std::vector<Eigen::MatrixXd>& blocks, const std::string& name,
                                  int sdp_max_dimension) {
  if (blocks.empty()) throw std::invalid_argument(name + ": no blocks");
  double abscissa = -std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < blocks.size(); ++k) {
    require_hurwitz(blocks[k], blocks.size() > 1 ? name + " (block " + std::to_string(k + 1) + ")" : name);
    abscissa = std::max(abscissa, spectral_abscissa(blocks[k]));
  }
  LyapunovModeBound best;
  best.dwell_time = std::numeric_limits<double>::infinity();
  int solves = 0;
  // The mode's bound at chi: each block certifies its own (alpha, chi'); the mode has the largest
  // alpha and the smallest certified chi'.
  const auto evaluate = [&](double u) {
    const double chi = -abscissa * u;
    LyapunovModeBound m;
    m.alpha = 0;
    m.chi = std::numeric_limits<double>::infinity();
    for (const auto& b : blocks) {
      Decay d = b.rows() <= sdp_max_dimension ? decay_at(b, chi, &solves) : decay_from_equation(b, chi);
      if (!std::isfinite(d.alpha) || !(d.chi > 0)) return std::numeric_limits<double>::infinity();
      m.alpha = std::max(m.alpha, d.alpha);
      m.chi = std::min(m.chi, d.chi);
      m.p.push_back(std::move(d.p));
    }
    m.dwell_time = m.alpha / m.chi;
    const double value = m.dwell_time;  // the search follows this point's value
    if (value < best.dwell_time) best = std::move(m);
    return value;
  };
  // Golden section on u = chi / -a in (0, 1); every evaluated point is itself a valid bound, so
  // the best one is kept even if alpha / chi is not unimodal.
  double lo = 1e-3, hi = 1 - 1e-3;
  double c = hi - kGolden * (hi - lo), d = lo + kGolden * (hi - lo);
  double fc = evaluate(c), fd = evaluate(d);
  for (int it = 0; it < 40 && hi - lo > 1e-5; ++it) {
    if (fc < fd) hi = d, d = c, fd = fc, c = hi - kGolden * (hi - lo), fc = evaluate(c);
    else lo = c, c = d, fc = fd, d = lo + kGolden * (hi - lo), fd = evaluate(d);
  }
  if (!std::isfinite(best.dwell_time))
    throw std::runtime_error(name + ": no Lyapunov matrix found for any decay rate");
  best.solves = solves;
  return best;
}

}  // namespace

LyapunovModeBound lyapunov_bound(const Eigen::MatrixXd& a, const std::string& name, int sdp_max_dimension) {
  return bound_of_blocks({a}, name, sdp_max_dimension);
}

LyapunovModeBound lyapunov_bound_of_blocks(const std::vector<Eigen::MatrixXd>& blocks, const std::string& name,
                                           int sdp_max_dimension) {
  return bound_of_blocks(blocks, name, sdp_max_dimension);
}

LyapunovBound lyapunov_bound(const ModeFamily& family, int sdp_max_dimension) {
  LyapunovBound out;
  for (std::size_t s = 0; s < family.modes.size(); ++s) {
    out.modes.push_back(s < family.blocks.size()
                            ? lyapunov_bound_of_blocks(family.blocks[s], family.names[s], sdp_max_dimension)
                            : lyapunov_bound(family.modes[s], family.names[s], sdp_max_dimension));
    out.dwell_time = std::max(out.dwell_time, out.modes.back().dwell_time);
  }
  return out;
}

}  // namespace mast::problems
