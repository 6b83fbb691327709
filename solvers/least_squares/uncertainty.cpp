#include "mast/solvers/least_squares/uncertainty.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>

namespace mast::solvers {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string entry_name(const std::vector<std::string>& names, int j) {
  if (j < static_cast<int>(names.size())) return names[static_cast<std::size_t>(j)];
  return "x[" + std::to_string(j) + "]";
}

std::string join_names(const std::vector<std::string>& names, const std::vector<int>& entries) {
  std::string out;
  for (int j : entries) out += (out.empty() ? "" : ", ") + entry_name(names, j);
  return out;
}

bool at_bound(double x, double lower, double upper, double tolerance) {
  const bool has_lower = std::isfinite(lower), has_upper = std::isfinite(upper);
  // Relative to the width when both sides are bounded, so the rule does not depend on units.
  const double tol = has_lower && has_upper ? tolerance * (upper - lower) : tolerance;
  return (has_lower && x - lower <= tol) || (has_upper && upper - x <= tol);
}

Uncertainty gauss_newton(const Eigen::VectorXd& r, const Eigen::MatrixXd& J, const Eigen::VectorXd& x,
                         const Eigen::VectorXd& lower_in, const Eigen::VectorXd& upper_in,
                         const std::vector<bool>& relative_check, const UncertaintyOptions& options,
                         const std::vector<std::string>& names) {
  const Eigen::Index n = x.size();
  const auto size_error = [](const std::string& what, Eigen::Index got, Eigen::Index want) {
    return std::invalid_argument("gauss_newton_uncertainty: " + what + " has " + std::to_string(got) +
                                 " entries, expected " + std::to_string(want));
  };
  if (J.rows() != r.size())
    throw size_error("the Jacobian's row count", J.rows(), r.size());
  if (J.cols() != n) throw size_error("the Jacobian's column count", J.cols(), n);
  if (lower_in.size() != 0 && lower_in.size() != n) throw size_error("lower", lower_in.size(), n);
  if (upper_in.size() != 0 && upper_in.size() != n) throw size_error("upper", upper_in.size(), n);
  if (!relative_check.empty() && static_cast<Eigen::Index>(relative_check.size()) != n)
    throw size_error("relative_check", static_cast<Eigen::Index>(relative_check.size()), n);
  if (!(options.rank_tolerance >= 0) || !(options.near_null_tolerance >= 0) || !(options.null_component >= 0) ||
      !(options.bound_tolerance >= 0))
    throw std::invalid_argument(
        "gauss_newton_uncertainty: rank_tolerance, near_null_tolerance, null_component and bound_tolerance "
        "must be non-negative");
  // NaN would leave the SVD's iteration without a meaning (or an end).
  if (!r.allFinite() || !J.allFinite() || !x.allFinite())
    throw std::invalid_argument("gauss_newton_uncertainty: the residuals, Jacobian or estimate have non-finite entries");
  const Eigen::VectorXd lower = lower_in.size() ? lower_in : Eigen::VectorXd::Constant(n, -kInf);
  const Eigen::VectorXd upper = upper_in.size() ? upper_in : Eigen::VectorXd::Constant(n, kInf);

  Uncertainty u;
  u.residuals = static_cast<int>(r.size());
  u.fixed.assign(static_cast<std::size_t>(n), false);
  u.flags.assign(static_cast<std::size_t>(n), ParameterFlag::none);
  u.stderrs = Eigen::VectorXd::Zero(n);
  u.covariance = Eigen::MatrixXd::Zero(n, n);

  std::vector<int> estimated, bounded;
  for (Eigen::Index j = 0; j < n; ++j) {
    const auto k = static_cast<std::size_t>(j);
    if (lower[j] == upper[j]) {
      u.fixed[k] = true;
    } else if (at_bound(x[j], lower[j], upper[j], options.bound_tolerance)) {
      u.flags[k] = ParameterFlag::at_bound;
      bounded.push_back(static_cast<int>(j));
    } else {
      estimated.push_back(static_cast<int>(j));
    }
  }
  const int m = u.residuals;
  const int p = static_cast<int>(estimated.size());
  u.estimated = p;
  u.residual_scale = m > p ? std::sqrt(r.squaredNorm() / (m - p)) : kNaN;

  std::vector<std::string> why;
  if (!bounded.empty()) why.push_back("at a bound (left out of the covariance): " + join_names(names, bounded));
  if (m <= p)
    why.push_back(std::to_string(m) + " residuals for " + std::to_string(p) +
                  " estimated entries: no residual scale");

  for (int j : bounded) {
    u.stderrs[j] = kNaN;
    for (Eigen::Index i = 0; i < n; ++i)
      if (!u.fixed[static_cast<std::size_t>(i)]) u.covariance(j, i) = u.covariance(i, j) = kNaN;
  }

  // The covariance without s^2, over the estimated entries; the correlation comes from it so that
  // it exists even for an exact fit (s = 0).
  Eigen::MatrixXd unscaled = Eigen::MatrixXd::Zero(p, p);
  std::vector<bool> tied(static_cast<std::size_t>(p), false);
  if (p == 0) {
    u.rank = 0;
    u.condition = kNaN;
    why.push_back("no estimated entries");
  } else {
    Eigen::MatrixXd A(m, p);
    Eigen::VectorXd d(p);
    for (int c = 0; c < p; ++c) {
      const double norm = J.col(estimated[static_cast<std::size_t>(c)]).norm();
      // A column of zeros stays zero and shows up as a null direction.
      d[c] = norm > 0 ? 1.0 / norm : 1.0;
      A.col(c) = J.col(estimated[static_cast<std::size_t>(c)]) * d[c];
    }
    // The full V: when m < p the directions beyond the m singular values are null too.
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
    const Eigen::MatrixXd& V = svd.matrixV();
    Eigen::VectorXd sv = Eigen::VectorXd::Zero(p);
    sv.head(svd.singularValues().size()) = svd.singularValues();
    const double smax = sv[0];
    int rank = 0;
    while (rank < p && smax > 0 && sv[rank] > options.rank_tolerance * smax) ++rank;
    u.rank = rank;
    u.condition = rank == p ? smax / sv[p - 1] : kInf;

    std::vector<int> null_entries;
    for (int c = 0; c < p; ++c) {
      bool near = false;
      for (int k = 0; k < p; ++k) {
        if (std::abs(V(c, k)) <= options.null_component) continue;
        if (k >= rank) tied[static_cast<std::size_t>(c)] = true;
        if (!(sv[k] >= options.near_null_tolerance * smax)) near = true;
      }
      if (smax == 0) tied[static_cast<std::size_t>(c)] = near = true;
      if (near) u.flags[static_cast<std::size_t>(estimated[static_cast<std::size_t>(c)])] = ParameterFlag::null_direction;
      if (tied[static_cast<std::size_t>(c)]) null_entries.push_back(estimated[static_cast<std::size_t>(c)]);
    }
    if (rank < p)
      why.push_back("rank " + std::to_string(rank) + " of " + std::to_string(p) +
                    (null_entries.empty() ? std::string(": the null directions tie no entry above null_component")
                                          : "; along a null direction (standard error +inf): " +
                                                join_names(names, null_entries)));

    // D V S^-1 over the non-null subspace: the pseudo-inverse when rank deficient.
    const Eigen::MatrixXd W = d.asDiagonal() * V.leftCols(rank) * sv.head(rank).cwiseInverse().asDiagonal();
    unscaled = W * W.transpose();
  }

  const double s2 = u.residual_scale * u.residual_scale;
  for (int a = 0; a < p; ++a) {
    const int ja = estimated[static_cast<std::size_t>(a)];
    for (int b = 0; b < p; ++b) {
      const int jb = estimated[static_cast<std::size_t>(b)];
      const bool missing = tied[static_cast<std::size_t>(a)] || tied[static_cast<std::size_t>(b)];
      u.covariance(ja, jb) = missing ? kNaN : s2 * unscaled(a, b);
    }
    u.stderrs[ja] = tied[static_cast<std::size_t>(a)] ? kInf : std::sqrt(s2 * unscaled(a, a));
  }

  u.correlation = Eigen::MatrixXd::Identity(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j)
      if (std::isnan(u.covariance(i, j))) u.correlation(i, j) = kNaN;
  for (int a = 0; a < p; ++a)
    for (int b = 0; b < p; ++b) {
      const int ja = estimated[static_cast<std::size_t>(a)], jb = estimated[static_cast<std::size_t>(b)];
      if (std::isnan(u.covariance(ja, jb))) continue;
      u.correlation(ja, jb) = a == b ? 1.0 : unscaled(a, b) / std::sqrt(unscaled(a, a) * unscaled(b, b));
    }

  for (int j : estimated) {
    const auto k = static_cast<std::size_t>(j);
    if (u.flags[k] != ParameterFlag::none || relative_check.empty() || !relative_check[k]) continue;
    // x = 0 gives an infinite relative error: flagged unless the standard error is 0 too.
    if (u.stderrs[j] / std::abs(x[j]) > options.max_relative_stderr) u.flags[k] = ParameterFlag::relative_stderr;
  }

  for (const std::string& w : why) u.message += (u.message.empty() ? "" : "; ") + w;
  return u;
}

}  // namespace

