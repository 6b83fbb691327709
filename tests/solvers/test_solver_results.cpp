// What solve() reports: non-success for infeasible problems, filled counters, the interface's own
// feasibility check overriding a back-end's "success", exceptions in callbacks reported as Failed,
// budgets, and seeded determinism of stochastic methods.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "mast/problems/reference/reference_problem.hpp"
#include "mast/solvers/nlp/autodiff.hpp"
#include "mast/solvers/nlp/linear.hpp"
#include "mast/solvers/nlp/solver.hpp"

namespace {

using namespace mast::solvers;
using mast::problems::reference::Bounds;

struct Sum {
  template <class T>
  void operator()(const std::vector<Vec<T>>& x, Vec<T>& g) const {
    g[0] = x[0].sum();
  }
};

struct Distance {
  template <class T>
  T operator()(const std::vector<Vec<T>>& x) const {
    return (x[0].array() - 2.0).square().sum();
  }
};

// x in [0, 1]^2 but x0 + x1 >= 3: no feasible point.
Problem infeasible_problem() {
  Problem p;
  p.add_variables(variables("x", Eigen::Vector2d(0.2, 0.2), 0.0, 1.0));
  p.add_cost(autodiff_cost("distance", {{"x", 2}}, Distance{}));
  p.add_constraint(autodiff_constraint("reach", {{"x", 2}}, Eigen::VectorXd::Constant(1, 3.0),
                                       Eigen::VectorXd::Constant(1, kInf), Sum{}));
  return p;
}

TEST(SolverResults, InfeasibleProblemIsNeverASuccess) {
  const Problem p = infeasible_problem();
  for (const char* name :
       {"ipopt", "nlopt-slsqp", "nlopt-mma", "nlopt-ccsaq", "nlopt-cobyla", "nlopt-isres"}) {
    SolverOptions o;
    o.max_evaluations = 20000;
    const Result r = make_solver(name, o)->solve(p);
    SCOPED_TRACE(std::string(name) + ": " + std::string(to_string(r.status)) + " " +
                 r.solver_message + " " + r.message);
    EXPECT_FALSE(r.success());
    ASSERT_EQ(r.x.size(), 2);
    EXPECT_GT(r.max_violation, 0.9);  // at best x = (1, 1): short by 1
    EXPECT_EQ(r.worst_constraint, "reach[0]");
  }
  EXPECT_EQ(make_solver("ipopt")->solve(p).status, Status::infeasible);
}

TEST(SolverResults, CountersAndMessagesAreFilled) {
  const auto r = mast::problems::reference::hs071();
  for (const char* name : {"ipopt", "nlopt-slsqp"}) {
    const Result res = make_solver(name)->solve(r.problem);
    SCOPED_TRACE(name);
    EXPECT_EQ(res.status, Status::solved);
    EXPECT_EQ(res.solver, name);
    EXPECT_GT(res.iterations, 0);
    EXPECT_GT(res.evaluations, 0);
    EXPECT_FALSE(res.solver_message.empty());
    EXPECT_GE(res.wall_time_s, 0.0);
    EXPECT_TRUE(std::isfinite(res.f));
  }
  EXPECT_EQ(make_solver("ipopt")->solve(r.problem).solver_code, 0);  // Solve_Succeeded
}

// A back-end that claims success at an infeasible point: solve() must not pass it on.
class ClaimsSuccess final : public Solver {
 public:
  ClaimsSuccess() : Solver("claims-success", Capabilities{}, SolverOptions{}) {}

