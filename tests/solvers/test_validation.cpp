// Bad problems fail early with a message that names the block (and the index where it
// applies); solve() turns them, and methods that cannot take a problem, into InvalidProblem.
#include <gtest/gtest.h>

#include <string>

#include "mast/solvers/nlp/autodiff.hpp"
#include "mast/solvers/nlp/linear.hpp"
#include "mast/solvers/nlp/solver.hpp"

namespace {

using namespace mast::solvers;

struct Square {
  template <class T>
  void operator()(const std::vector<Vec<T>>& x, Vec<T>& g) const {
    g[0] = x[0][0] * x[0][0];
  }
};

struct Sum {
  template <class T>
  T operator()(const std::vector<Vec<T>>& x) const {
    return x[0].sum();
  }
};

// Hand-written block whose sparsity is whatever the test says.
class Declared final : public ConstraintBlock {
 public:
  Declared(std::vector<Nonzero> pattern)
      : ConstraintBlock("declared", {"x"}, Eigen::VectorXd::Zero(2), Eigen::VectorXd::Ones(2)),
        pattern_(std::move(pattern)) {}
  void evaluate(Blocks x, Eigen::Ref<Eigen::VectorXd> g) const override { g = x[0].head(2); }
  std::vector<Nonzero> sparsity(int) const override { return pattern_; }
  void jacobian(Blocks, int, Eigen::Ref<Eigen::VectorXd> v) const override { v.setOnes(); }