const char* to_string(ParameterFlag flag) {
  switch (flag) {
    case ParameterFlag::none: return "none";
    case ParameterFlag::at_bound: return "at_bound";
    case ParameterFlag::null_direction: return "null_direction";
    case ParameterFlag::relative_stderr: return "relative_stderr";
  }
  return "unknown";
}

bool Uncertainty::identifiable(int j) const {
  if (j < 0 || j >= static_cast<int>(flags.size()))
    throw std::invalid_argument("Uncertainty::identifiable: entry " + std::to_string(j) + " of " +
                                std::to_string(flags.size()));
  const ParameterFlag f = flags[static_cast<std::size_t>(j)];
  return f != ParameterFlag::null_direction && f != ParameterFlag::relative_stderr;
}

std::vector<std::string> Uncertainty::flag_descriptions(const std::vector<std::string>& names) const {
  if (!names.empty() && names.size() != flags.size())
    throw std::invalid_argument("Uncertainty::flag_descriptions: " + std::to_string(names.size()) +
                                " names for " + std::to_string(flags.size()) + " entries");
  std::vector<std::string> out;
  for (std::size_t j = 0; j < flags.size(); ++j)
    if (flags[j] != ParameterFlag::none)
      out.push_back(entry_name(names, static_cast<int>(j)) + ": " + to_string(flags[j]));
  return out;
}

