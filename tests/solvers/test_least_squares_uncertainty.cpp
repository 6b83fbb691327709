// Gauss-Newton uncertainty, profile intervals and the parametric bootstrap against truths
// computed independently here: the closed-form covariance of linear least squares (through a
// Householder QR, not the SVD the library uses), the profile of an
// exponential decay whose amplitude is eliminated in closed form, and Gaussian sampling theory.
#include <gtest/gtest.h>

#include <Eigen/QR>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "mast/solvers/least_squares/least_squares_problem.hpp"
#include "mast/solvers/least_squares/least_squares_solver.hpp"
#include "mast/solvers/least_squares/residual_blocks.hpp"
#include "mast/solvers/least_squares/uncertainty.hpp"
#include "tests/support/property_cases.hpp"

namespace {

using namespace mast::solvers;
constexpr double kZ95 = 1.959963984540054;

// Deterministic, irregular "noise" of unit-ish size: no generator whose numbers depend on the
// standard library.
double noise(int i) { return std::sin(12.9898 * i + 0.5) * 1.7 - std::cos(4.1414 * i * i + 1.0) * 0.9; }

// y = 1 + 2 t - 0.5 t^2 + 0.05 noise on 30 points of [0, 3].
struct Polynomial {
  std::vector<double> t, y;
  Polynomial() {
    for (int i = 0; i < 30; ++i) {
      const double ti = 3.0 * i / 29;
      t.push_back(ti);
      y.push_back(1 + 2 * ti - 0.5 * ti * ti + 0.05 * noise(i));
    }
  }
  Eigen::MatrixXd design() const {
    Eigen::MatrixXd X(static_cast<Eigen::Index>(t.size()), 3);
    for (std::size_t i = 0; i < t.size(); ++i) X.row(static_cast<Eigen::Index>(i)) << 1, t[i], t[i] * t[i];
    return X;
  }
  Eigen::VectorXd data() const { return Eigen::Map<const Eigen::VectorXd>(y.data(), static_cast<Eigen::Index>(y.size())); }
  template <class T>
  void operator()(const std::vector<Vec<T>>& x, Vec<T>& r) const {
    for (std::size_t i = 0; i < t.size(); ++i)
      r[static_cast<Eigen::Index>(i)] = x[0][0] + x[0][1] * t[i] + x[0][2] * (t[i] * t[i]) - y[i];
  }
};

// The closed form of linear least squares r = X b - y, through the normal equations.
struct LinearTruth {
  Eigen::VectorXd estimate, residuals, stderrs;
  Eigen::MatrixXd covariance;
  double s = 0;
};
LinearTruth linear_truth(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, int dof_parameters = -1) {
  LinearTruth t;
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(X);
  t.estimate = qr.solve(y);
  t.residuals = X * t.estimate - y;
  const auto p = dof_parameters < 0 ? X.cols() : dof_parameters;
  t.s = std::sqrt(t.residuals.squaredNorm() / static_cast<double>(X.rows() - p));
  // (X^T X)^-1 = R^-1 R^-T.
  const Eigen::MatrixXd R = qr.matrixQR().topRows(X.cols()).triangularView<Eigen::Upper>();
  const Eigen::MatrixXd Rinv =
      R.triangularView<Eigen::Upper>().solve(Eigen::MatrixXd::Identity(X.cols(), X.cols()));
  t.covariance = t.s * t.s * Rinv * Rinv.transpose();
  t.stderrs = t.covariance.diagonal().cwiseSqrt();
  return t;
}

Eigen::VectorXd unbounded(Eigen::Index n, double sign) { return Eigen::VectorXd::Constant(n, sign * kInf); }

void expect_relative(const Eigen::MatrixXd& got, const Eigen::MatrixXd& want, double tol) {
  ASSERT_EQ(got.rows(), want.rows());
  ASSERT_EQ(got.cols(), want.cols());
  for (Eigen::Index i = 0; i < got.rows(); ++i)
    for (Eigen::Index j = 0; j < got.cols(); ++j)
      EXPECT_NEAR(got(i, j), want(i, j), tol * std::abs(want(i, j)) + 1e-300) << "(" << i << ", " << j << ")";
}

// ---------------------------------------------------------------------------------------------
// Gauss-Newton covariance from matrices

TEST(UncertaintyGaussNewton, LinearCovarianceMatchesClosedForm) {
  const Polynomial poly;
  const Eigen::MatrixXd X = poly.design();
  const LinearTruth truth = linear_truth(X, poly.data());
  const Uncertainty u = gauss_newton_uncertainty(truth.residuals, X, truth.estimate, unbounded(3, -1),
                                                 unbounded(3, 1), {});
  EXPECT_EQ(u.residuals, 30);
  EXPECT_EQ(u.estimated, 3);
  EXPECT_EQ(u.rank, 3);
  EXPECT_TRUE(std::isfinite(u.condition));
  EXPECT_GT(u.condition, 1);
  EXPECT_NEAR(u.residual_scale, truth.s, 1e-12 * truth.s);
  expect_relative(u.covariance, truth.covariance, 1e-8);
  expect_relative(u.stderrs, truth.stderrs, 1e-9);
  for (int j = 0; j < 3; ++j) {
    EXPECT_EQ(u.flags[j], ParameterFlag::none);
    EXPECT_TRUE(u.identifiable(j));
    EXPECT_FALSE(u.fixed[j]);
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(u.correlation(j, k),
                  truth.covariance(j, k) / std::sqrt(truth.covariance(j, j) * truth.covariance(k, k)), 1e-9);
  }
  EXPECT_TRUE(u.message.empty()) << u.message;
  EXPECT_TRUE(u.flag_descriptions({"a", "b", "c"}).empty());
}

TEST(UncertaintyGaussNewton, ColumnScaleDoesNotChangeTheCovariance) {
  // Parameters of wildly different units: the equilibration keeps the SVD accurate, and the
  // covariance transforms as C' = S^-1 C S^-1 for x' = S x.
  const Polynomial poly;
  const Eigen::MatrixXd X = poly.design();
  const Eigen::Vector3d units(1e-6, 1.0, 1e5);
  const Eigen::MatrixXd Xs = X * units.asDiagonal().inverse();
  const LinearTruth truth = linear_truth(X, poly.data());
  const Eigen::VectorXd xs = units.asDiagonal() * truth.estimate;
  const Uncertainty u = gauss_newton_uncertainty(truth.residuals, Xs, xs, {}, {}, {});
  EXPECT_EQ(u.rank, 3);
  expect_relative(u.covariance, units.asDiagonal() * truth.covariance * units.asDiagonal(), 1e-8);
}

// r = (a + b) t + c cos(t) - y: only a + b is determined.
struct SumOnly {
  Eigen::MatrixXd J;
  Eigen::VectorXd y;
  SumOnly() : J(25, 3), y(25) {
    for (int i = 0; i < 25; ++i) {
      const double t = 0.2 * (i + 1);
      J.row(i) << t, t, std::cos(t);
      y[i] = 1.5 * t + 0.7 * std::cos(t) + 0.03 * noise(i);
    }
  }
};

TEST(UncertaintyGaussNewton, SumOfTwoParametersIsANullDirection) {
  const SumOnly model;
  // The reduced model r = s t + c cos(t) - y is identifiable; the full one has the same fit.
  Eigen::MatrixXd reduced(25, 2);
  reduced << model.J.col(0), model.J.col(2);
  // s^2 divides by m - p with p the estimated entries of the full model (3).
  const LinearTruth truth = linear_truth(reduced, model.y, 3);
  const Eigen::Vector3d x(1.0, truth.estimate[0] - 1.0, truth.estimate[1]);
  const Eigen::VectorXd r = model.J * x - model.y;
  const Uncertainty u = gauss_newton_uncertainty(r, model.J, x, {}, {}, {});
  EXPECT_EQ(u.estimated, 3);
  EXPECT_EQ(u.rank, 2);
  EXPECT_EQ(u.condition, kInf);
  EXPECT_EQ(u.flags[0], ParameterFlag::null_direction);
  EXPECT_EQ(u.flags[1], ParameterFlag::null_direction);
  EXPECT_EQ(u.flags[2], ParameterFlag::none);
  EXPECT_EQ(u.stderrs[0], kInf);
  EXPECT_EQ(u.stderrs[1], kInf);
  EXPECT_NEAR(u.stderrs[2], truth.stderrs[1], 1e-8 * truth.stderrs[1]);
  EXPECT_NEAR(u.covariance(2, 2), truth.covariance(1, 1), 1e-8 * truth.covariance(1, 1));
  EXPECT_TRUE(std::isnan(u.covariance(0, 1)));
  EXPECT_TRUE(std::isnan(u.covariance(0, 2)));
  EXPECT_TRUE(std::isnan(u.correlation(1, 2)));
  EXPECT_EQ(u.correlation(2, 2), 1.0);
  EXPECT_FALSE(u.identifiable(0));
  EXPECT_FALSE(u.identifiable(1));
  EXPECT_TRUE(u.identifiable(2));
  EXPECT_NE(u.message.find("rank 2 of 3"), std::string::npos) << u.message;
  EXPECT_NE(u.message.find("x[0], x[1]"), std::string::npos) << u.message;
  const std::vector<std::string> described = u.flag_descriptions({"a", "b", "c"});
  ASSERT_EQ(described.size(), 2u);
  EXPECT_EQ(described[0], "a: null_direction");
  EXPECT_EQ(described[1], "b: null_direction");
}

TEST(UncertaintyGaussNewton, NearlyCollinearColumnsAreFlaggedButKeepFiniteErrors) {
  SumOnly model;
  for (int i = 0; i < 25; ++i) model.J(i, 1) *= 1 + 1e-7 * noise(i);  // relative singular value ~1e-7
  const LinearTruth truth = linear_truth(model.J, model.y);
  const Uncertainty u = gauss_newton_uncertainty(truth.residuals, model.J, truth.estimate, {}, {}, {});
  EXPECT_EQ(u.rank, 3);
  EXPECT_GT(u.condition, 1e5);
  EXPECT_EQ(u.flags[0], ParameterFlag::null_direction);
  EXPECT_EQ(u.flags[1], ParameterFlag::null_direction);
  EXPECT_EQ(u.flags[2], ParameterFlag::none);
  for (int j = 0; j < 3; ++j) EXPECT_TRUE(std::isfinite(u.stderrs[j]));
  EXPECT_NEAR(u.stderrs[0], truth.stderrs[0], 1e-5 * truth.stderrs[0]);  // condition ~1e7
  EXPECT_TRUE(u.message.empty()) << u.message;
  // Below the near-null tolerance of this option the same directions pass.
  UncertaintyOptions loose;
  loose.near_null_tolerance = 1e-9;
  const Uncertainty v = gauss_newton_uncertainty(truth.residuals, model.J, truth.estimate, {}, {}, {}, loose);
  EXPECT_EQ(v.flags[0], ParameterFlag::none);
}

TEST(UncertaintyGaussNewton, EntryOnABoundIsLeftOut) {
  const Polynomial poly;
  const Eigen::MatrixXd X = poly.design();
  // b held on its upper bound: the covariance of a and c is that of the model without b's column
  // (b's contribution moves into the data).
  Eigen::MatrixXd reduced(30, 2);
  reduced << X.col(0), X.col(2);
  const double b = 1.8;
  const LinearTruth truth = linear_truth(reduced, poly.data() - b * X.col(1));
  const Eigen::Vector3d x(truth.estimate[0], b, truth.estimate[1]);
  const Eigen::VectorXd r = X * x - poly.data();
  const Eigen::Vector3d lower(-kInf, 0.0, -kInf), upper(kInf, b, kInf);
  const Uncertainty u = gauss_newton_uncertainty(r, X, x, lower, upper, {});
  EXPECT_EQ(u.estimated, 2);
  EXPECT_EQ(u.flags[1], ParameterFlag::at_bound);
  EXPECT_TRUE(u.identifiable(1));
  EXPECT_TRUE(std::isnan(u.stderrs[1]));
  EXPECT_TRUE(std::isnan(u.covariance(1, 0)));
  EXPECT_TRUE(std::isnan(u.correlation(1, 2)));
  EXPECT_NEAR(u.residual_scale, truth.s, 1e-12);
  EXPECT_NEAR(u.stderrs[0], truth.stderrs[0], 1e-9 * truth.stderrs[0]);
  EXPECT_NEAR(u.stderrs[2], truth.stderrs[1], 1e-9 * truth.stderrs[1]);
  EXPECT_NEAR(u.covariance(0, 2), truth.covariance(0, 1), 1e-9 * std::abs(truth.covariance(0, 1)));
  EXPECT_NE(u.message.find("at a bound"), std::string::npos) << u.message;
  EXPECT_NE(u.message.find("x[1]"), std::string::npos) << u.message;
}

TEST(UncertaintyGaussNewton, BoundToleranceIsRelativeToTheWidthOrAbsolute) {
  const Polynomial poly;
  const Eigen::MatrixXd X = poly.design();
  const LinearTruth truth = linear_truth(X, poly.data());
  const double b = truth.estimate[1];
  const auto flag_of_b = [&](double lower, double upper) {
    const Eigen::Vector3d lo(-kInf, lower, -kInf), up(kInf, upper, kInf);
    return gauss_newton_uncertainty(truth.residuals, X, truth.estimate, lo, up, {}).flags[1];
  };
  // Two-sided of width 100: within 1e-6 * 100 = 1e-4 of a side.
  EXPECT_EQ(flag_of_b(b - 0.5e-4, b - 0.5e-4 + 100), ParameterFlag::at_bound);
  EXPECT_EQ(flag_of_b(b - 2e-4, b - 2e-4 + 100), ParameterFlag::none);
  EXPECT_EQ(flag_of_b(b + 0.5e-4 - 100, b + 0.5e-4), ParameterFlag::at_bound);
  // One-sided: within 1e-6 absolute.
  EXPECT_EQ(flag_of_b(b - 0.5e-6, kInf), ParameterFlag::at_bound);
  EXPECT_EQ(flag_of_b(b - 2e-6, kInf), ParameterFlag::none);
  EXPECT_EQ(flag_of_b(-kInf, b + 0.5e-6), ParameterFlag::at_bound);
  EXPECT_EQ(flag_of_b(-kInf, b + 2e-6), ParameterFlag::none);
}

TEST(UncertaintyGaussNewton, FixedEntryIsExactAndUncorrelated) {
  const Polynomial poly;
  const Eigen::MatrixXd X = poly.design();
  Eigen::MatrixXd reduced(30, 2);
  reduced << X.col(1), X.col(2);
  const double a = 1.0;
  const LinearTruth truth = linear_truth(reduced, poly.data() - a * X.col(0));
  const Eigen::Vector3d x(a, truth.estimate[0], truth.estimate[1]);
  const Eigen::Vector3d lower(a, -kInf, -kInf), upper(a, kInf, kInf);
  const Uncertainty u = gauss_newton_uncertainty(X * x - poly.data(), X, x, lower, upper, {});
  EXPECT_TRUE(u.fixed[0]);
  EXPECT_FALSE(u.fixed[1]);
  EXPECT_EQ(u.estimated, 2);
  EXPECT_EQ(u.flags[0], ParameterFlag::none);
  EXPECT_EQ(u.stderrs[0], 0.0);
  EXPECT_EQ(u.covariance.row(0).norm(), 0.0);
  EXPECT_EQ(u.covariance.col(0).norm(), 0.0);
  EXPECT_EQ(u.correlation(0, 0), 1.0);
  EXPECT_EQ(u.correlation(0, 1), 0.0);
  EXPECT_NEAR(u.stderrs[1], truth.stderrs[0], 1e-9 * truth.stderrs[0]);
  EXPECT_NEAR(u.stderrs[2], truth.stderrs[1], 1e-9 * truth.stderrs[1]);
}

TEST(UncertaintyGaussNewton, RelativeErrorFlagFiresAboveTheThresholdOnly) {
  const Polynomial poly;
  const Eigen::MatrixXd X = poly.design();
  const LinearTruth truth = linear_truth(X, poly.data());
  const double relative = truth.stderrs[2] / std::abs(truth.estimate[2]);
  UncertaintyOptions above, below;
  above.max_relative_stderr = relative * 0.99;  // the error exceeds it
  below.max_relative_stderr = relative * 1.01;
  const std::vector<bool> check_c{false, false, true};
  const auto flags = [&](const std::vector<bool>& check, const UncertaintyOptions& o) {
    return gauss_newton_uncertainty(truth.residuals, X, truth.estimate, {}, {}, check, o).flags;
  };
  EXPECT_EQ(flags(check_c, above)[2], ParameterFlag::relative_stderr);
  EXPECT_EQ(flags(check_c, below)[2], ParameterFlag::none);
  // Only listed entries are tested, whatever their relative error.
  UncertaintyOptions tiny;
  tiny.max_relative_stderr = 1e-12;
  EXPECT_EQ(flags({}, tiny), std::vector<ParameterFlag>(3, ParameterFlag::none));
  const auto only_c = flags(check_c, tiny);
  EXPECT_EQ(only_c[0], ParameterFlag::none);
  EXPECT_EQ(only_c[2], ParameterFlag::relative_stderr);
  const Uncertainty u = gauss_newton_uncertainty(truth.residuals, X, truth.estimate, {}, {}, check_c, above);
  EXPECT_FALSE(u.identifiable(2));
  EXPECT_TRUE(u.message.empty());  // the standard errors are there
}

TEST(UncertaintyGaussNewton, NoResidualScaleWithoutSpareResiduals) {
  Eigen::MatrixXd J(2, 3);
  J << 1, 2, 3, 4, 5, 7;
  const Uncertainty u = gauss_newton_uncertainty(Eigen::Vector2d(0.1, -0.2), J, Eigen::Vector3d(1, 2, 3), {}, {}, {});
  EXPECT_TRUE(std::isnan(u.residual_scale));
  EXPECT_EQ(u.rank, 2);
  // m < p: one direction is null whatever the data.
  int infinite = 0;
  for (int j = 0; j < 3; ++j) {
    EXPECT_TRUE(std::isnan(u.stderrs[j]) || u.stderrs[j] == kInf);
    infinite += u.stderrs[j] == kInf;
  }
  EXPECT_GT(infinite, 0);
  EXPECT_NE(u.message.find("2 residuals for 3 estimated entries"), std::string::npos) << u.message;
}

TEST(UncertaintyGaussNewton, MismatchedSizesAreRejected) {
  const Eigen::MatrixXd J = Eigen::MatrixXd::Ones(4, 2);
  const Eigen::VectorXd r = Eigen::VectorXd::Zero(4), x = Eigen::VectorXd::Zero(2);
  EXPECT_THROW(gauss_newton_uncertainty(Eigen::VectorXd::Zero(3), J, x, {}, {}, {}), std::invalid_argument);
  EXPECT_THROW(gauss_newton_uncertainty(r, J, Eigen::VectorXd::Zero(3), {}, {}, {}), std::invalid_argument);
  EXPECT_THROW(gauss_newton_uncertainty(r, J, x, Eigen::VectorXd::Zero(3), {}, {}), std::invalid_argument);
  EXPECT_THROW(gauss_newton_uncertainty(r, J, x, {}, {}, {true}), std::invalid_argument);
  Eigen::MatrixXd nan = J;
  nan(2, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(gauss_newton_uncertainty(r, nan, x, {}, {}, {}), std::invalid_argument);
  try {
    gauss_newton_uncertainty(r, J, x, {}, Eigen::VectorXd::Zero(1), {});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("upper"), std::string::npos) << e.what();
  }
}

TEST(UncertaintyGaussNewton, FlagNames) {
  EXPECT_STREQ(to_string(ParameterFlag::none), "none");
  EXPECT_STREQ(to_string(ParameterFlag::at_bound), "at_bound");
  EXPECT_STREQ(to_string(ParameterFlag::null_direction), "null_direction");
  EXPECT_STREQ(to_string(ParameterFlag::relative_stderr), "relative_stderr");
  Uncertainty u;
  u.flags = {ParameterFlag::none, ParameterFlag::at_bound, ParameterFlag::relative_stderr};
  EXPECT_EQ(u.flag_descriptions({"a", "b", "c"}), (std::vector<std::string>{"b: at_bound", "c: relative_stderr"}));
  EXPECT_THROW(u.flag_descriptions({"a"}), std::invalid_argument);
  EXPECT_THROW((void)u.identifiable(3), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// Through LeastSquaresProblem and solve_least_squares

LeastSquaresProblem polynomial_problem(const Polynomial& poly, Eigen::VectorXd lower = {},
                                       Eigen::VectorXd upper = {}) {
  LeastSquaresProblem problem;
  ParameterBlock p;
  p.name = "p";
  p.initial = Eigen::Vector3d(0.5, 1.0, 0.0);
  p.lower = std::move(lower);
  p.upper = std::move(upper);
  p.names = {"a", "b", "c"};
  if (p.lower.size())
    p.initial = p.initial.cwiseMax(p.lower);
  if (p.upper.size())
    p.initial = p.initial.cwiseMin(p.upper);
  problem.add_parameters(p);
  problem.add_residuals(autodiff_residuals("data", {{"p", 3}}, 30, poly));
  return problem;
}

LeastSquaresResult solved(const LeastSquaresProblem& problem) {
  const LeastSquaresResult fit = solve_least_squares(problem);
  EXPECT_TRUE(fit.success()) << fit.solver_message << " " << fit.message;
  return fit;
}

TEST(UncertaintyProblem, SolvedPolynomialMatchesClosedForm) {
  const Polynomial poly;
  const LeastSquaresProblem problem = polynomial_problem(poly);
  const LeastSquaresResult fit = solved(problem);
  const LinearTruth truth = linear_truth(poly.design(), poly.data());
  ASSERT_EQ(fit.x.size(), 3);
  expect_relative(fit.x, truth.estimate, 1e-6);
  const Uncertainty u = gauss_newton_uncertainty(problem, fit.x, {});
  expect_relative(u.covariance, truth.covariance, 1e-6);
  EXPECT_THROW(gauss_newton_uncertainty(problem, Eigen::VectorXd::Zero(2), {}), std::invalid_argument);
}

TEST(UncertaintyProblem, ParameterDrivenToItsBoundIsFlagged) {
  const Polynomial poly;
  // The unconstrained curvature is -0.5: an upper bound of -0.6 binds.
  const LeastSquaresProblem problem =
      polynomial_problem(poly, unbounded(3, -1), Eigen::Vector3d(kInf, kInf, -0.6));
  const LeastSquaresResult fit = solved(problem);
  ASSERT_EQ(fit.x.size(), 3);
  EXPECT_NEAR(fit.x[2], -0.6, 1e-8);
  const Uncertainty u = gauss_newton_uncertainty(problem, fit.x, {});
  EXPECT_EQ(u.flags[2], ParameterFlag::at_bound);
  EXPECT_EQ(u.flags[0], ParameterFlag::none);
  EXPECT_EQ(u.estimated, 2);
  EXPECT_TRUE(std::isnan(u.stderrs[2]));
  EXPECT_NE(u.message.find("at a bound (left out of the covariance): c"), std::string::npos) << u.message;
  EXPECT_EQ(u.flag_descriptions({"a", "b", "c"}), std::vector<std::string>{"c: at_bound"});
}

TEST(UncertaintyProblem, UnidentifiableSumThroughTheProblem) {
  const SumOnly model;
  LeastSquaresProblem problem;
  problem.add_parameters({"p", Eigen::Vector3d(1.0, 0.0, 0.0), {}, {}, {}, {"a", "b", "c"}});
  problem.add_residuals(function_residuals("data", {"p"}, 25,
                                           [&model](Blocks x, Eigen::Ref<Eigen::VectorXd> r,
                                                    std::vector<Eigen::MatrixXd>* jac) {
                                             r = model.J * x[0] - model.y;
                                             if (jac) (*jac)[0] = model.J;
                                           }));
  const LeastSquaresResult fit = solved(problem);
  ASSERT_EQ(fit.x.size(), 3);
  const Uncertainty u = gauss_newton_uncertainty(problem, fit.x, {});
  EXPECT_EQ(u.flags[0], ParameterFlag::null_direction);
  EXPECT_EQ(u.flags[1], ParameterFlag::null_direction);
  EXPECT_EQ(u.stderrs[0], kInf);
  EXPECT_EQ(u.stderrs[1], kInf);
  EXPECT_TRUE(std::isfinite(u.stderrs[2]));
  EXPECT_NE(u.message.find("a, b"), std::string::npos) << u.message;
}

// ---------------------------------------------------------------------------------------------
// Profile intervals

TEST(ProfileInterval, LinearModelGivesEstimatePlusMinusZStderr) {
  const Polynomial poly;
  const LeastSquaresProblem problem = polynomial_problem(poly);
  const LeastSquaresResult fit = solved(problem);
  const LinearTruth truth = linear_truth(poly.design(), poly.data());
  for (int j = 0; j < 3; ++j) {
    const ProfileInterval pi = profile_interval(problem, fit, j);
    ASSERT_TRUE(pi.success) << pi.message;
    const double width = 2 * kZ95 * truth.stderrs[j];
    EXPECT_EQ(pi.parameter, j);
    EXPECT_NEAR(pi.estimate, truth.estimate[j], 1e-6 * width);
    EXPECT_NEAR(pi.lower, truth.estimate[j] - kZ95 * truth.stderrs[j], 1e-3 * width) << j;
    EXPECT_NEAR(pi.upper, truth.estimate[j] + kZ95 * truth.stderrs[j], 1e-3 * width) << j;
    EXPECT_FALSE(pi.lower_open);
    EXPECT_FALSE(pi.upper_open);
    EXPECT_GT(pi.solves, 2);
    EXPECT_LE(pi.solves, 80);
  }
  // A 2-sigma interval is wider by 2 / 1.96.
  ProfileOptions two;
  two.z = 2;
  const ProfileInterval pi = profile_interval(problem, fit, 1, {}, two);
  EXPECT_NEAR(pi.upper - pi.lower, 4 * truth.stderrs[1], 2e-3 * 4 * truth.stderrs[1]);
}

TEST(ProfileInterval, SideReachingABoundIsOpen) {
  const Polynomial poly;
  const LinearTruth truth = linear_truth(poly.design(), poly.data());
  const double bound = truth.estimate[1] - 0.5 * kZ95 * truth.stderrs[1];
  const LeastSquaresProblem problem =
      polynomial_problem(poly, Eigen::Vector3d(-kInf, bound, -kInf), unbounded(3, 1));
  const LeastSquaresResult fit = solved(problem);
  const ProfileInterval pi = profile_interval(problem, fit, 1);
  ASSERT_TRUE(pi.success) << pi.message;
  EXPECT_TRUE(pi.lower_open);
  EXPECT_EQ(pi.lower, bound);
  EXPECT_FALSE(pi.upper_open);
  EXPECT_NEAR(pi.upper, truth.estimate[1] + kZ95 * truth.stderrs[1], 2e-3 * kZ95 * truth.stderrs[1]);
}

TEST(ProfileInterval, FailsClearlyWhenOutOfSolves) {
  const Polynomial poly;
  const LeastSquaresProblem problem = polynomial_problem(poly);
  const LeastSquaresResult fit = solved(problem);
  ProfileOptions few;
  few.max_solves = 3;
  const ProfileInterval pi = profile_interval(problem, fit, 0, {}, few);
  EXPECT_FALSE(pi.success);
  EXPECT_LE(pi.solves, 3);
  EXPECT_NE(pi.message.find("more than 3"), std::string::npos) << pi.message;
  EXPECT_THROW(profile_interval(problem, fit, 3), std::invalid_argument);
}

TEST(ProfileInterval, UnidentifiedEntryNeverCloses) {
  // a and b only enter as a + b: the cost stays at its minimum however far a goes.
  const SumOnly model;
  LeastSquaresProblem problem;
  problem.add_parameters({"p", Eigen::Vector3d(1.0, 0.0, 0.0), {}, {}, {}, {"a", "b", "c"}});
  problem.add_residuals(function_residuals("data", {"p"}, 25,
                                           [&model](Blocks x, Eigen::Ref<Eigen::VectorXd> r,
                                                    std::vector<Eigen::MatrixXd>* jac) {
                                             r = model.J * x[0] - model.y;
                                             if (jac) (*jac)[0] = model.J;
                                           }));
  const LeastSquaresResult fit = solved(problem);
  ProfileOptions few;
  few.max_solves = 20;
  const ProfileInterval pi = profile_interval(problem, fit, 0, {}, few);
  EXPECT_FALSE(pi.success);
  EXPECT_EQ(pi.solves, 20);
  EXPECT_NE(pi.message.find("does not close"), std::string::npos) << pi.message;
  EXPECT_NE(pi.message.find("'a'"), std::string::npos) << pi.message;
  // c is identified: its interval closes on both sides.
  EXPECT_TRUE(profile_interval(problem, fit, 2).success);
}

TEST(ProfileInterval, FixedEntryIsItsValue) {
  const Polynomial poly;
  const LeastSquaresProblem problem =
      polynomial_problem(poly, Eigen::Vector3d(-kInf, 2.0, -kInf), Eigen::Vector3d(kInf, 2.0, kInf));
  const LeastSquaresResult fit = solved(problem);
  const ProfileInterval pi = profile_interval(problem, fit, 1);
  EXPECT_TRUE(pi.success);
  EXPECT_EQ(pi.lower, 2.0);
  EXPECT_EQ(pi.upper, 2.0);
  EXPECT_EQ(pi.solves, 0);
}

// y = A exp(-k t) + noise. For a given k the amplitude is linear, so the profile
// S(k) = sum y^2 - (sum y e^{-kt})^2 / sum e^{-2kt} is known in closed form.
struct Decay {
  std::vector<double> t, y;
  Decay() {
    for (int i = 0; i < 20; ++i) {
      t.push_back(0.25 * i);
      y.push_back(3.0 * std::exp(-0.8 * t.back()) + 0.15 * noise(i));
    }
  }
  template <class T>
  void operator()(const std::vector<Vec<T>>& x, Vec<T>& r) const {
    using std::exp;
    for (std::size_t i = 0; i < t.size(); ++i) r[static_cast<Eigen::Index>(i)] = x[0][0] * exp(-x[0][1] * t[i]) - y[i];
  }
  double profile(double k) const {
    double yy = 0, ye = 0, ee = 0;
    for (std::size_t i = 0; i < t.size(); ++i) {
      const double e = std::exp(-k * t[i]);
      yy += y[i] * y[i];
      ye += y[i] * e;
      ee += e * e;
    }
    return yy - ye * ye / ee;
  }
  // The crossing of `level` between k_in (below) and k_out (above), by bisection.
  double crossing(double k_in, double k_out, double level) const {
    for (int i = 0; i < 200; ++i) {
      const double mid = 0.5 * (k_in + k_out);
      (profile(mid) > level ? k_out : k_in) = mid;
    }
    return 0.5 * (k_in + k_out);
  }
};

TEST(ProfileInterval, ExponentialDecayRateIsSkewedTowardsFastDecay) {
  const Decay decay;
  LeastSquaresProblem problem;
  problem.add_parameters({"decay", Eigen::Vector2d(1.0, 0.3), {}, {}, {}, {"amplitude", "rate"}});
  problem.add_residuals(autodiff_residuals("data", {{"decay", 2}}, 20, decay));
  const LeastSquaresResult fit = solved(problem);
  ASSERT_EQ(fit.x.size(), 2);
  const double k = fit.x[1];
  const double s_min = decay.profile(k);
  EXPECT_NEAR(2 * fit.cost, s_min, 1e-8 * s_min);
  const double level = s_min * (1 + kZ95 * kZ95 / (20 - 2));
  const double lower = decay.crossing(k, k - 10, level), upper = decay.crossing(k, k + 10, level);
  const ProfileInterval pi = profile_interval(problem, fit, 1);
  ASSERT_TRUE(pi.success) << pi.message;
  const double width = upper - lower;
  EXPECT_NEAR(pi.lower, lower, 1e-3 * width);
  EXPECT_NEAR(pi.upper, upper, 1e-3 * width);
  // The cost saturates as the decay gets faster and grows without bound as it slows: the
  // interval reaches further above the estimate than below, unlike the symmetric k +- z se.
  EXPECT_GT(pi.upper - k, 1.05 * (k - pi.lower));
  const Uncertainty u = gauss_newton_uncertainty(problem, fit.x, {});
  EXPECT_GT(pi.upper - k, kZ95 * u.stderrs[1]);
  EXPECT_LT(k - pi.lower, kZ95 * u.stderrs[1]);
}

// Re-optimisations cut short on their budget (one iteration each) above the threshold decide
// nothing: the interval is widened over them, never shortened, and the message says so.
TEST(ProfileInterval, ReoptimisationsCutShortWidenTheInterval) {
  const Decay decay;
  LeastSquaresProblem problem;
  problem.add_parameters({"decay", Eigen::Vector2d(1.0, 0.3), Eigen::Vector2d(-10.0, 0.0),
                          Eigen::Vector2d(10.0, 5.0), {}, {"amplitude", "rate"}});
  problem.add_residuals(autodiff_residuals("data", {{"decay", 2}}, 20, decay));
  const LeastSquaresResult fit = solved(problem);
  ASSERT_EQ(fit.x.size(), 2);
  const double k = fit.x[1];
  const double s_min = decay.profile(k);
  const double level = s_min * (1 + kZ95 * kZ95 / (20 - 2));
  const double lower = decay.crossing(k, k - 10, level), upper = decay.crossing(k, k + 10, level);
  LeastSquaresOptions short_solves;
  short_solves.max_iterations = 1;
  const ProfileInterval pi = profile_interval(problem, fit, 1, short_solves);
  ASSERT_TRUE(pi.success) << pi.message;
  EXPECT_NE(pi.message.find("not resolved"), std::string::npos) << pi.message;
  const double width = upper - lower;
  EXPECT_LE(pi.lower, lower + 1e-3 * width);
  EXPECT_GE(pi.upper, upper - 1e-3 * width);
}

// ---------------------------------------------------------------------------------------------
// Parametric bootstrap

TEST(ParametricBootstrap, SameEstimatesOnOneAndTwoThreads) {
  const Decay decay;
  LeastSquaresProblem problem;
  problem.add_parameters({"decay", Eigen::Vector2d(1.0, 0.3), {}, {}, {}, {}});
  problem.add_residuals(autodiff_residuals("data", {{"decay", 2}}, 20, decay));
  const LeastSquaresResult fit = solved(problem);
  BootstrapOptions one;
  one.replicates = 24;
  one.seed = 7;
  BootstrapOptions two = one;
  two.threads = 2;
  const BootstrapResult a = parametric_bootstrap(problem, fit, {}, one);
  const BootstrapResult b = parametric_bootstrap(problem, fit, {}, two);
  EXPECT_EQ(a.succeeded, 24);
  EXPECT_EQ(a.failed, 0);
  ASSERT_EQ(a.estimates.rows(), b.estimates.rows());
  EXPECT_TRUE(a.estimates == b.estimates);  // bit for bit
  EXPECT_TRUE(a.stderrs == b.stderrs);
  // Another seed, other data sets.
  BootstrapOptions other = one;
  other.seed = 8;
  EXPECT_FALSE(parametric_bootstrap(problem, fit, {}, other).estimates == a.estimates);
}

// The documented generator, written out again: splitmix64 streams and Box-Muller pairs.
std::uint64_t splitmix(std::uint64_t& state) {
  std::uint64_t z = state += 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}
Eigen::VectorXd documented_normals(std::uint64_t seed, std::uint64_t replicate, int n) {
  std::uint64_t state = splitmix(seed) ^ (replicate * 0xD1B54A32D192ED03ULL);
  splitmix(state);
  Eigen::VectorXd e(n);
  for (int i = 0; i < n; i += 2) {
    const double u1 = 1.0 - static_cast<double>(splitmix(state) >> 11) * 0x1.0p-53;
    const double u2 = static_cast<double>(splitmix(state) >> 11) * 0x1.0p-53;
    const double radius = std::sqrt(-2.0 * std::log(u1)), angle = 2.0 * std::numbers::pi * u2;
    e[i] = radius * std::cos(angle);
    if (i + 1 < n) e[i + 1] = radius * std::sin(angle);
  }
  return e;
}

TEST(ParametricBootstrap, ReplicatesFollowTheDocumentedGenerator) {
  // For a linear model the replicate's estimate is x_hat - (X^T X)^-1 X^T s e_b exactly.
  const Polynomial poly;
  const LeastSquaresProblem problem = polynomial_problem(poly);
  const LeastSquaresResult fit = solved(problem);
  const LinearTruth truth = linear_truth(poly.design(), poly.data());
  BootstrapOptions options;
  options.replicates = 3;
  options.seed = 12345;
  // Solved tightly: a replicate from another stream would differ by about one standard error.
  LeastSquaresOptions tight;
  tight.function_tolerance = tight.parameter_tolerance = 1e-15;
  tight.gradient_tolerance = 1e-15;
  const BootstrapResult boot = parametric_bootstrap(problem, fit, tight, options);
  ASSERT_EQ(boot.succeeded, 3);
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(poly.design());
  for (int b = 0; b < 3; ++b) {
    const Eigen::VectorXd e = documented_normals(12345, static_cast<std::uint64_t>(b), 30);
    const Eigen::VectorXd want = fit.x - qr.solve(truth.s * e);
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(boot.estimates(b, j), want[j], 1e-6 * truth.stderrs[j]) << b << " " << j;
  }
}

TEST(ParametricBootstrap, LinearModelSpreadMatchesGaussNewton) {
  const Polynomial poly;
  const LeastSquaresProblem problem = polynomial_problem(poly);
  const LeastSquaresResult fit = solved(problem);
  const LinearTruth truth = linear_truth(poly.design(), poly.data());
  BootstrapOptions options;
  options.replicates = mast::testing::property_cases();
  options.threads = 2;
  const BootstrapResult boot = parametric_bootstrap(problem, fit, {}, options);
  ASSERT_EQ(boot.succeeded, options.replicates);
  ASSERT_EQ(boot.estimates.rows(), options.replicates);
  const double B = options.replicates;
  for (int j = 0; j < 3; ++j) {
    // A linear model's replicates are exactly normal around the estimate with the Gauss-Newton
    // covariance: the sample standard deviation has relative spread 1 / sqrt(2 (B - 1)), the mean
    // spread se / sqrt(B). Five of those, for a fixed seed.
    EXPECT_NEAR(boot.stderrs[j], truth.stderrs[j], 5 * truth.stderrs[j] / std::sqrt(2 * (B - 1))) << j;
    EXPECT_NEAR(boot.mean[j], truth.estimate[j], 5 * truth.stderrs[j] / std::sqrt(B)) << j;
    EXPECT_LT(boot.lower[j], truth.estimate[j]);
    EXPECT_GT(boot.upper[j], truth.estimate[j]);
    EXPECT_NEAR(boot.upper[j] - boot.lower[j], 2 * kZ95 * truth.stderrs[j], 0.5 * 2 * kZ95 * truth.stderrs[j]) << j;
  }
}

TEST(ParametricBootstrap, ExistingResidualOffsetIsAccountedFor) {
  // The same data given as y + offset or as y' = y - offset with no offset: the same synthetic
  // data sets, the same replicates.
  const Polynomial poly;
  Polynomial shifted = poly;
  Eigen::VectorXd offset(30);
  for (int i = 0; i < 30; ++i) {
    offset[i] = 0.3 * std::cos(0.7 * i);
    shifted.y[static_cast<std::size_t>(i)] = poly.y[static_cast<std::size_t>(i)] - offset[i];
  }
  LeastSquaresProblem with_offset = polynomial_problem(poly);
  with_offset.set_residual_offset(offset);
  const LeastSquaresProblem plain = polynomial_problem(shifted);
  const LeastSquaresResult fit_offset = solved(with_offset), fit_plain = solved(plain);
  BootstrapOptions options;
  options.replicates = 10;
  const BootstrapResult a = parametric_bootstrap(with_offset, fit_offset, {}, options);
  const BootstrapResult b = parametric_bootstrap(plain, fit_plain, {}, options);
  ASSERT_EQ(a.succeeded, 10);
  ASSERT_EQ(b.succeeded, 10);
  expect_relative(a.estimates, b.estimates, 1e-6);
  // And they differ from the fit: the offsets were replaced, not ignored.
  EXPECT_GT((a.estimates.row(0).transpose() - fit_offset.x).norm(), 1e-4);
}

TEST(ParametricBootstrap, OtherBackEndsRunSeriallyWithTheSameReplicates) {
  const Polynomial poly;
  const LeastSquaresProblem problem = polynomial_problem(poly);
  LeastSquaresOptions ipopt;
  ipopt.solver = "ipopt";
  const LeastSquaresResult fit = solve_least_squares(problem, ipopt);
  ASSERT_TRUE(fit.success()) << fit.solver_message << " " << fit.message;
  BootstrapOptions one;
  one.replicates = 6;
  BootstrapOptions two = one;
  two.threads = 2;
  const BootstrapResult a = parametric_bootstrap(problem, fit, ipopt, one);
  const BootstrapResult b = parametric_bootstrap(problem, fit, ipopt, two);
  ASSERT_EQ(a.succeeded, 6);
  EXPECT_TRUE(a.estimates == b.estimates);
  // The same synthetic data sets as through Ceres, so the same estimates to the solvers' accuracy.
  const BootstrapResult c = parametric_bootstrap(problem, solved(problem), {}, one);
  ASSERT_EQ(c.succeeded, 6);
  const LinearTruth truth = linear_truth(poly.design(), poly.data());
  for (int j = 0; j < 3; ++j)
    EXPECT_LT((a.estimates.col(j) - c.estimates.col(j)).cwiseAbs().maxCoeff(), 1e-3 * truth.stderrs[j]) << j;
}

TEST(ParametricBootstrap, RejectsBadOptions) {
  const Polynomial poly;
  const LeastSquaresProblem problem = polynomial_problem(poly);
  const LeastSquaresResult fit = solved(problem);
  BootstrapOptions none;
  none.replicates = 0;
  EXPECT_THROW(parametric_bootstrap(problem, fit, {}, none), std::invalid_argument);
  LeastSquaresResult wrong = fit;
  wrong.x = Eigen::VectorXd::Zero(2);
  EXPECT_THROW(parametric_bootstrap(problem, wrong, {}, {}), std::invalid_argument);
}

}  // namespace
