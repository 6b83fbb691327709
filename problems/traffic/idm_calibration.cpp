#include "mast/problems/traffic/idm_calibration.hpp"

#include <algorithm>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>
#include "mast/common/text.hpp"
#include "mast/solvers/least_squares/residual_blocks.hpp"

namespace mast::problems {
namespace {

[[noreturn]] void fail(const FollowerCase& c, const std::string& what) {
  throw std::invalid_argument("follower case '" + c.name + "': " + what);
}

[[noreturn]] void fail_row(const FollowerCase& c, std::size_t row, const std::string& what) {
  fail(c, "row " + std::to_string(row) + ": " + what);
}

// The residuals of one case for the full parameter block.
struct CaseResiduals {
  std::shared_ptr<const FollowerCase> c;  // the problem owns a copy
  IdmObjective objective;
  IdmSimulationOptions simulation;

  template <class S>
  void operator()(const std::vector<solvers::Vec<S>>& x, solvers::Vec<S>& r) const {
    r = idm_case_residuals<S>(*c, x[0], objective, simulation);
  }
};

}  // namespace

void validate(const FollowerCase& c) {
  const std::size_t n = c.t.size();
  if (n < 2) fail(c, std::to_string(n) + " samples; a follower case needs at least 2");
  const auto check_size = [&](const std::vector<double>& v, const char* what) {
    if (v.size() != n)
      fail(c, std::string(what) + " has " + std::to_string(v.size()) + " values, t has " +
                  std::to_string(n));
  };
  check_size(c.y, "y");
  check_size(c.vy, "vy");
  check_size(c.leader_y, "leader_y");
  check_size(c.leader_vy, "leader_vy");
  if (!(c.length > 0) || !std::isfinite(c.length)) fail(c, "length " + common::shortest(c.length) + " m is not > 0");
  if (!(c.leader_length > 0) || !std::isfinite(c.leader_length))
    fail(c, "leader_length " + common::shortest(c.leader_length) + " m is not > 0");
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(c.t[i])) fail_row(c, i, "t = " + common::shortest(c.t[i]) + " is not finite");
    if (!std::isfinite(c.y[i])) fail_row(c, i, "y = " + common::shortest(c.y[i]) + " m is not finite");
    if (!std::isfinite(c.vy[i])) fail_row(c, i, "vy = " + common::shortest(c.vy[i]) + " m/s is not finite");
    if (c.vy[i] < 0) fail_row(c, i, "vy = " + common::shortest(c.vy[i]) + " m/s is negative (IDM vehicles do not reverse)");
    if (i > 0 && !(c.t[i] > c.t[i - 1]))
      fail_row(c, i, "t = " + common::shortest(c.t[i]) + " s does not increase (row " + std::to_string(i - 1) +
                         " has " + common::shortest(c.t[i - 1]) + " s)");
    const bool ly_nan = std::isnan(c.leader_y[i]), lv_nan = std::isnan(c.leader_vy[i]);
    if (ly_nan != lv_nan)
      fail_row(c, i, std::string("leader_y = ") + common::shortest(c.leader_y[i]) + " m and leader_vy = " +
                         common::shortest(c.leader_vy[i]) + " m/s: both must be NaN (no leader) or both finite");
    if (!ly_nan && (std::isinf(c.leader_y[i]) || std::isinf(c.leader_vy[i])))
      fail_row(c, i, "leader_y or leader_vy is infinite");
  }
}

void validate(const std::vector<FollowerCase>& cases) {
  if (cases.empty()) throw std::invalid_argument("IDM calibration: no follower cases");
  for (const FollowerCase& c : cases) validate(c);
}

std::vector<FollowerCase> split_into_windows(const FollowerCase& c, double window_s) {
  validate(c);
  if (!(window_s > 0) || !std::isfinite(window_s))
    fail(c, "window length " + common::shortest(window_s) + " s must be finite and > 0");
  std::vector<std::size_t> starts{0};
  for (std::size_t i = 1; i < c.size(); ++i)
    if (c.t[i] >= c.t[0] + static_cast<double>(starts.size()) * window_s - 1e-9) starts.push_back(i);
  if (starts.back() != c.size() - 1) starts.push_back(c.size() - 1);
  std::vector<FollowerCase> out;
  for (std::size_t k = 0; k + 1 < starts.size(); ++k) {
    const std::size_t a = starts[k], b = starts[k + 1];
    FollowerCase w;
    const auto slice = [&](const std::vector<double>& v) {
      return std::vector<double>(v.begin() + static_cast<std::ptrdiff_t>(a),
                                 v.begin() + static_cast<std::ptrdiff_t>(b) + 1);
    };
    w.name = c.name + "[" + common::shortest(c.t[a]) + ", " + common::shortest(c.t[b]) + "]";
    w.t = slice(c.t);
    w.y = slice(c.y);
    w.vy = slice(c.vy);
    w.leader_y = slice(c.leader_y);
    w.leader_vy = slice(c.leader_vy);
    w.length = c.length;
    w.leader_length = c.leader_length;
    out.push_back(std::move(w));
  }
  return out;
}

const char* idm_parameter_name(int j) {
  static constexpr const char* names[kIdmParameters] = {"v0", "T", "s0", "a", "b"};
  return names[j];
}