 private:
  Result do_solve(const Problem& p) const override {
    Result r;
    r.status = Status::solved;
    r.solver_message = "converged (trust me)";
    r.x = p.initial_point();
    return r;
  }
};

TEST(SolverResults, FeasibilityIsMeasuredNotTrusted) {
  const Result r = ClaimsSuccess().solve(infeasible_problem());
  EXPECT_EQ(r.status, Status::infeasible);
  EXPECT_EQ(r.worst_constraint, "reach[0]");
  EXPECT_NEAR(r.max_violation, 2.6, 1e-12);
  EXPECT_NEAR(r.f, 2 * 1.8 * 1.8, 1e-12);  // re-evaluated by the interface
  EXPECT_NE(r.message.find("reach[0] is violated by 2.6 > constraint tolerance"), std::string::npos)
      << r.message;
  EXPECT_EQ(r.solver_message, "converged (trust me)");
}

TEST(SolverResults, GlobalMethodEndingInfeasibleIsReportedAsInfeasible) {
  // ISRES holds hs040's three equalities only loosely; its budget end is not a success here.
  const auto r = mast::problems::reference::hs040(Bounds::search_box);
  SolverOptions o;
  o.max_evaluations = 20000;
  const Result res = make_solver("nlopt-isres", o)->solve(r.problem);
  EXPECT_EQ(res.status, Status::infeasible) << res.message;
  EXPECT_EQ(res.solver_code, 5);  // NLOPT_MAXEVAL_REACHED
  EXPECT_NE(res.worst_constraint.find("hs040_equalities["), std::string::npos);
}

// f = (x - 2)^2 on x >= 0, but the cost refuses x > 1, as a model leaving its valid range would.
class RefusesLargeX final : public CostTerm {
 public:
  RefusesLargeX() : CostTerm("refuses", {"x"}) {}
  double evaluate(Blocks b) const override {
    if (b[0][0] > 1.0) throw std::domain_error("model evaluated outside its range");
    return (b[0][0] - 2.0) * (b[0][0] - 2.0);
  }
  void gradient(Blocks b, int, Eigen::Ref<Eigen::VectorXd> g) const override {
    if (b[0][0] > 1.0) throw std::domain_error("model evaluated outside its range");
    g[0] = 2.0 * (b[0][0] - 2.0);
  }
};

TEST(SolverResults, ExceptionsInCallbacksBecomeFailedWithTheMessage) {
  Problem p;
  p.add_variables(variables("x", Eigen::VectorXd::Constant(1, 0.0), 0.0, 10.0));
  p.add_cost(std::make_shared<RefusesLargeX>());
  for (const char* name : {"ipopt", "nlopt-slsqp", "nlopt-mma", "nlopt-cobyla", "nlopt-bobyqa",
                           "nlopt-isres", "nlopt-direct", "nlopt-crs2"}) {
    const Result r = make_solver(name)->solve(p);
    SCOPED_TRACE(std::string(name) + ": " + r.solver_message);
    EXPECT_EQ(r.status, Status::failed);
    EXPECT_NE(r.message.find("model evaluated outside its range"), std::string::npos) << r.message;
  }
}

class ThrowingJacobian final : public ConstraintBlock {
 public:
  ThrowingJacobian()
      : ConstraintBlock("brittle", {"x"}, Eigen::VectorXd::Zero(1), Eigen::VectorXd::Ones(1)) {}
  void evaluate(Blocks b, Eigen::Ref<Eigen::VectorXd> g) const override { g[0] = b[0][0]; }
  std::vector<Nonzero> sparsity(int) const override { return {{0, 0}}; }
  void jacobian(Blocks, int, Eigen::Ref<Eigen::VectorXd>) const override {
    throw std::runtime_error("jacobian not available");
  }
};

TEST(SolverResults, ExceptionInTheFirstJacobianIsReported) {
  Problem p;
  p.add_variables(variables("x", Eigen::VectorXd::Constant(1, 0.5), 0.0, 10.0));
  p.add_cost(std::make_shared<LinearCost>("slope", "x", Eigen::VectorXd::Ones(1)));
  p.add_constraint(std::make_shared<ThrowingJacobian>());
  for (const char* name : {"ipopt", "nlopt-slsqp", "nlopt-ccsaq"}) {
    const Result r = make_solver(name)->solve(p);
    EXPECT_EQ(r.status, Status::failed) << name;
    EXPECT_NE(r.message.find("jacobian not available"), std::string::npos)
        << name << ": " << r.message;
  }
}

TEST(SolverResults, BudgetsStopTheSolve) {
  const auto r = mast::problems::reference::rosenbrock();
  SolverOptions few_evaluations;
  few_evaluations.max_evaluations = 5;
  for (const char* name : {"ipopt", "nlopt-slsqp", "nlopt-cobyla"}) {
    const Result res = make_solver(name, few_evaluations)->solve(r.problem);
    EXPECT_EQ(res.status, Status::max_evaluations) << name << ": " << res.message;
    EXPECT_GE(res.evaluations, 5) << name;
    EXPECT_FALSE(res.success());
  }
  SolverOptions few_iterations;
  few_iterations.max_iterations = 3;
  const Result res = make_solver("ipopt", few_iterations)->solve(r.problem);
  EXPECT_EQ(res.status, Status::max_iterations);
  EXPECT_EQ(res.iterations, 3);

  SolverOptions no_time;
  no_time.max_time_s = 1e-9;
  for (const char* name : {"ipopt", "nlopt-slsqp"})
    EXPECT_EQ(make_solver(name, no_time)->solve(r.problem).status, Status::max_time) << name;
}

TEST(SolverResults, InvalidOptionsAreReportedNotThrown) {
  SolverOptions bad;
  bad.tolerance = -1.0;
  for (const std::string& name : solver_names()) {
    const Result r = make_solver(name, bad)->solve(mast::problems::reference::hs071().problem);
    EXPECT_EQ(r.status, Status::invalid_problem) << name;
    EXPECT_EQ(r.message, "SolverOptions.tolerance = -1 must be > 0") << name;
  }
  SolverOptions no_evaluations;
  no_evaluations.max_evaluations = 0;
  EXPECT_EQ(make_solver("nlopt-cobyla", no_evaluations)
                ->solve(mast::problems::reference::hs071().problem)
                .status,
            Status::invalid_problem);
}

TEST(SolverResults, SeededStochasticMethodsAreReproducible) {
  const auto r = mast::problems::reference::hs035(Bounds::search_box);
  SolverOptions o;
  o.max_evaluations = 5000;
  o.seed = 7;
  for (const char* name : {"nlopt-isres", "nlopt-crs2"}) {
    const auto& problem =
        std::string(name) == "nlopt-crs2" ? mast::problems::reference::hs038().problem : r.problem;
    const Result a = make_solver(name, o)->solve(problem);
    const Result b = make_solver(name, o)->solve(problem);
    EXPECT_EQ(a.x, b.x) << name;
    EXPECT_EQ(a.evaluations, b.evaluations) << name;
    SolverOptions other = o;
    other.seed = 8;
    EXPECT_NE(make_solver(name, other)->solve(problem).x, a.x) << name << ": seed ignored?";
  }
}

// hs076 with its constraints written as one LinearConstraint (sparsity from A's pattern) must
// give the same optimum as the autodiff formulation in the reference library.
struct Hs076Cost {
  template <class T>
  T operator()(const std::vector<Vec<T>>& b) const {
    const auto& x = b[0];
    return x[0] * x[0] + 0.5 * x[1] * x[1] + x[2] * x[2] + 0.5 * x[3] * x[3] - x[0] * x[2] +
           x[2] * x[3] - x[0] - 3.0 * x[1] + x[2] - x[3];
  }
};

TEST(SolverResults, LinearConstraintFormulationReachesTheSameOptimum) {
  Eigen::SparseMatrix<double> a(3, 4);
  const double rows[3][4] = {{1, 2, 1, 1}, {3, 1, 2, -1}, {0, 1, 4, 0}};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 4; ++j)
      if (rows[i][j] != 0.0) a.insert(i, j) = rows[i][j];
  Problem p;
  p.add_variables(variables("x", Eigen::Vector4d::Constant(0.5), 0.0, kInf));
  p.add_cost(autodiff_cost("objective", {{"x", 4}}, Hs076Cost{}));
  p.add_constraint(std::make_shared<LinearConstraint>(
      "linear", "x", a, Eigen::Vector3d(-kInf, -kInf, 1.5), Eigen::Vector3d(5.0, 4.0, kInf)));
  EXPECT_EQ(p.jacobian_structure().size(), 10u);  // the two zeros of row 2 are not structural
  for (const char* name : {"ipopt", "nlopt-slsqp", "nlopt-mma"}) {
    const Result r = make_solver(name)->solve(p);
    EXPECT_EQ(r.status, Status::solved) << name;
    EXPECT_NEAR(r.f, -103.0 / 22.0, 1e-6 * 103.0 / 22.0) << name;
  }
}

TEST(SolverResults, EveryStatusHasAName) {
  for (int s = 0; s <= static_cast<int>(Status::failed); ++s)
    EXPECT_NE(to_string(static_cast<Status>(s)), "unknown");
}

}  // namespace
