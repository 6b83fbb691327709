#pragma once
// Every dwell-time certificate for one family, in one call: the Morse bound (a), its
// Lyapunov version (b), the Geromel-Colaneri LMI (c), the common quadratic Lyapunov test (d) and
// the lower bound from unstable periodic switching (e), with a verdict.
//
// All upper bounds are valid dwell times (every switching signal whose intervals are all at least
// the bound is exponentially stable); the lower bound is a time below which some such signal is
// unstable, so lower <= min(upper) always, and the true minimum dwell time lies in between.
// The lower-bound search is capped at the smallest upper bound: no unstable sequence can have all
// intervals above a valid dwell time.
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "mast/problems/dwell_time/geromel_colaneri.hpp"
#include "mast/problems/dwell_time/geromel_colaneri_penalty.hpp"
#include "mast/problems/dwell_time/lyapunov_bound.hpp"
#include "mast/problems/dwell_time/mode_family.hpp"
#include "mast/problems/dwell_time/morse_bound.hpp"
#include "mast/problems/dwell_time/polynomial_lyapunov_bound.hpp"
#include "mast/problems/dwell_time/switching_lower_bound.hpp"

namespace mast::problems {

struct DwellTimeCertificateOptions {
  bool lyapunov = true;
  bool lmi = true;
  bool lower_bound = true;
  // The LMIs grow as m n^2 / 2 variables (CSDP's Schur complement as their square); above this
  // state dimension they are skipped and reported as such (a 20x20 pair took about 2 minutes).
  int lmi_max_dimension = 12;
  // Above lmi_max_dimension, second-order families (consensus) still get both LMIs, over a basis
  // of Lyapunov matrices (lyapunov_basis.hpp): Chebyshev degree of each mode's stiffness, and the
  // bisection's relative tolerance (each solve costs seconds there). The rounds of jump images
  // are geromel_colaneri.jump_image_levels.
  int lmi_basis_degree = 1;
  double lmi_basis_relative_tolerance = 1e-3;
  GeromelColaneriOptions geromel_colaneri;
  // Above lmi_max_dimension, a family without second-order structure gets the Geromel-Colaneri
  // LMI by L-BFGS on its penalty (geromel_colaneri_penalty.hpp) while its dimension is at most
  // penalty_max_dimension; the common-P test is not run there.
  int penalty_max_dimension = 200;
  PenaltyLmiOptions penalty;
  // Wall time, s, for each of the lmi, polynomial and lower-bound searches (0: none). A search
  // cut short keeps the best certified value so far and says so in `skipped`.
  double time_limit_s = 0;
  // Polynomial Lyapunov functions of degree 2N for each N listed (polynomial_lyapunov_bound.hpp),
  // after the LMI and while the power vector has at most polynomial_max_monomials entries.
  std::vector<int> polynomial_half_degrees = {2, 3, 4, 5};
  int polynomial_max_monomials = 15;
  PolynomialLyapunovOptions polynomial;
  SwitchingLowerBoundOptions switching;
  /// One line per bisection step of the lmi and polynomial searches ("T = 2.75 s certified").
  std::function<void(const std::string& step)> on_step;
  /// Called as each certificate starts ("morse", "lyapunov", "common lyapunov", "lmi", "lower
  /// bound", "polynomial degree 4", ...; those not computed are not called): for progress displays.
  std::function<void(const std::string& stage)> on_stage;
};

struct DwellTimeCertificate {
  FamilyMorseBound morse;
  std::optional<LyapunovBound> lyapunov;
  std::optional<GeromelColaneriBound> lmi;
  std::optional<CommonLyapunov> common_lyapunov;
  std::optional<SwitchingLowerBound> lower_bound;
  std::vector<PolynomialLyapunovBound> polynomial;  // one per degree computed, in increasing N
  // "full" (every P_i a free symmetric matrix) or the basis used, e.g. "second-order basis:
  // degree 1, 1 round(s) of jump images, unknowns per P_i: 17 17 (full: 4851); common P: 9".
  std::string lmi_basis;
  std::vector<std::string> skipped;  // what was not computed, and why
  // Wall time of each stage, s, in the order run (the stage names of on_stage).
  std::vector<std::pair<std::string, double>> stage_seconds;
  double dwell_time = 0;             // s, the smallest upper bound (0 with a common Lyapunov function)
  std::string best;                  // which certificate gives it
  // "stable under arbitrary switching", "dwell time certified" or, when some switching with
  // intervals at the lower bound is unstable, "dwell time certified; faster switching can be unstable".
  std::string status;
};

/// Throws std::invalid_argument for a malformed family (see mode_family.hpp).
DwellTimeCertificate certify_dwell_time(const ModeFamily& family, const DwellTimeCertificateOptions& options = {});

}  // namespace mast::problems
