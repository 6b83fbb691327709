// A problem assembled from several blocks flattens to the expected layout, and a constraint that
// touches blocks in a different order than they were added sees the right values.
#include <gtest/gtest.h>

#include "mast/solvers/nlp/autodiff.hpp"
#include "mast/solvers/nlp/linear.hpp"
#include "mast/solvers/nlp/problem.hpp"

namespace {

using namespace mast::solvers;

// g = [a0 * b1, b0 + 2 a1]: touches b before a.
struct Coupling {
  template <class T>
  void operator()(const std::vector<Vec<T>>& x, Vec<T>& g) const {
    const auto& b = x[0];
    const auto& a = x[1];
    g[0] = a[0] * b[1];
    g[1] = b[0] + 2.0 * a[1];
  }
};

struct SumOfSquares {
  template <class T>
  T operator()(const std::vector<Vec<T>>& x) const {
    return x[0].squaredNorm() + 3.0 * x[1].squaredNorm();
  }
};

Problem two_block_problem() {
  Problem p;
  p.add_variables(variables("a", Eigen::Vector2d(1.0, 2.0), -5.0, 5.0));
  p.add_variables(variables("b", Eigen::Vector3d(3.0, 4.0, 5.0), 0.0, 10.0));
  // Row 0 depends on b1 and a0, row 1 on b0 and a1; declared per block.
  p.add_constraint(autodiff_constraint("coupling", {{"b", 3}, {"a", 2}}, Eigen::Vector2d(0.0, 1.0),
                                       Eigen::Vector2d(kInf, 1.0), Coupling{},
                                       {{{0, 1}, {1, 0}}, {{0, 0}, {1, 1}}}));
  p.add_cost(autodiff_cost("energy", {{"a", 2}, {"b", 3}}, SumOfSquares{}));
  return p;
}

TEST(ProblemAssembly, FlattensBlocksInTheOrderTheyWereAdded) {
  const Problem p = two_block_problem();
  EXPECT_EQ(p.num_variables(), 5);
  EXPECT_EQ(p.num_constraints(), 2);
  EXPECT_EQ(p.variable_offset("a"), 0);
  EXPECT_EQ(p.variable_offset("b"), 2);
  EXPECT_EQ(p.constraint_offset("coupling"), 0);
  Eigen::VectorXd x0(5);
  x0 << 1, 2, 3, 4, 5;
  EXPECT_EQ(p.initial_point(), x0);
  EXPECT_EQ(p.variable_lower()[0], -5.0);
  EXPECT_EQ(p.variable_upper()[4], 10.0);
  EXPECT_EQ(p.constraint_lower(), Eigen::Vector2d(0.0, 1.0));
  EXPECT_EQ(p.constraint_upper()[0], kInf);
  EXPECT_EQ(p.block_value("b", x0), Eigen::Vector3d(3, 4, 5));
  EXPECT_EQ(p.describe_variable(0), "a[0]");
  EXPECT_EQ(p.describe_variable(4), "b[2]");
  EXPECT_EQ(p.describe_constraint(1), "coupling[1]");
  EXPECT_THROW(p.describe_variable(5), std::out_of_range);
  EXPECT_THROW(p.block_value("c", x0), std::invalid_argument);
}

TEST(ProblemAssembly, GlobalJacobianStructureComesFromTheDeclaredBlocks) {
  const Problem p = two_block_problem();
  // Block b (offset 2) first, then block a (offset 0), each in declared order.
  const std::vector<Nonzero> expected{{0, 3}, {1, 2}, {0, 0}, {1, 1}};
  EXPECT_EQ(p.jacobian_structure(), expected);
}

TEST(ProblemAssembly, EvaluatesValuesJacobianAndGradientThroughTheBlocks) {
  const Problem p = two_block_problem();
  const Eigen::VectorXd x = p.initial_point();  // a = (1, 2), b = (3, 4, 5)
  Eigen::VectorXd g(2);
  p.constraints(x, g);
  EXPECT_DOUBLE_EQ(g[0], 1.0 * 4.0);
  EXPECT_DOUBLE_EQ(g[1], 3.0 + 2.0 * 2.0);

  Eigen::VectorXd values(4);
  p.jacobian_values(x, values);
  // d g0/d b1 = a0, d g1/d b0 = 1, d g0/d a0 = b1, d g1/d a1 = 2.
  EXPECT_EQ(values, Eigen::Vector4d(1.0, 1.0, 4.0, 2.0));

  EXPECT_DOUBLE_EQ(p.cost(x), 1 + 4 + 3 * (9 + 16 + 25));
  Eigen::VectorXd grad(5);
  p.cost_gradient(x, grad);
  Eigen::VectorXd expected(5);
  expected << 2, 4, 18, 24, 30;
  EXPECT_EQ(grad, expected);
}

TEST(ProblemAssembly, MaxViolationNamesTheWorstBlockRow) {
  const Problem p = two_block_problem();
  Eigen::VectorXd x = p.initial_point();
  // g1 = b0 + 2 a1 = 3 + 4 = 7 against the equality 1: violation 6.
  Violation v = p.max_violation(x);
  EXPECT_DOUBLE_EQ(v.value, 6.0);
  EXPECT_EQ(v.where, "coupling[1]");
  x[4] = 30.0;  // b2 above its upper bound 10 by 20
  v = p.max_violation(x);
  EXPECT_DOUBLE_EQ(v.value, 20.0);
  EXPECT_EQ(v.where, "b[2]");
  x[4] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(p.max_violation(x).value, kInf);
}

TEST(ProblemAssembly, ChangesAfterAQueryAreSeen) {
  Problem p = two_block_problem();
  EXPECT_EQ(p.num_variables(), 5);
  p.add_variables(variables("c", Eigen::VectorXd::Zero(4)));
  EXPECT_EQ(p.num_variables(), 9);
  p.set_variable_bounds("c", Eigen::VectorXd::Constant(4, -1.0), Eigen::VectorXd::Constant(4, 1.0));
  EXPECT_EQ(p.variable_lower()[5], -1.0);
  p.set_initial("c", Eigen::VectorXd::Constant(4, 0.5));
  EXPECT_EQ(p.initial_point()[8], 0.5);
  EXPECT_THROW(p.set_initial("nope", Eigen::VectorXd::Zero(1)), std::invalid_argument);

  const Problem copy = p;
  p.add_variables(variables("d", Eigen::VectorXd::Zero(1)));
  EXPECT_EQ(copy.num_variables(), 9);
  EXPECT_EQ(p.num_variables(), 10);
}

TEST(LinearConstraint, SparsityIsTheStoredPatternIncludingExplicitZeros) {
  Eigen::SparseMatrix<double> a(2, 3);
  a.insert(0, 0) = 1.0;
  a.insert(1, 2) = -2.0;
  a.insert(0, 2) = 0.0;  // structural: the coefficient may change later
  const LinearConstraint c("rows", "x", a, Eigen::Vector2d(-kInf, 0.0), Eigen::Vector2d(1.0, 0.0));
  const std::vector<Nonzero> expected{{0, 0}, {0, 2}, {1, 2}};  // column-major order
  EXPECT_EQ(c.sparsity(0), expected);
  Problem p;
  p.add_variables(variables("x", Eigen::Vector3d(1.0, 2.0, 3.0)));
  p.add_constraint(std::make_shared<LinearConstraint>(c));
  Eigen::VectorXd g(2), values(3);
  p.constraints(p.initial_point(), g);
  EXPECT_EQ(g, Eigen::Vector2d(1.0, -6.0));
  p.jacobian_values(p.initial_point(), values);
  EXPECT_EQ(values, Eigen::Vector3d(1.0, 0.0, -2.0));
}

TEST(LinearConstraint, RejectsMismatchedShapesNamingTheBlock) {
  Eigen::SparseMatrix<double> a(2, 3);
  try {
    LinearConstraint("rows", "x", a, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'rows'"), std::string::npos) << e.what();
  }
}

}  // namespace
