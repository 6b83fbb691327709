// The derivative checker catches a wrong Jacobian entry, a wrong gradient entry and an entry the
// declared sparsity leaves out, and names the block, row and column of each.
#include <gtest/gtest.h>

#include "mast/solvers/nlp/autodiff.hpp"
#include "mast/solvers/nlp/derivative_check.hpp"

namespace {

using namespace mast::solvers;

// g = [x0 * y1, x1^2 + y0] with a hand-written Jacobian; `wrong` corrupts d g1 / d x1,
// `drop_y0` leaves d g1 / d y0 out of the declared sparsity.
class HandWritten final : public ConstraintBlock {
 public:
  HandWritten(bool wrong, bool drop_y0)
      : ConstraintBlock("hand", {"x", "y"}, Eigen::Vector2d::Zero(), Eigen::Vector2d::Ones()),
        wrong_(wrong),
        drop_y0_(drop_y0) {}

  void evaluate(Blocks b, Eigen::Ref<Eigen::VectorXd> g) const override {
    const auto &x = b[0], &y = b[1];
    g[0] = x[0] * y[1];
    g[1] = x[1] * x[1] + y[0];
  }
  std::vector<Nonzero> sparsity(int k) const override {
    if (k == 0) return {{0, 0}, {1, 1}};
    if (drop_y0_) return {{0, 1}};
    return {{0, 1}, {1, 0}};
  }
  void jacobian(Blocks b, int k, Eigen::Ref<Eigen::VectorXd> v) const override {
    const auto &x = b[0], &y = b[1];
    if (k == 0) {
      v[0] = y[1];
      v[1] = wrong_ ? 3.0 * x[1] : 2.0 * x[1];
    } else {
      v[0] = x[0];
      if (!drop_y0_) v[1] = 1.0;
    }
  }

 private:
  bool wrong_, drop_y0_;
};

// f = x0^2 + x0 y0; `wrong` reports d f / d y0 = 2 x0.
class HandCost final : public CostTerm {
 public:
  explicit HandCost(bool wrong) : CostTerm("hand_cost", {"x", "y"}), wrong_(wrong) {}
  double evaluate(Blocks b) const override { return b[0][0] * b[0][0] + b[0][0] * b[1][0]; }
  void gradient(Blocks b, int k, Eigen::Ref<Eigen::VectorXd> grad) const override {
    grad.setZero();
    if (k == 0)
      grad[0] = 2.0 * b[0][0] + b[1][0];
    else
      grad[0] = wrong_ ? 2.0 * b[0][0] : b[0][0];
  }

 private:
  bool wrong_;
};

Problem problem(bool wrong_jacobian, bool drop_y0, bool wrong_gradient) {
  Problem p;
  p.add_variables(variables("x", Eigen::Vector2d(0.7, -1.3)));
  p.add_variables(variables("y", Eigen::Vector2d(2.1, 0.4)));
  p.add_constraint(std::make_shared<HandWritten>(wrong_jacobian, drop_y0));
  p.add_cost(std::make_shared<HandCost>(wrong_gradient));
  return p;
}

TEST(DerivativeCheck, CorrectDerivativesPass) {
  const Problem p = problem(false, false, false);
  const DerivativeReport r = check_derivatives(p, p.initial_point());
  EXPECT_TRUE(r.ok()) << r.to_string();
  EXPECT_EQ(r.entries_checked, 2 * 2 + 2 * 2 + 2 + 2);  // two Jacobian blocks, two gradient blocks
}

TEST(DerivativeCheck, AWrongJacobianEntryIsNamed) {
  const Problem p = problem(true, false, false);
  const DerivativeReport r = check_derivatives(p, p.initial_point());
  ASSERT_EQ(r.mismatches.size(), 1u) << r.to_string();
  const DerivativeMismatch& m = r.mismatches[0];
  EXPECT_EQ(m.function, "hand");
  EXPECT_FALSE(m.is_cost);
  EXPECT_EQ(m.variable_block, "x");
  EXPECT_EQ(m.row, 1);
  EXPECT_EQ(m.col, 1);
  EXPECT_DOUBLE_EQ(m.analytic, 3.0 * -1.3);
  EXPECT_NEAR(m.numeric, 2.0 * -1.3, 1e-7);
  EXPECT_FALSE(m.missing_from_sparsity);
  EXPECT_NE(r.to_string().find("constraint block 'hand', variable block 'x', row 1, col 1"),
            std::string::npos)
      << r.to_string();
}

TEST(DerivativeCheck, AnEntryMissingFromTheSparsityIsFlagged) {
  const Problem p = problem(false, true, false);
  const DerivativeReport r = check_derivatives(p, p.initial_point());
  ASSERT_EQ(r.mismatches.size(), 1u) << r.to_string();
  const DerivativeMismatch& m = r.mismatches[0];
  EXPECT_EQ(m.function, "hand");
  EXPECT_EQ(m.variable_block, "y");
  EXPECT_EQ(m.row, 1);
  EXPECT_EQ(m.col, 0);
  EXPECT_TRUE(m.missing_from_sparsity);
  EXPECT_EQ(m.analytic, 0.0);
  EXPECT_NEAR(m.numeric, 1.0, 1e-7);
  EXPECT_NE(r.to_string().find("missing from the declared sparsity"), std::string::npos);
}

TEST(DerivativeCheck, AWrongGradientEntryIsNamed) {
  const Problem p = problem(false, false, true);
  const DerivativeReport r = check_derivatives(p, p.initial_point());
  ASSERT_EQ(r.mismatches.size(), 1u) << r.to_string();
  EXPECT_EQ(r.mismatches[0].function, "hand_cost");
  EXPECT_TRUE(r.mismatches[0].is_cost);
  EXPECT_EQ(r.mismatches[0].variable_block, "y");
  EXPECT_EQ(r.mismatches[0].col, 0);
}

// The same structural mistake in an autodiff block: the formula uses x1 but the user declared
// only x0. AutoDiff computes the entry, the declared sparsity drops it, the checker flags it.
struct UsesBoth {
  template <class T>
  void operator()(const std::vector<Vec<T>>& x, Vec<T>& g) const {
    g[0] = x[0][0] + 5.0 * x[0][1];
  }
};

TEST(DerivativeCheck, CatchesAnUnderdeclaredAutodiffPattern) {
  Problem p;
  p.add_variables(variables("x", Eigen::Vector2d(1.0, 1.0)));
  p.add_constraint(autodiff_constraint("sum", {{"x", 2}}, Eigen::VectorXd::Zero(1),
                                       Eigen::VectorXd::Zero(1), UsesBoth{}, {{{0, 0}}}));
  const DerivativeReport r = check_derivatives(p, p.initial_point());
  ASSERT_EQ(r.mismatches.size(), 1u) << r.to_string();
  EXPECT_EQ(r.mismatches[0].col, 1);
  EXPECT_TRUE(r.mismatches[0].missing_from_sparsity);
  EXPECT_NEAR(r.mismatches[0].numeric, 5.0, 1e-7);
}

TEST(DerivativeCheck, ToleranceOptionsAreHonoured) {
  const Problem p = problem(true, false, false);
  DerivativeCheckOptions loose;
  loose.absolute_tolerance = 2.0;  // the corrupted entry is off by |x1| = 1.3
  EXPECT_TRUE(check_derivatives(p, p.initial_point(), loose).ok());
  EXPECT_THROW(check_derivatives(p, Eigen::VectorXd::Zero(3)), std::invalid_argument);
}

}  // namespace
