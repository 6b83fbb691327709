#pragma once
// A lower bound on the dwell time any certificate can give (certificate (e)): the largest tau for
// which some periodic switching sequence, every interval >= tau, is unstable, i.e. the spectral
// radius of its monodromy matrix prod_k exp(A_{i_k} t_k) exceeds 1. Such a sequence repeated for
// ever diverges, so no valid dwell-time bound can be below tau.
//
// If a sequence with intervals >= tau is unstable, the same intervals are >= any tau' < tau:
// instability is monotone in tau, and tau is found by bisection. For each tau and each cyclic
// sequence of 2..max_length modes (no mode twice in a row, one rotation each), the intervals
// t_k = tau + s_k with s_k in [0, extra_max] maximise ln rho by a global NLopt method (DIRECT)
// polished by BOBYQA from the best point and from seeded random starts. The witness is the
// sequence and intervals found at the returned tau.
#include <Eigen/Core>
#include <string>
#include <vector>

namespace mast::problems {

struct SwitchingLowerBoundOptions {
  int max_length = 4;          // longest cyclic sequence tried
  double tau_max = 0;          // s, search ceiling (0: the family's Morse bound, an upper bound)
  double extra_max_factor = 3; // s_k <= factor * tau (longer intervals only help stability)
  int global_evaluations = 400;
  int local_evaluations = 200;
  int random_starts = 8;
  unsigned seed = 1;
  double relative_tolerance = 1e-4;  // bisection stops at this relative width
  int probes = 12;             // halvings of tau below the ceiling before concluding: none found
  double time_limit_s = 0;     // wall time of the bisection after the probes (0: none)
};

struct SwitchingWitness {
  std::vector<int> modes;        // indices into the family, one cycle
  std::vector<double> durations; // s
  double spectral_radius = 0;    // of the monodromy matrix, > 1
};

struct SwitchingLowerBound {
  double dwell_time = 0;          // s, the largest tau with an unstable sequence (0 if none)
  bool found = false;             // an unstable sequence exists for some tau > 0
  SwitchingWitness witness;
  long evaluations = 0;
  bool cut_short = false;         // the time limit ended the bisection (dwell_time still witnessed)
};

/// Throws std::invalid_argument for an empty family, sizes that differ, or a non-Hurwitz mode
/// (naming it and its rightmost eigenvalue).
SwitchingLowerBound switching_lower_bound(const std::vector<Eigen::MatrixXd>& modes,
                                          const SwitchingLowerBoundOptions& options = {},
                                          const std::vector<std::string>& names = {});

/// rho(prod_k exp(A_{modes[k]} durations[k])), the product taken in time order (first interval
/// rightmost).
double monodromy_spectral_radius(const std::vector<Eigen::MatrixXd>& family,
                                 const std::vector<int>& modes, const std::vector<double>& durations);

}  // namespace mast::problems
