#pragma once
// Consensus (6.1) when positions are exchanged every h seconds and held between arrivals.
// Each agent damps with its own velocity continuously; the coupling term uses
// the positions of the last exchange:
//   p' = v,   v' = -L p(t_k) - gamma v,   t in [t_k, t_k + h).
// L is diagonalisable with real eigenvalues mu >= 0 for both interaction forms (the centroid form
// is similar to a symmetric matrix), so the sampled loop decouples into one 2x2 map per mu:
//   [p; v]_{k+1} = Phi(mu, h) [p; v]_k,  with e = exp(-gamma h),
//   Phi = [[1 - mu (h / gamma - (1 - e) / gamma^2),  (1 - e) / gamma],
//          [-mu (1 - e) / gamma,                         e          ]],
// the exact discretisation (constant forcing -mu p_k over the period). The mode mu = 0 is the
// consensus subspace (eigenvalues 1 and e); consensus holds iff rho(Phi(mu, h)) < 1 for every
// nonzero mu. The critical exchange period is the smallest h where that fails.
#include <Eigen/Core>
#include <vector>

namespace mast::dynamics {

/// Phi(mu, h) above. Throws std::invalid_argument for gamma <= 0, h <= 0 or mu < 0.
Eigen::Matrix2d sampled_consensus_mode(double mu, double damping, double period);

/// max over the nonzero eigenvalues mu of L of rho(Phi(mu, h)). Eigenvalues below 1e-9 times
/// the largest are taken as the consensus mode. Throws if the graph is not connected.
double sampled_consensus_spectral_radius(const Eigen::MatrixXd& L, double damping, double period);

struct CriticalExchange {
  double period = 0;  // s, the smallest h with spectral radius 1 (consensus for every h below it)
  double rate = 0;    // Hz, 1 / period: exchanges must be faster than this
  double mu = 0;      // the eigenvalue of L that fails first
};

/// Scans h on a logarithmic grid from 1e-6 s up to max_period for the first crossing of 1, then
/// bisects it to relative precision 1e-10. Throws std::invalid_argument when the radius stays
/// below 1 up to max_period (then say so: no critical rate below 1 / max_period).
CriticalExchange critical_exchange(const Eigen::MatrixXd& L, double damping, double max_period = 1e3);

/// Fixed-step RK4 simulation (step = period / substeps) of the sampled law for one axis, from
/// (p0, v0), for `periods` exchange periods; returns the disagreement max_i |p_i - mean(p)| and
/// max |v_i| after each period (for checks that do not use Phi).
struct SampledConsensusTrace {
  std::vector<double> disagreement, speed;
};
SampledConsensusTrace simulate_sampled_consensus(const Eigen::MatrixXd& L, double damping,
                                                 double period, const Eigen::VectorXd& p0,
                                                 const Eigen::VectorXd& v0, int periods,
                                                 int substeps = 50);

}  // namespace mast::dynamics
