#pragma once
// The uncertainty of every least-squares estimate in mast, computed one way.
//
// Gauss-Newton covariance. With J the residual Jacobian at the estimate, restricted to the
// estimated entries (not fixed, not on a bound), D = diag(1 / column norms of J) and the thin
// SVD J D = U S V^T:
//   Cov = s^2 D V S^-2 V^T D,   s^2 = sum r^2 / (m - p),
// m residuals and p estimated entries. The SVD (never the inverse of J^T J, which squares the
// condition number) of the equilibrated Jacobian decides the rank: singular values below
// rank_tolerance * S_max are null directions. The assumptions are those of the classical
// theory: a true model and independent, equal-variance residuals (in the units the residual
// blocks are scaled to); correlated errors make the standard errors optimistic.
//
// Flags, per parameter (named in every fit's JSON and report):
//   at_bound        the estimate lies within bound_tolerance (relative to the bound width, or
//                   absolute for a one-sided bound) of a bound: the optimum is not stationary
//                   there, the entry is left out of the covariance, its standard error is NaN
//   null_direction  the entry has a component above null_component in a right singular vector
//                   whose singular value is below near_null_tolerance * S_max (including the
//                   rank-deficient ones): the data cannot tell it apart from a combination of
//                   the others; its standard error is +inf when the direction is null
//   relative_stderr stderr / |estimate| above max_relative_stderr (only for entries whose
//                   relative error means something: ParameterBlock names are physical, so the
//                   caller passes which entries to test)
// "practically unidentifiable" = null_direction or relative_stderr.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "mast/solvers/least_squares/least_squares_problem.hpp"
#include "mast/solvers/least_squares/least_squares_solver.hpp"

namespace mast::solvers {

struct UncertaintyOptions {
  double rank_tolerance = 1e-10;       ///< relative singular value of J D below which it is null
  double near_null_tolerance = 1e-4;   ///< relative singular value of a near-null direction
  double null_component = 0.1;         ///< |V(j, k)| that ties entry j to direction k
  double max_relative_stderr = 1.0;    ///< relative standard error that flags an entry
  double bound_tolerance = 1e-6;       ///< relative to the bound width (absolute if one-sided)
};

enum class ParameterFlag { none, at_bound, null_direction, relative_stderr };
const char* to_string(ParameterFlag flag);

struct Uncertainty {
  int residuals = 0, estimated = 0;  ///< m, p
  int rank = 0;                      ///< of J D over the estimated entries
  double residual_scale = 0;         ///< s (NaN when m <= p)
  double condition = 0;              ///< S_max / S_min of J D (inf if rank deficient)
  Eigen::VectorXd stderrs;           ///< every entry: 0 fixed, NaN at a bound or when m <= p,
                                     ///< +inf along a null direction
  Eigen::MatrixXd covariance;        ///< every entry (zero rows and columns for fixed entries,
                                     ///< NaN for entries at a bound or tied to a direction of
                                     ///< singular value below rank_tolerance)
  Eigen::MatrixXd correlation;       ///< identity on fixed entries, NaN where covariance is
  std::vector<bool> fixed;
  std::vector<ParameterFlag> flags;  ///< the first flag that applies, in the order above
  std::string message;               ///< why standard errors are missing, empty if they are not

  bool identifiable(int j) const;  ///< no null_direction or relative_stderr flag
  /// The entries carrying a flag, as "name: flag" for reports.
  std::vector<std::string> flag_descriptions(const std::vector<std::string>& names) const;
};

/// From residuals r and Jacobian J at estimate x (every entry of the problem), with the
/// problem's bounds and fixed entries (empty lower or upper: unbounded). `relative_check` lists
/// entries tested for relative_stderr (empty: none). Throws std::invalid_argument for
/// mismatched sizes and for non-finite residuals, Jacobian or estimate.
Uncertainty gauss_newton_uncertainty(const Eigen::VectorXd& r, const Eigen::MatrixXd& J,
                                     const Eigen::VectorXd& x, const Eigen::VectorXd& lower,
                                     const Eigen::VectorXd& upper, const std::vector<bool>& relative_check,
                                     const UncertaintyOptions& options = {});
/// The same at the problem's estimate x, evaluating r and J.
Uncertainty gauss_newton_uncertainty(const LeastSquaresProblem& problem, const Eigen::VectorXd& x,
                                     const std::vector<bool>& relative_check,
                                     const UncertaintyOptions& options = {});

/// Profile-likelihood interval of one entry: the set of values v for which the cost minimised
/// over the other entries with entry j held at v stays below
///   S(v) <= S_min (1 + z^2 / (m - p)),
/// which for a linear model is exactly estimate +- z * (Gauss-Newton stderr). The search
/// steps out from the estimate and bisects on each side; a side that reaches a bound first is
/// open (the bound is reported).
struct ProfileInterval {
  int parameter = 0;
  double estimate = 0, lower = 0, upper = 0;
  bool lower_open = false, upper_open = false;  ///< the bound was reached within the level
  int solves = 0;                               ///< re-optimisations
  bool success = false;                         ///< every re-optimisation succeeded, or, cut short
                                                ///< on its budget, either reached a point below
                                                ///< the threshold or decided nothing: then the
                                                ///< interval is widened over it (open at the
                                                ///< bound when stepping out) and `message` says so
  std::string message;
};
struct ProfileOptions {
  double z = 1.959963984540054;  ///< normal quantile (95 %); 2 for a "2-sigma" interval
  double relative_accuracy = 1e-3;  ///< of each end, relative to the initial step
  int max_solves = 80;           ///< per interval
};
ProfileInterval profile_interval(const LeastSquaresProblem& problem, const LeastSquaresResult& fit, int parameter,
                                 const LeastSquaresOptions& solve = {}, const ProfileOptions& options = {});

/// Parametric bootstrap: B synthetic data sets from the fitted model with independent normal
/// errors of the fitted scale s, r_b(x) = r(x) - r(x_hat) + s e_b (e_b standard normal, seeded),
/// each re-fitted from x_hat; the spread of the re-fitted estimates. Replicates run on
/// `threads` threads (Ceres back-ends only; others run serially) with results independent of
/// the number of threads.
struct BootstrapOptions {
  int replicates = 200;
  /// Replicate b draws its errors, in residual order, as Box-Muller pairs (cosine first) of
  /// uniforms u = (w >> 11) 2^-53 (the first of a pair as 1 - u) from a splitmix64 stream whose
  /// state starts at splitmix64(seed) ^ (b * 0xD1B54A32D192ED03) and is advanced once: integer
  /// arithmetic only, so the draws are the same for every standard library and thread count.
  std::uint64_t seed = 1;
  int threads = 1;
  double z = 1.959963984540054;
};
struct BootstrapResult {
  Eigen::MatrixXd estimates;        ///< replicates x parameters (failed replicates left out)
  Eigen::VectorXd mean, stderrs;    ///< over successful replicates
  Eigen::VectorXd lower, upper;     ///< percentile interval at the level of z
  int succeeded = 0, failed = 0;
};
BootstrapResult parametric_bootstrap(const LeastSquaresProblem& problem, const LeastSquaresResult& fit,
                                     const LeastSquaresOptions& solve = {}, const BootstrapOptions& options = {});

}  // namespace mast::solvers
