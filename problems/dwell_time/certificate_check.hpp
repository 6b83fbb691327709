#pragma once
// Verifies a LyapunovCertificate (lyapunov_certificate.hpp) rigorously and without an SDP solver:
// every inequality it claims is proven, or the first that cannot be is named.
//
// For an inequality "M ≺ 0" the matrix M is enclosed entrywise (interval_enclosure.hpp), as a
// midpoint Mc and a radius R of its symmetric part, exactly as rationals. Every M of the
// enclosure then has lambda_min(-M) >= lambda_min(-Mc) - ||R||_2 (Weyl), and ||R||_2 <= ||R||_F.
// The slack L is a slack only up to the rounding of its entries: its polynomial x^{[N]}' L x^{[N]}
// has coefficients bounded by delta in sum (slack_defect_bound), and since
// ||x^{[N]}||^2 = ||x||^{2N} it moves v by at most delta ||x||^{2N}. So the claim holds when
//   S = -Mc - (rho + delta + r) I ≻ 0      with rho >= ||R||_F, some r >= 0,
// and S ≻ 0 is decided exactly: S's entries are rationals (GMP); rounded down to a grid 2^-60
// below its largest entry, with the rounding charged to the shift, they become integers whose
// positive definiteness Bareiss's fraction-free elimination decides (all leading minors
// positive). The certified margin of the inequality is the largest r found (0.9 of the floating
// estimate first, then halvings, each decided exactly). Positivity P ≻ 0 is decided the same way
// on the symmetric part of P itself (exact doubles), minus r I.
#include <optional>
#include <string>
#include <vector>

#include "mast/problems/dwell_time/lyapunov_certificate.hpp"

namespace mast::problems {

struct InequalityCheck {
  std::string name;           // "positivity P[mode 1]", "flow in mode 1", "switch mode 1 -> mode 2"
  bool passed = false;
  // Passed: the certified r (>= 0): -M - r I ≻ 0 for every M the enclosure holds, slack defect
  // charged. Failed: the floating estimate lambda_min(-Mc) - rho - delta = -lambda_max(Mc) - rho -
  // delta, clipped to <= 0 (for positivity, lambda_min(P) in floating point, clipped likewise).
  double margin = 0;
  double enclosure_radius = 0;  // rho, the upper bound on ||R||_F (0 for positivity)
  double slack_defect = 0;      // delta
};

struct CertificateVerdict {
  bool verified = false;
  double smallest_margin = 0;     // over all inequalities (their margins as above)
  std::string smallest_at;        // the inequality it belongs to
  std::vector<InequalityCheck> inequalities;  // positivity, then flow, then switches
  std::optional<InequalityCheck> first_failure;
};

/// Throws std::invalid_argument when the certificate is inconsistent: no mode, modes not square
/// or of different sizes, N < 1, T negative or not finite, P's or slacks of the wrong count or
/// size (the power vector has C(n+N-1, N) entries), non-finite entries, or a switch pair missing,
/// repeated, out of range or from a mode to itself.
CertificateVerdict verify_certificate(const LyapunovCertificate& c);

/// S ≻ 0, decided exactly: the symmetric part of s minus shift times I, scaled to integers
/// without rounding, by Bareiss's elimination.
/// (Exposed for tests.)
bool positive_definite_exactly(const Eigen::MatrixXd& s, double shift);

}  // namespace mast::problems