Uncertainty gauss_newton_uncertainty(const Eigen::VectorXd& r, const Eigen::MatrixXd& J, const Eigen::VectorXd& x,
                                     const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                                     const std::vector<bool>& relative_check, const UncertaintyOptions& options) {
  return gauss_newton(r, J, x, lower, upper, relative_check, options, {});
}

Uncertainty gauss_newton_uncertainty(const LeastSquaresProblem& problem, const Eigen::VectorXd& x,
                                     const std::vector<bool>& relative_check, const UncertaintyOptions& options) {
  const int n = problem.num_parameters();
  if (x.size() != n)
    throw std::invalid_argument("gauss_newton_uncertainty: the estimate has " + std::to_string(x.size()) +
                                " entries, the problem " + std::to_string(n) + " parameters");
  Eigen::VectorXd r;
  Eigen::MatrixXd J;
  problem.evaluate(x, r, &J);
  std::vector<std::string> names;
  for (int j = 0; j < n; ++j) names.push_back(problem.parameter_name(j));
  return gauss_newton(r, J, x, problem.lower(), problem.upper(), relative_check, options, names);
}

// ---------------------------------------------------------------------------------------------
// Profile intervals

namespace {

/// The problem with one entry held at a value, re-solved from a start point.
class Profiler {
 public:
  Profiler(const LeastSquaresProblem& problem, int parameter, const LeastSquaresOptions& solve)
      : problem_(problem), solve_(solve) {
    const auto& blocks = problem.parameter_blocks();
    int offset = 0;
    for (std::size_t b = 0; b < blocks.size(); ++b) {
      const int size = static_cast<int>(blocks[b].initial.size());
      if (parameter < offset + size) {
        block_ = b;
        local_ = parameter - offset;
        block_offset_ = offset;
        break;
      }
      offset += size;
    }
    all_lower_ = problem.lower();
    all_upper_ = problem.upper();
    lower_ = all_lower_.segment(block_offset_, blocks[block_].initial.size());
    upper_ = all_upper_.segment(block_offset_, blocks[block_].initial.size());
  }

