#include "mast/solvers/nlp/solver.hpp"

#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <sstream>
#include <utility>
#include "mast/common/text.hpp"

namespace mast::solvers {

namespace {

void append(std::string& text, const std::string& more) {
  text += text.empty() ? more : "; " + more;
}

// Checked here, for every back-end, so that no back-end sees (or prints about) a bad value.
std::string invalid_option(const SolverOptions& o) {
  auto bad = [](const char* name, double value, const char* rule) {
    return std::string("SolverOptions.") + name + " = " + common::shortest(value) + " " + rule;
  };
  if (!(o.tolerance > 0.0)) return bad("tolerance", o.tolerance, "must be > 0");
  if (!(o.constraint_tolerance > 0.0))
    return bad("constraint_tolerance", o.constraint_tolerance, "must be > 0");
  if (o.max_iterations < 0) return bad("max_iterations", o.max_iterations, "must be >= 0");
  if (o.max_evaluations < 1) return bad("max_evaluations", o.max_evaluations, "must be >= 1");
  if (!(o.max_time_s > 0.0)) return bad("max_time_s", o.max_time_s, "must be > 0");
  if (o.print_level < 0 || o.print_level > 12)
    return bad("print_level", o.print_level, "must be in [0, 12]");
  return {};
}

}  // namespace

Solver::Solver(std::string name, Capabilities capabilities, SolverOptions options)
    : name_(std::move(name)), capabilities_(capabilities), options_(options) {}

std::string Solver::incompatibility(const Problem& problem) const {
  if (capabilities_.needs_finite_bounds) {
    for (const VariableBlock& v : problem.variable_blocks()) {
      for (Eigen::Index i = 0; i < v.lower.size(); ++i) {
        if (!std::isfinite(v.lower[i]) || !std::isfinite(v.upper[i]))
          return name_ + " needs finite bounds on every variable; variable block '" + v.name +
                 "' entry " + std::to_string(i) + " has [" + common::shortest(v.lower[i]) + ", " +
                 common::shortest(v.upper[i]) + "]";
      }
    }
  }
  for (const auto& c : problem.constraint_blocks()) {
    for (int r = 0; r < c->rows(); ++r) {
      const double lo = c->lower()[r], hi = c->upper()[r];
      const bool equality = lo == hi;
      const bool bounded =
          std::isfinite(lo) || std::isfinite(hi);  // [-inf, inf] constrains nothing
      if (equality && !capabilities_.equality_constraints)
        return name_ + " cannot take equality constraints; constraint block '" + c->name() +
               "' row " + std::to_string(r) + " has lower == upper == " + common::shortest(lo) +
               (capabilities_.inequality_constraints ? "" : " (it takes variable bounds only)");
      if (!equality && bounded && !capabilities_.inequality_constraints)
        return name_ + " takes variable bounds only; constraint block '" + c->name() + "' row " +
               std::to_string(r) + " is an inequality [" + common::shortest(lo) + ", " + common::shortest(hi) + "]";
    }
  }
  return {};
}

Result Solver::solve(const Problem& problem) const {
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  Result result;
  result.solver = name_;
  result.f = std::numeric_limits<double>::quiet_NaN();
  result.max_violation = kInf;

  if (std::string why = invalid_option(options_); !why.empty()) {
    result.status = Status::invalid_problem;
    result.message = std::move(why);
    result.wall_time_s = elapsed();
    return result;
  }
  try {
    problem.validate();
  } catch (const std::exception& e) {
    result.status = Status::invalid_problem;
    result.message = e.what();
    result.wall_time_s = elapsed();
    return result;
  }
  if (std::string why = incompatibility(problem); !why.empty()) {
    result.status = Status::invalid_problem;
    result.message = std::move(why);
    result.wall_time_s = elapsed();
    return result;
  }

  try {
    Result r = do_solve(problem);
    r.solver = name_;
    r.f = result.f;
    r.max_violation = result.max_violation;
    result = std::move(r);
  } catch (const std::exception& e) {
    result.status = Status::failed;
    append(result.message, std::string("back-end threw: ") + e.what());
  }

  if (result.x.size() == problem.num_variables()) {
    try {
      result.f = problem.cost(result.x);
      const Violation v = problem.max_violation(result.x);
      result.max_violation = v.value;
      result.worst_constraint = v.where;
    } catch (const std::exception& e) {
      result.status = Status::failed;
      append(result.message, std::string("evaluating the final point threw: ") + e.what());
    }
  }
  if (result.success() && !std::isfinite(result.f)) {
    append(result.message, name_ + " stopped with status '" +
                               std::string(to_string(result.status)) +
                               "' but the objective at its final point is " + common::shortest(result.f));
    result.status = Status::numerical_error;
  }
  if (result.success() && !(result.max_violation <= options_.constraint_tolerance)) {
    append(result.message,
           name_ + " stopped with status '" + std::string(to_string(result.status)) + "' but " +
               result.worst_constraint + " is violated by " + common::shortest(result.max_violation) +
               " > constraint tolerance " + common::shortest(options_.constraint_tolerance));
    result.status = Status::infeasible;
  }
  result.wall_time_s = elapsed();
  return result;
}

}  // namespace mast::solvers
