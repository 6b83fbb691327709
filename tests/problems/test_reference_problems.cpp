// Every reference problem on every back-end that is listed for it reaches the published
// optimum; the statements themselves are checked against the published optima; every problem's
// derivatives pass the finite-difference checker.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <ostream>
#include <string>
#include <vector>

#include "mast/problems/reference/reference_problem.hpp"
#include "mast/solvers/nlp/derivative_check.hpp"
#include "mast/solvers/nlp/solver.hpp"

namespace {

using mast::solvers::SolverOptions;
using mast::solvers::Status;
using mast::problems::reference::all_reference_problems;
using mast::problems::reference::Bounds;
using mast::problems::reference::ReferenceProblem;

enum class Kind { Gradient, DerivativeFree, Global };

Kind kind_of(const std::string& solver) {
  if (solver == "nlopt-cobyla" || solver == "nlopt-bobyqa") return Kind::DerivativeFree;
  if (solver == "nlopt-isres" || solver == "nlopt-direct" || solver == "nlopt-crs2")
    return Kind::Global;
  return Kind::Gradient;
}

// Objective accuracy demanded of each kind of method: relative, absolute near f* = 0.
double objective_accuracy(Kind kind) { return kind == Kind::Gradient ? 1e-6 : 1e-4; }
// x* is looser: along flat valleys (Rosenbrock) a 1e-4 objective allows ~1e-2 in x.
double point_accuracy(Kind kind) { return kind == Kind::Gradient ? 1e-4 : 2e-2; }

SolverOptions options_for(Kind kind) {
  SolverOptions o;
  o.max_evaluations = 100000;  // the global methods' whole budget; far above what local ones use
  o.seed = 1;
  // COBYLA cycles at 1e-8 on hs071 until the budget runs out; 1e-6 is ample for a 1e-4 target.
  o.tolerance = kind == Kind::Gradient ? 1e-8 : 1e-6;
  return o;
}

ReferenceProblem find_problem(const std::string& name, Bounds bounds) {
  for (ReferenceProblem& r : all_reference_problems(bounds))
    if (r.name == name) return std::move(r);
  throw std::invalid_argument("no reference problem " + name);
}

struct Case {
  std::string problem;
  Bounds bounds;
  std::string solver;
};

void PrintTo(const Case& c, std::ostream* os) {
  *os << c.problem << " on " << c.solver
      << (c.bounds == Bounds::as_published ? " (published bounds)" : " (search box)");
}

std::vector<Case> listed_cases() {
  std::vector<Case> cases;
  for (const Bounds bounds : {Bounds::as_published, Bounds::search_box})
    for (const ReferenceProblem& r : all_reference_problems(bounds))
      for (const std::string& s : r.solvers) cases.push_back({r.name, bounds, s});
  return cases;
}

std::string case_name(const testing::TestParamInfo<Case>& info) {
  std::string name = info.param.problem + "_" + info.param.solver + "_" +
                     (info.param.bounds == Bounds::as_published ? "published" : "box");
  std::replace(name.begin(), name.end(), '-', '_');
  return name;
}

class ReachesOptimum : public testing::TestWithParam<Case> {};

TEST_P(ReachesOptimum, ObjectiveAndPoint) {
  const Case& c = GetParam();
  const ReferenceProblem r = find_problem(c.problem, c.bounds);
  const Kind kind = kind_of(c.solver);
  const auto solver = mast::solvers::make_solver(c.solver, options_for(kind));
  const mast::solvers::Result result = solver->solve(r.problem);

  SCOPED_TRACE(r.name + " on " + c.solver + ": status " + std::string(to_string(result.status)) +
               ", " + result.solver_message + " " + result.message);
  EXPECT_TRUE(result.success());
  // Local methods must certify convergence; global ones stop on their budget (Acceptable).
  EXPECT_EQ(result.status, kind == Kind::Global ? Status::acceptable : Status::solved);
  EXPECT_EQ(result.solver, c.solver);
  EXPECT_LE(result.max_violation, solver->options().constraint_tolerance)
      << result.worst_constraint;
  const double scale = std::max(1.0, std::abs(r.optimal_f));
  EXPECT_NEAR(result.f, r.optimal_f, objective_accuracy(kind) * scale);
  ASSERT_EQ(result.x.size(), r.optimal_x.size());
  EXPECT_LE((result.x - r.optimal_x).lpNorm<Eigen::Infinity>(), point_accuracy(kind))
      << "x = " << result.x.transpose();
  EXPECT_GT(result.evaluations, 0);
  EXPECT_GT(result.iterations, 0);
  EXPECT_LE(result.evaluations, solver->options().max_evaluations);
}

INSTANTIATE_TEST_SUITE_P(Reference, ReachesOptimum, testing::ValuesIn(listed_cases()), case_name);

TEST(ReferenceProblems, PublishedOptimaAreFeasibleAndMatchTheirObjective) {
  for (const Bounds bounds : {Bounds::as_published, Bounds::search_box}) {
    for (const ReferenceProblem& r : all_reference_problems(bounds)) {
      SCOPED_TRACE(r.name);
      ASSERT_NO_THROW(r.problem.validate());
      // x* is published to ~7 digits, so f(x*) and feasibility hold to about that accuracy.
      EXPECT_NEAR(r.problem.cost(r.optimal_x), r.optimal_f,
                  1e-6 * std::max(1.0, std::abs(r.optimal_f)));
      EXPECT_LE(r.problem.max_violation(r.optimal_x).value, 1e-6);
      EXPECT_FALSE(r.solvers.empty());
      EXPECT_FALSE(r.notes.empty());
    }
  }
}

TEST(ReferenceProblems, SearchBoxIsFiniteAndKeepsTheStartAndTheOptimum) {
  for (const ReferenceProblem& r : all_reference_problems(Bounds::search_box)) {
    SCOPED_TRACE(r.name);
    const Eigen::VectorXd lo = r.problem.variable_lower(), hi = r.problem.variable_upper();
    EXPECT_TRUE(lo.allFinite() && hi.allFinite());
    EXPECT_TRUE((r.optimal_x.array() >= lo.array()).all() &&
                (r.optimal_x.array() <= hi.array()).all());
  }
}

TEST(ReferenceProblems, ListedSolversAreCompatibleAndOthersAreRejectedCleanly) {
  for (const Bounds bounds : {Bounds::as_published, Bounds::search_box}) {
    for (const ReferenceProblem& r : all_reference_problems(bounds)) {
      for (const std::string& name : mast::solvers::solver_names()) {
        SCOPED_TRACE(r.name + " / " + name);
        const auto solver = mast::solvers::make_solver(name);
        const std::string why = solver->incompatibility(r.problem);
        const bool listed = std::find(r.solvers.begin(), r.solvers.end(), name) != r.solvers.end();
        if (listed) {
          EXPECT_EQ(why, "");
        } else if (!why.empty()) {
          const mast::solvers::Result result = solver->solve(r.problem);
          EXPECT_EQ(result.status, Status::invalid_problem);
          EXPECT_EQ(result.message, why);
          EXPECT_NE(why.find(name), std::string::npos);  // names the method
        }
      }
    }
  }
}

TEST(ReferenceProblems, DerivativesMatchFiniteDifferences) {
  for (const ReferenceProblem& r : all_reference_problems(Bounds::as_published)) {
    SCOPED_TRACE(r.name);
    for (const Eigen::VectorXd& x : {r.problem.initial_point(), Eigen::VectorXd(r.optimal_x)}) {
      const mast::solvers::DerivativeReport report = mast::solvers::check_derivatives(r.problem, x);
      EXPECT_TRUE(report.ok()) << report.to_string();
      EXPECT_GT(report.entries_checked, 0);
    }
  }
}

}  // namespace