  /// Minimises with the entry at v, the others starting from `start` (every entry).
  LeastSquaresResult solve(double v, const Eigen::VectorXd& start) {
    const auto& blocks = problem_.parameter_blocks();
    Eigen::VectorXd lo = lower_, up = upper_;
    lo[local_] = up[local_] = v;
    const std::string name = blocks[block_].name;
    problem_.set_bounds(name, lo, up);
    // A back-end's optimum may sit an ulp outside a bound after unscaling; validation would
    // reject it as a start.
    const Eigen::VectorXd inside = start.cwiseMax(all_lower_).cwiseMin(all_upper_);
    int offset = 0;
    for (const ParameterBlock& b : blocks) {
      const auto size = b.initial.size();
      Eigen::VectorXd initial = inside.segment(offset, size);
      if (b.name == name) initial[local_] = v;
      problem_.set_initial(b.name, initial);
      offset += static_cast<int>(size);
    }
    ++solves;
    return solve_least_squares(problem_, solve_);
  }

  int solves = 0;

 private:
  LeastSquaresProblem problem_;
  LeastSquaresOptions solve_;
  std::size_t block_ = 0;
  int local_ = 0, block_offset_ = 0;
  Eigen::VectorXd all_lower_, all_upper_, lower_, upper_;
};

std::string value_text(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.9g", v);
  return buffer;
}

}  // namespace