 private:
  std::vector<Nonzero> pattern_;
};

Problem base() {
  Problem p;
  p.add_variables(variables("x", Eigen::Vector2d(0.5, 0.5), 0.0, 1.0));
  p.add_cost(autodiff_cost("total", {{"x", 2}}, Sum{}));
  return p;
}

// Runs validate() and returns its message; fails the test if it does not throw.
std::string validation_error(const Problem& p) {
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "validate() did not throw";
  return {};
}

void expect_contains(const std::string& text, const std::string& part) {
  EXPECT_NE(text.find(part), std::string::npos) << "'" << text << "' lacks '" << part << "'";
}

TEST(Validation, AValidProblemPasses) { EXPECT_NO_THROW(base().validate()); }

TEST(Validation, EmptyProblem) {
  expect_contains(validation_error(Problem{}), "no variable blocks");
  Problem p;
  p.add_variables(variables("nothing", Eigen::VectorXd(0)));
  expect_contains(validation_error(p), "no variables: every variable block is empty");
}

TEST(Validation, LowerAboveUpperNamesBlockAndIndex) {
  Problem p;
  p.add_variables(
      {"speed", Eigen::Vector3d(0, 0, 5), Eigen::Vector3d(1, 1, 2), Eigen::Vector3d(0, 0, 1)});
  const std::string e = validation_error(p);
  expect_contains(e, "variable block 'speed'");
  expect_contains(e, "lower bound 5 > upper bound 2 at index 2");
}

TEST(Validation, InitialPointOutsideBoundsNamesBlockAndIndex) {
  Problem p;
  p.add_variables(variables("x", Eigen::Vector2d(0.5, 1.5), 0.0, 1.0));
  const std::string e = validation_error(p);
  expect_contains(e, "variable block 'x'");
  expect_contains(e, "initial value 1.5 at index 1 is outside [0, 1]");
}

TEST(Validation, SizeMismatchOfAVariableBlock) {
  Problem p;
  p.add_variables({"x", Eigen::Vector2d::Zero(), Eigen::Vector3d::Ones(), Eigen::Vector2d::Zero()});
  expect_contains(validation_error(p),
                  "variable block 'x': lower, upper and initial have 2, 3 and 2");
}

TEST(Validation, NanBound) {
  Problem p;
  p.add_variables(variables("x", Eigen::Vector2d::Zero(), std::nan(""), 1.0));
  expect_contains(validation_error(p), "variable block 'x': bound at index 0 is NaN");
}

TEST(Validation, UnknownTouchedBlockNamesBothBlocks) {
  Problem p = base();
  p.add_constraint(autodiff_constraint("ring", {{"y", 2}}, Eigen::VectorXd::Zero(1),
                                       Eigen::VectorXd::Ones(1), Square{}));
  expect_contains(validation_error(p),
                  "constraint block 'ring' touches unknown variable block 'y'");

  Problem q = base();
  q.add_cost(autodiff_cost("extra", {{"z", 2}}, Sum{}));
  expect_contains(validation_error(q), "cost term 'extra' touches unknown variable block 'z'");
}

TEST(Validation, DuplicateNames) {
  Problem p = base();
  p.add_variables(variables("x", Eigen::Vector2d::Zero()));
  expect_contains(validation_error(p),
                  "duplicate block name 'x' (variable block and variable block)");

  Problem q = base();
  q.add_constraint(autodiff_constraint("x", {{"x", 2}}, Eigen::VectorXd::Zero(1),
                                       Eigen::VectorXd::Ones(1), Square{}));
  expect_contains(validation_error(q),
                  "duplicate block name 'x' (variable block and constraint block)");
}

TEST(Validation, ConstraintBoundsAndDeclaredSizes) {
  Problem p = base();
  p.add_constraint(autodiff_constraint("ring", {{"x", 2}}, Eigen::VectorXd::Ones(1),
                                       Eigen::VectorXd::Zero(1), Square{}));
  expect_contains(validation_error(p),
                  "constraint block 'ring': lower bound 1 > upper bound 0 at index 0");

  Problem inf_eq = base();
  inf_eq.add_constraint(autodiff_constraint("ring", {{"x", 2}}, Eigen::VectorXd::Constant(1, kInf),
                                            Eigen::VectorXd::Constant(1, kInf), Square{}));
  expect_contains(validation_error(inf_eq), "constraint block 'ring': lower == upper == inf");

  Problem q = base();
  q.add_constraint(autodiff_constraint("ring", {{"x", 3}}, Eigen::VectorXd::Zero(1),
                                       Eigen::VectorXd::Ones(1), Square{}));
  expect_contains(validation_error(q),
                  "constraint block 'ring' expects variable block 'x' to have 3 entries; it has 2");

  Problem r = base();
  r.add_constraint(std::make_shared<LinearConstraint>("lin", "x", Eigen::SparseMatrix<double>(1, 2),
                                                      Eigen::VectorXd::Zero(1),
                                                      Eigen::VectorXd::Zero(2)));
  expect_contains(validation_error(r), "constraint block 'lin': lower has 1 rows, upper 2");
}

TEST(Validation, SparsityOutOfRangeOrDuplicated) {
  Problem p = base();
  p.add_constraint(std::make_shared<Declared>(std::vector<Nonzero>{{0, 0}, {1, 2}}));
  expect_contains(validation_error(p),
                  "constraint block 'declared': sparsity entry (1, 2) for variable block 'x' is "
                  "outside its 2 x 2 Jacobian block");

  Problem q = base();
  q.add_constraint(std::make_shared<Declared>(std::vector<Nonzero>{{0, 0}, {1, 1}, {0, 0}}));
  expect_contains(validation_error(q),
                  "sparsity entry (0, 0) for variable block 'x' is listed twice");
}

TEST(Validation, NullBlockAndWrongPatternCount) {
  Problem p = base();
  p.add_constraint(nullptr);
  expect_contains(validation_error(p), "constraint block #0 is null");
  EXPECT_THROW(autodiff_constraint("ring", {{"x", 2}}, Eigen::VectorXd::Zero(1),
                                   Eigen::VectorXd::Ones(1), Square{}, {{}, {}}),
               std::invalid_argument);
}

TEST(Validation, FlattenedQueriesThrowLikeValidate) {
  Problem p;
  p.add_variables(variables("x", Eigen::Vector2d(0.5, 1.5), 0.0, 1.0));
  EXPECT_THROW(p.num_variables(), std::invalid_argument);
  EXPECT_THROW(p.cost(Eigen::Vector2d::Zero()), std::invalid_argument);
}

TEST(Validation, SolveReportsInvalidProblemWithTheMessage) {
  Problem p = base();
  p.add_constraint(autodiff_constraint("ring", {{"y", 2}}, Eigen::VectorXd::Zero(1),
                                       Eigen::VectorXd::Ones(1), Square{}));
  for (const std::string& name : solver_names()) {
    const Result r = make_solver(name)->solve(p);
    EXPECT_EQ(r.status, Status::invalid_problem) << name;
    EXPECT_FALSE(r.success());
    expect_contains(r.message, "constraint block 'ring' touches unknown variable block 'y'");
    EXPECT_EQ(r.solver, name);
  }
}

TEST(Capabilities, GlobalMethodsNeedFiniteBounds) {
  Problem p;
  p.add_variables(
      {"x", Eigen::Vector2d(-1, -kInf), Eigen::Vector2d(1, 1), Eigen::Vector2d::Zero()});
  p.add_cost(autodiff_cost("total", {{"x", 2}}, Sum{}));
  for (const char* name : {"nlopt-isres", "nlopt-direct", "nlopt-crs2"}) {
    const Result r = make_solver(name)->solve(p);
    EXPECT_EQ(r.status, Status::invalid_problem);
    expect_contains(r.message, std::string(name) + " needs finite bounds");
    expect_contains(r.message, "variable block 'x' entry 1 has [-inf, 1]");
  }
  EXPECT_EQ(make_solver("ipopt")->incompatibility(p), "");
}

TEST(Capabilities, EqualitiesAndConstraintsRejectedByMethodsThatCannotTakeThem) {
  Problem p = base();
  p.add_constraint(autodiff_constraint("pin", {{"x", 2}}, Eigen::VectorXd::Constant(1, 0.25),
                                       Eigen::VectorXd::Constant(1, 0.25), Square{}));
  for (const char* name : {"nlopt-mma", "nlopt-ccsaq"}) {
    const Result r = make_solver(name)->solve(p);
    EXPECT_EQ(r.status, Status::invalid_problem);
    expect_contains(r.message, std::string(name) + " cannot take equality constraints");
    expect_contains(r.message, "constraint block 'pin' row 0");
  }
  Problem q = base();
  q.add_constraint(autodiff_constraint("cap", {{"x", 2}}, Eigen::VectorXd::Constant(1, -kInf),
                                       Eigen::VectorXd::Constant(1, 0.5), Square{}));
  const Result r = make_solver("nlopt-bobyqa")->solve(q);
  EXPECT_EQ(r.status, Status::invalid_problem);
  expect_contains(r.message,
                  "nlopt-bobyqa takes variable bounds only; constraint block 'cap' row 0");
  // A row bounded on neither side constrains nothing and is accepted by bound-only methods.
  Problem free_row = base();
  free_row.add_constraint(autodiff_constraint("monitor", {{"x", 2}},
                                              Eigen::VectorXd::Constant(1, -kInf),
                                              Eigen::VectorXd::Constant(1, kInf), Square{}));
  EXPECT_EQ(make_solver("nlopt-bobyqa")->incompatibility(free_row), "");
}

TEST(Factory, KnowsItsNamesAndListsThemForAnUnknownOne) {
  const std::vector<std::string> names = solver_names();
  for (const char* expected : {"ipopt", "nlopt-slsqp", "nlopt-mma", "nlopt-ccsaq", "nlopt-cobyla",
                               "nlopt-bobyqa", "nlopt-isres", "nlopt-direct", "nlopt-crs2"})
    EXPECT_NE(std::find(names.begin(), names.end(), expected), names.end()) << expected;
  for (const std::string& n : names) EXPECT_EQ(make_solver(n)->name(), n);
  try {
    make_solver("snopt");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    expect_contains(e.what(), "unknown solver 'snopt'");
    expect_contains(e.what(), "ipopt, nlopt-slsqp");
  }
}

}  // namespace