std::string idm_parameter_label(int j) {
  static constexpr const char* units[kIdmParameters] = {"m/s", "s", "m", "m/s^2", "m/s^2"};
  return std::string(idm_parameter_name(j)) + " [" + units[j] + "]";
}

Eigen::VectorXd IdmParameters::vector() const {
  Eigen::VectorXd p(kIdmParameters);
  p << v0, T, s0, a, b;
  return p;
}

IdmParameters IdmParameters::from_vector(const Eigen::VectorXd& p) {
  if (p.size() != kIdmParameters)
    throw std::invalid_argument("IDM parameters: " + std::to_string(p.size()) + " values, expected 5");
  return {p(0), p(1), p(2), p(3), p(4)};
}

double idm_equilibrium_gap(const IdmParameters& p, double v) {
  const double r = v / p.v0;
  const double den = 1 - r * r * r * r;
  if (den <= 0) return std::numeric_limits<double>::infinity();
  return (p.s0 + v * p.T) / std::sqrt(den);
}

const char* to_string(IdmObjective objective) {
  switch (objective) {
    case IdmObjective::position: return "position";
    case IdmObjective::gap: return "gap";
    case IdmObjective::log_gap: return "log_gap";
  }
  return "?";
}

int idm_case_residual_count(const FollowerCase& c, IdmObjective objective) {
  int m = 0;
  for (std::size_t i = 1; i < c.size(); ++i) m += (objective == IdmObjective::position || c.has_leader(i)) ? 1 : 0;
  return m;
}

int idm_residual_count(const std::vector<FollowerCase>& cases, IdmObjective objective) {
  int m = 0;
  for (const FollowerCase& c : cases) m += idm_case_residual_count(c, objective);
  return m;
}

IdmProblem idm_problem(const std::vector<FollowerCase>& cases, const IdmProblemOptions& o) {
  validate(cases);
  const Eigen::VectorXd lo = o.bounds.lower.vector(), hi = o.bounds.upper.vector();
  const Eigen::VectorXd start = o.start.vector();
  IdmProblem out;
  out.objective = o.objective;
  out.simulation = o.simulation;
  if (!(o.simulation.max_step > 0) || !(o.simulation.gap_floor > 0))
    throw std::invalid_argument("IDM simulation: max_step " + common::shortest(o.simulation.max_step) +
                                " s and gap_floor " + common::shortest(o.simulation.gap_floor) + " m must be > 0");
  for (int j = 0; j < kIdmParameters; ++j) {
    const std::string name = idm_parameter_label(j);
    const double min_lower = j == minimum_gap ? 0.0 : std::numeric_limits<double>::min();
    if (!(lo(j) >= min_lower) || !(hi(j) >= lo(j)) || !std::isfinite(hi(j)))
      throw std::invalid_argument("IDM bounds of " + name + ": [" + common::shortest(lo(j)) + ", " + common::shortest(hi(j)) +
                                  "] must be finite with " +
                                  (j == minimum_gap ? "0 <= lower" : "0 < lower") + " <= upper");
    if (!(start(j) >= lo(j) && start(j) <= hi(j)))
      throw std::invalid_argument("IDM start of " + name + " = " + common::shortest(start(j)) +
                                  " is outside its bounds [" + common::shortest(lo(j)) + ", " + common::shortest(hi(j)) + "]");
    if (o.free[static_cast<std::size_t>(j)]) out.free.push_back(j);
  }
  if (out.free.empty()) throw std::invalid_argument("IDM calibration: no free parameter");
  const int m = idm_residual_count(cases, o.objective);
  if (m < static_cast<int>(out.free.size()))
    throw std::invalid_argument("IDM calibration: " + std::to_string(m) + " residuals (objective " +
                                to_string(o.objective) + ") for " + std::to_string(out.free.size()) +
                                " free parameters");
  if (o.objective == IdmObjective::log_gap)
    for (const FollowerCase& c : cases)
      for (std::size_t i = 1; i < c.size(); ++i)
        if (c.has_leader(i) && !(c.observed_gap(i) > 0))
          fail_row(c, i, "observed gap " + common::shortest(c.observed_gap(i)) +
                             " m is not > 0; the log-gap objective needs positive gaps");
  Eigen::VectorXd lower = lo, upper = hi;
  for (int j = 0; j < kIdmParameters; ++j)
    if (!o.free[static_cast<std::size_t>(j)]) lower(j) = upper(j) = start(j);
  std::vector<std::string> names;
  for (int j = 0; j < kIdmParameters; ++j) names.emplace_back(idm_parameter_name(j));
  out.problem.add_parameters({IdmProblem::kBlock, start, lower, upper, {}, names});
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const int rows = idm_case_residual_count(cases[k], o.objective);
    if (rows == 0) continue;
    out.problem.add_residuals(solvers::autodiff_residuals(
        "case " + std::to_string(k) + ": " + cases[k].name, {{IdmProblem::kBlock, kIdmParameters}}, rows,
        CaseResiduals{std::make_shared<const FollowerCase>(cases[k]), o.objective, o.simulation}));
  }
  return out;
}

}  // namespace mast::problems