ProfileInterval profile_interval(const LeastSquaresProblem& problem, const LeastSquaresResult& fit, int parameter,
                                 const LeastSquaresOptions& solve, const ProfileOptions& options) {
  const int n = problem.num_parameters();
  if (parameter < 0 || parameter >= n)
    throw std::invalid_argument("profile_interval: parameter " + std::to_string(parameter) + " of a problem of " +
                                std::to_string(n) + " parameters");
  if (fit.x.size() != n)
    throw std::invalid_argument("profile_interval: the fit has " + std::to_string(fit.x.size()) +
                                " parameters, the problem " + std::to_string(n));
  if (!(options.z > 0) || !(options.relative_accuracy > 0) || options.max_solves < 1)
    throw std::invalid_argument("profile_interval: z and relative_accuracy must be positive, max_solves at least 1");
  check_least_squares_solver(solve.solver);

  const std::string name = problem.parameter_name(parameter);
  ProfileInterval out;
  out.parameter = parameter;
  out.estimate = fit.x[parameter];
  out.lower = out.upper = kNaN;
  if (!fit.success()) {
    out.message = "the fit of '" + name + "' did not succeed (" + std::string(to_string(fit.status)) + ")";
    return out;
  }
  const double lower_bound = problem.lower()[parameter], upper_bound = problem.upper()[parameter];
  if (lower_bound == upper_bound) {
    out.lower = out.upper = out.estimate;
    out.lower_open = out.upper_open = true;
    out.success = true;
    out.message = "'" + name + "' is fixed";
    return out;
  }

  const Uncertainty gn = gauss_newton_uncertainty(problem, fit.x, {});
  if (gn.residuals <= gn.estimated) {
    out.message = std::to_string(gn.residuals) + " residuals for " + std::to_string(gn.estimated) +
                  " estimated entries: no profile threshold";
    return out;
  }
  // S = 2 cost; the ratio S(v) / S_min is the same in either.
  const double threshold = 2 * fit.cost * (1 + options.z * options.z / (gn.residuals - gn.estimated));
  const double se = gn.stderrs[parameter];
  const double step0 = std::isfinite(se) && se > 0 ? se
                       : out.estimate != 0     ? 0.1 * std::abs(out.estimate)
                                               : 1.0;
  const double accuracy = options.relative_accuracy * step0;

  Profiler profiler(problem, parameter, solve);
  std::string failure;
  bool exhausted = false;
  // A re-optimisation stopped on its budget above the threshold decides nothing at its value:
  // the interval is then widened over that value (open at the bound when stepping out), never
  // shortened, and the note says so.
  bool unresolved = false;
  std::string note;
  const auto attempt = [&](double v, const Eigen::VectorXd& start, LeastSquaresResult& res) {
    if (profiler.solves >= options.max_solves) {
      exhausted = true;
      failure = "more than " + std::to_string(options.max_solves) + " re-optimisations";
      return false;
    }
    res = profiler.solve(v, start);
    // A re-optimisation cut short still proves that v lies inside the interval when the point it
    // reached is below the threshold (the minimum over the others is lower still); above it,
    // it proves nothing.
    const bool proves_inside = res.x.size() == fit.x.size() && std::isfinite(res.cost) && 2 * res.cost <= threshold;
    unresolved = !res.success() && !proves_inside && res.status != Status::failed &&
                 res.status != Status::invalid_problem && res.status != Status::numerical_error;
    if (!res.success() && !proves_inside) {
      failure = "the re-optimisation with '" + name + "' = " + value_text(v) + " failed (" +
                std::string(to_string(res.status)) + (res.solver_message.empty() ? "" : ": " + res.solver_message) +
                (res.message.empty() ? "" : "; " + res.message) + ")";
      return false;
    }
    return true;
  };

  // One side: dir = +1 (upper end) or -1. Returns false on failure.
  const auto side = [&](double dir, double bound, double& end, bool& open) {
    double inside = out.estimate, inside_cost = 2 * fit.cost;
    Eigen::VectorXd inside_x = fit.x;
    if (dir * (bound - inside) <= 0) {  // the estimate is on this bound
      end = bound;
      open = true;
      return true;
    }
    double step = step0, outside = kNaN, outside_cost = kNaN;
    LeastSquaresResult res;
    while (true) {
      double v = out.estimate + dir * step;
      const bool at_bound = dir * (v - bound) >= 0;
      if (at_bound) v = bound;
      if (!std::isfinite(v)) {
        failure = "the cost stays below the threshold out to '" + name + "' = " + value_text(inside) +
                  ": the interval does not close";
        return false;
      }
      if (!attempt(v, inside_x, res)) {
        if (unresolved && !exhausted) {
          note += (note.empty() ? "" : "; ") + std::string("not resolved beyond '") + name + "' = " + value_text(inside) +
                  " (" + std::string(to_string(res.status)) + " at " + value_text(v) + "): open at the bound";
          end = bound;
          open = true;
          return true;
        }
        if (exhausted)
          failure += "; the cost stays below the threshold out to '" + name + "' = " + value_text(inside) +
                     ": the interval does not close";
        return false;
      }
      if (2 * res.cost > threshold) {
        outside = v;
        outside_cost = 2 * res.cost;
        break;
      }
      inside = v;
      inside_cost = 2 * res.cost;
      inside_x = res.x;
      if (at_bound) {
        end = bound;
        open = true;
        return true;
      }
      step *= 2;
    }
    // Safeguarded false position on S(v) - threshold (S is smooth, so the interpolated point is
    // close to the crossing; clamping it into the middle 80 % of the bracket keeps the bracket
    // shrinking), until the bracket is below the accuracy or S is at the threshold to 1e-3 of
    // the threshold's rise over S_min.
    const double close = 1e-3 * (threshold - 2 * fit.cost);
    while (std::abs(outside - inside) > accuracy) {
      const double w = std::clamp((threshold - inside_cost) / (outside_cost - inside_cost), 0.1, 0.9);
      const double v = inside + w * (outside - inside);
      if (!attempt(v, inside_x, res)) {
        if (!unresolved || exhausted) return false;
        note += (note.empty() ? "" : "; ") + std::string("'") + name + "' = " + value_text(v) + " not resolved (" +
                std::string(to_string(res.status)) + "): counted inside";
        inside = v;
        continue;
      }
      if (2 * res.cost > threshold) {
        outside = v;
        outside_cost = 2 * res.cost;
      } else {
        inside = v;
        inside_cost = 2 * res.cost;
        inside_x = res.x;
      }
      if (std::abs(2 * res.cost - threshold) <= close) break;
    }
    // The crossing inside the last bracket, by linear interpolation of S.
    const double t = std::clamp((threshold - inside_cost) / (outside_cost - inside_cost), 0.0, 1.0);
    end = inside + t * (outside - inside);
    open = false;
    return true;
  };

  const bool ok = side(-1.0, lower_bound, out.lower, out.lower_open) &&
                  side(+1.0, upper_bound, out.upper, out.upper_open);
  out.solves = profiler.solves;
  if (!ok) {
    out.message = "profile of '" + name + "': " + failure;
    return out;
  }
  out.success = true;
  out.message = note;
  return out;
}

// ---------------------------------------------------------------------------------------------
// Parametric bootstrap

namespace {

// splitmix64 (Steele, Lea and Flood): fixed arithmetic on 64-bit integers, hence the same stream
// on every platform and standard library.
std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

/// Standard normal draws by Box-Muller on one splitmix64 stream.
class NormalStream {
 public:
  NormalStream(std::uint64_t seed, std::uint64_t replicate) {
    // Each replicate's stream depends on the seed and its index only, not on which thread runs it.
    std::uint64_t s = seed;
    state_ = splitmix64(s) ^ (replicate * 0xD1B54A32D192ED03ULL);
    splitmix64(state_);
  }
  double next() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    // u1 in (0, 1] so that the logarithm is finite, u2 in [0, 1).
    const double u1 = 1.0 - static_cast<double>(splitmix64(state_) >> 11) * 0x1.0p-53;
    const double u2 = static_cast<double>(splitmix64(state_) >> 11) * 0x1.0p-53;
    const double radius = std::sqrt(-2.0 * std::log(u1));
    const double angle = 2.0 * std::numbers::pi * u2;
    spare_ = radius * std::sin(angle);
    has_spare_ = true;
    return radius * std::cos(angle);
  }

 private:
  std::uint64_t state_ = 0;
  double spare_ = 0;
  bool has_spare_ = false;
};

/// Quantile q of sorted values, linear between order statistics.
double quantile(const std::vector<double>& sorted, double q) {
  const double h = q * static_cast<double>(sorted.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

}  // namespace

BootstrapResult parametric_bootstrap(const LeastSquaresProblem& problem, const LeastSquaresResult& fit,
                                     const LeastSquaresOptions& solve, const BootstrapOptions& options) {
  const int n = problem.num_parameters();
  if (fit.x.size() != n)
    throw std::invalid_argument("parametric_bootstrap: the fit has " + std::to_string(fit.x.size()) +
                                " parameters, the problem " + std::to_string(n));
  if (options.replicates < 1 || options.threads < 1 || !(options.z > 0))
    throw std::invalid_argument("parametric_bootstrap: replicates and threads must be at least 1, z positive");
  check_least_squares_solver(solve.solver);
  if (!fit.success())
    throw std::invalid_argument("parametric_bootstrap: the fit did not succeed (" +
                                std::string(to_string(fit.status)) + ")");

  const Uncertainty gn = gauss_newton_uncertainty(problem, fit.x, {});
  if (!std::isfinite(gn.residual_scale))
    throw std::invalid_argument("parametric_bootstrap: " + std::to_string(gn.residuals) + " residuals for " +
                                std::to_string(gn.estimated) + " estimated entries, no residual scale");
  const double s = gn.residual_scale;

  // r_b(x) = r(x) + offset_b with r(x) including any existing offset o:
  // offset_b = o - r(x_hat) + s e_b, so that r_b(x_hat) = s e_b.
  Eigen::VectorXd r_hat;
  problem.evaluate(fit.x, r_hat);
  const int m = static_cast<int>(r_hat.size());
  const Eigen::VectorXd base =
      (problem.residual_offset().size() ? problem.residual_offset() : Eigen::VectorXd::Zero(m)) - r_hat;

  LeastSquaresProblem start = problem;
  {
    const Eigen::VectorXd x_hat = fit.x.cwiseMax(problem.lower()).cwiseMin(problem.upper());
    int offset = 0;
    for (const ParameterBlock& b : problem.parameter_blocks()) {
      start.set_initial(b.name, x_hat.segment(offset, b.initial.size()));
      offset += static_cast<int>(b.initial.size());
    }
  }

  const int B = options.replicates;
  std::vector<Eigen::VectorXd> estimates(static_cast<std::size_t>(B));
  std::vector<char> ok(static_cast<std::size_t>(B), 0);
  std::atomic<int> next{0};
  std::exception_ptr error;
  std::atomic<bool> errored{false};
  const auto work = [&] {
    LeastSquaresProblem replicate = start;
    for (int b; (b = next.fetch_add(1)) < B && !errored.load();) {
      try {
        NormalStream normal(options.seed, static_cast<std::uint64_t>(b));
        Eigen::VectorXd offset = base;
        for (int i = 0; i < m; ++i) offset[i] += s * normal.next();
        replicate.set_residual_offset(std::move(offset));
        const LeastSquaresResult res = solve_least_squares(replicate, solve);
        if (res.success() && res.x.size() == n && res.x.allFinite()) {
          estimates[static_cast<std::size_t>(b)] = res.x;
          ok[static_cast<std::size_t>(b)] = 1;
        }
      } catch (...) {
        if (!errored.exchange(true)) error = std::current_exception();
      }
    }
  };
  // Ceres problems share no state, other back-ends may (Ipopt's MUMPS): those run serially.
  const bool threaded = solve.solver.rfind("ceres", 0) == 0;
  const int threads = threaded ? std::min(options.threads, B) : 1;
  if (threads == 1) {
    work();
  } else {
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t) pool.emplace_back(work);
    for (std::thread& t : pool) t.join();
  }
  if (error) std::rethrow_exception(error);

  BootstrapResult out;
  for (char k : ok) (k ? out.succeeded : out.failed) += 1;
  out.estimates.resize(out.succeeded, n);
  for (int b = 0, row = 0; b < B; ++b)
    if (ok[static_cast<std::size_t>(b)]) out.estimates.row(row++) = estimates[static_cast<std::size_t>(b)].transpose();

  out.mean = Eigen::VectorXd::Constant(n, kNaN);
  out.stderrs = Eigen::VectorXd::Constant(n, kNaN);
  out.lower = Eigen::VectorXd::Constant(n, kNaN);
  out.upper = Eigen::VectorXd::Constant(n, kNaN);
  if (out.succeeded == 0) return out;
  // The two-sided level of z: P(|N(0,1)| <= z) = erf(z / sqrt 2).
  const double tail = 0.5 * std::erfc(options.z / std::numbers::sqrt2);
  for (int j = 0; j < n; ++j) {
    const Eigen::VectorXd col = out.estimates.col(j);
    out.mean[j] = col.mean();
    if (out.succeeded > 1)
      out.stderrs[j] = std::sqrt((col.array() - out.mean[j]).square().sum() / (out.succeeded - 1));
    std::vector<double> sorted(col.data(), col.data() + col.size());
    std::sort(sorted.begin(), sorted.end());
    out.lower[j] = quantile(sorted, tail);
    out.upper[j] = quantile(sorted, 1 - tail);
  }
  return out;
}

}  // namespace mast::solvers
