// The least-squares layer against standard problems with known optima (Rosenbrock as residuals,
// a noiseless exponential, a linear model with outliers), on every kind of back-end; the
// derivative checker on autodiff and hand-written residual blocks; bounds, fixed entries,
// validation, a throwing residual block, and concurrent Ceres fits equal to serial ones.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <thread>

#include "mast/solvers/least_squares/least_squares_solver.hpp"
#include "mast/solvers/least_squares/residual_blocks.hpp"
#include "mast/solvers/nlp/derivative_check.hpp"

namespace {

using namespace mast::solvers;

// Rosenbrock's function as two residuals: r = (10 (x1 - x0^2), 1 - x0), minimum 0 at (1, 1).
struct Rosenbrock {
  template <class T>
  void operator()(const std::vector<Vec<T>>& x, Vec<T>& r) const {
    r[0] = 10.0 * (x[0][1] - x[0][0] * x[0][0]);
    r[1] = 1.0 - x[0][0];
  }
};

LeastSquaresProblem rosenbrock() {
  LeastSquaresProblem p;
  p.add_parameters({"x", Eigen::Vector2d(-1.2, 1.0), {}, {}, Eigen::Vector2d::Ones(), {"x0", "x1"}});
  p.add_residuals(autodiff_residuals("rosenbrock", {{"x", 2}}, 2, Rosenbrock{}));
  return p;
}

// r_i = a exp(-k t_i) - y_i with noiseless y of a = 2.5, k = 0.7.
struct Decay {
  std::vector<double> t, y;
  template <class T>
  void operator()(const std::vector<Vec<T>>& x, Vec<T>& r) const {
    using std::exp;
    for (std::size_t i = 0; i < t.size(); ++i)
      r[static_cast<Eigen::Index>(i)] = x[0][0] * exp(-t[i] * x[0][1]) - y[i];
  }
};

Decay decay_data(int n) {
  Decay d;
  for (int i = 0; i < n; ++i) {
    d.t.push_back(0.1 * i);
    d.y.push_back(2.5 * std::exp(-0.7 * 0.1 * i));
  }
  return d;
}

LeastSquaresProblem decay(Eigen::Vector2d start = {1.0, 0.1}) {
  const Decay d = decay_data(40);
  LeastSquaresProblem p;
  p.add_parameters({"p", start, Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(10.0, 5.0), {}, {"a", "k"}});
  p.add_residuals(autodiff_residuals("decay", {{"p", 2}}, static_cast<int>(d.t.size()), d));
  return p;
}

TEST(LeastSquares, RosenbrockOnEveryKindOfBackEnd) {
  for (const char* name : {"ceres", "ceres-dogleg", "ipopt", "nlopt-slsqp"}) {
    LeastSquaresOptions o;
    o.solver = name;
    const LeastSquaresResult r = solve_least_squares(rosenbrock(), o);
    SCOPED_TRACE(name);
    ASSERT_TRUE(r.success()) << to_string(r.status) << " " << r.solver_message << " " << r.message;
    EXPECT_NEAR(r.x(0), 1.0, 1e-5);
    EXPECT_NEAR(r.x(1), 1.0, 1e-5);
    EXPECT_LT(r.cost, 1e-10);
    EXPECT_GT(r.residual_evaluations, 0);
    EXPECT_GT(r.jacobian_evaluations, 0);
    EXPECT_LE(r.jacobian_evaluations, r.residual_evaluations);
    EXPECT_EQ(r.solver, name);
  }
}

TEST(LeastSquares, NoiselessExponentialRecoversTheTruth) {
  for (const char* name : {"ceres", "ceres-dogleg", "ipopt"}) {
    LeastSquaresOptions o;
    o.solver = name;
    const LeastSquaresResult r = solve_least_squares(decay(), o);
    SCOPED_TRACE(name);
    ASSERT_EQ(r.status, Status::solved) << r.solver_message;
    EXPECT_NEAR(r.x(0), 2.5, 1e-7);
    EXPECT_NEAR(r.x(1), 0.7, 1e-7);
  }
}

TEST(LeastSquares, DerivativeCheckerSeesTheResidualJacobians) {
  const LeastSquaresProblem p = decay();
  const Eigen::VectorXd scale = p.scale();
  const Problem nlp = p.to_nlp(scale);
  EXPECT_TRUE(check_derivatives(nlp, nlp.initial_point()).ok());
  // A hand-written Jacobian with one wrong entry is caught.
  const Decay d = decay_data(10);
  LeastSquaresProblem wrong;
  wrong.add_parameters({"p", Eigen::Vector2d(1.0, 0.3), {}, {}, {}, {}});
  wrong.add_residuals(function_residuals("decay", {"p"}, 10, [d](Blocks x, Eigen::Ref<Eigen::VectorXd> r,
                                                                 std::vector<Eigen::MatrixXd>* J) {
    for (int i = 0; i < 10; ++i) {
      const double e = std::exp(-d.t[i] * x[0][1]);
      r[i] = x[0][0] * e - d.y[i];
      if (J != nullptr) (*J)[0](i, 0) = e, (*J)[0](i, 1) = x[0][0] * d.t[i] * e;  // sign wrong
    }
  }));
  const Problem bad = wrong.to_nlp(wrong.scale());
  EXPECT_FALSE(check_derivatives(bad, bad.initial_point()).ok());
}

TEST(LeastSquares, BoundsHoldAndFixedEntriesStay) {
  LeastSquaresProblem p = decay();
  p.set_bounds("p", Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(2.0, 5.0));  // a* = 2.5 is cut off
  for (const char* name : {"ceres", "ipopt"}) {
    LeastSquaresOptions o;
    o.solver = name;
    const LeastSquaresResult r = solve_least_squares(p, o);
    SCOPED_TRACE(name);
    ASSERT_TRUE(r.success()) << r.solver_message;
    EXPECT_NEAR(r.x(0), 2.0, 1e-7);
    EXPECT_LT(r.x(1), 0.7);  // k compensates for the smaller amplitude
  }
  LeastSquaresProblem f = decay(Eigen::Vector2d(2.5, 0.1));
  f.set_bounds("p", Eigen::Vector2d(2.5, 0.0), Eigen::Vector2d(2.5, 5.0));  // a held at 2.5
  EXPECT_EQ(f.fixed(), (std::vector<bool>{true, false}));
  for (const char* name : {"ceres", "ipopt"}) {
    LeastSquaresOptions o;
    o.solver = name;
    const LeastSquaresResult r = solve_least_squares(f, o);
    SCOPED_TRACE(name);
    ASSERT_TRUE(r.success()) << r.solver_message;
    EXPECT_EQ(r.x(0), 2.5);
    EXPECT_NEAR(r.x(1), 0.7, 1e-7);
  }
}

// y = 1 + 2 t on 50 points, five of them shifted by +30: the squared loss is pulled away, the
// robust ones recover the line (Huber with a bias of about its scale times the outlier
// fraction, Cauchy almost exactly).
struct Line {
  std::vector<double> t, y;
  template <class T>
  void operator()(const std::vector<Vec<T>>& x, Vec<T>& r) const {
    for (std::size_t i = 0; i < t.size(); ++i) r[static_cast<Eigen::Index>(i)] = x[0][0] + t[i] * x[0][1] - y[i];
  }
};

TEST(LeastSquares, RobustLossesResistOutliers) {
  Line l;
  for (int i = 0; i < 50; ++i) {
    l.t.push_back(0.1 * i);
    l.y.push_back(1 + 2 * 0.1 * i + (i % 10 == 3 ? 30.0 : 0.01 * std::sin(i)));
  }
  auto fit = [&](RobustLoss loss, const char* solver) {
    LeastSquaresProblem p;
    p.add_parameters({"line", Eigen::Vector2d(0.0, 0.0), {}, {}, Eigen::Vector2d::Ones(), {}});
    p.add_residuals(autodiff_residuals("line", {{"line", 2}}, 50, l), loss);
    LeastSquaresOptions o;
    o.solver = solver;
    return solve_least_squares(p, o);
  };
  const LeastSquaresResult plain = fit({}, "ceres");
  EXPECT_GT(std::abs(plain.x(0) - 1.0), 1.0);
  for (const char* solver : {"ceres", "ipopt"})
    for (RobustLoss::Kind k : {RobustLoss::Kind::huber, RobustLoss::Kind::cauchy}) {
      const LeastSquaresResult r = fit({k, 0.5}, solver);
      SCOPED_TRACE(std::string(solver) + " " + to_string(k));
      ASSERT_TRUE(r.success()) << r.solver_message;
      const bool huber = k == RobustLoss::Kind::huber;
      EXPECT_NEAR(r.x(0), 1.0, huber ? 0.1 : 0.01);
      EXPECT_NEAR(r.x(1), 2.0, huber ? 0.02 : 0.005);
    }
}

TEST(LeastSquares, RobustLossDerivativesMatchFiniteDifferences) {
  for (RobustLoss::Kind k : {RobustLoss::Kind::squared, RobustLoss::Kind::huber, RobustLoss::Kind::cauchy})
    for (double s : {0.01, 0.2, 3.0, 40.0}) {
      const RobustLoss loss{k, 0.7};
      double a[3], b[3], c[3];
      const double h = 1e-6 * s;
      loss.evaluate(s, a), loss.evaluate(s + h, b), loss.evaluate(s - h, c);
      EXPECT_NEAR(a[1], (b[0] - c[0]) / (2 * h), 1e-6 * std::max(1.0, std::abs(a[1])));
      EXPECT_NEAR(a[2], (b[1] - c[1]) / (2 * h), 1e-5 * std::max(1.0, std::abs(a[2])));
    }
  EXPECT_THROW(robust_loss_kind("tukey"), std::invalid_argument);
}

TEST(LeastSquares, BadProblemsAndUnknownSolversAreReported) {
  LeastSquaresProblem p = decay();
  p.set_initial("p", Eigen::Vector2d(20.0, 0.1));
  const LeastSquaresResult r = solve_least_squares(p);
  EXPECT_EQ(r.status, Status::invalid_problem);
  EXPECT_NE(r.message.find("parameter block 'p'[0]: initial value 20 outside [0, 10]"), std::string::npos)
      << r.message;
  LeastSquaresOptions o;
  o.solver = "levenberg";
  try {
    solve_least_squares(decay(), o);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("ceres-dogleg"), std::string::npos) << e.what();
  }
  LeastSquaresProblem unknown = decay();
  unknown.add_residuals(autodiff_residuals("other", {{"q", 2}}, 2, Rosenbrock{}));
  EXPECT_NE(solve_least_squares(unknown).message.find("touches unknown parameter block 'q'"), std::string::npos);
}

TEST(LeastSquares, ThrowingResidualsEndInFailureWithTheirMessage) {
  LeastSquaresProblem p;
  p.add_parameters({"x", Eigen::Vector2d(0.5, 0.5), {}, {}, Eigen::Vector2d::Ones(), {}});
  p.add_residuals(function_residuals("sqrt", {"x"}, 2, [](Blocks x, Eigen::Ref<Eigen::VectorXd> r,
                                                          std::vector<Eigen::MatrixXd>* J) {
    if (x[0][0] < 0.4) throw std::domain_error("x0 below 0.4");
    r[0] = x[0][0] + 3, r[1] = x[0][1];
    if (J != nullptr) (*J)[0] = Eigen::Matrix2d::Identity();
  }));
  for (const char* name : {"ceres", "ipopt"}) {
    LeastSquaresOptions o;
    o.solver = name;
    const LeastSquaresResult r = solve_least_squares(p, o);
    SCOPED_TRACE(name);
    EXPECT_FALSE(r.status == Status::solved && r.message.empty()) << r.message;
    if (std::string(name) == "ceres") {
      EXPECT_NE(r.message.find("x0 below 0.4"), std::string::npos) << r.message;
    }
  }
}

TEST(LeastSquares, ConcurrentCeresFitsEqualSerialOnes) {
  std::vector<Eigen::Vector2d> starts;
  for (int i = 0; i < 8; ++i) starts.emplace_back(0.5 + 0.4 * i, 0.05 + 0.3 * i);
  std::vector<Eigen::VectorXd> serial(starts.size()), parallel(starts.size());
  for (std::size_t i = 0; i < starts.size(); ++i) serial[i] = solve_least_squares(decay(starts[i])).x;
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < starts.size(); ++i)
    threads.emplace_back([&, i] { parallel[i] = solve_least_squares(decay(starts[i])).x; });
  for (std::thread& t : threads) t.join();
  for (std::size_t i = 0; i < starts.size(); ++i) {
    ASSERT_EQ(serial[i].size(), 2);
    EXPECT_EQ(serial[i], parallel[i]) << "start " << i;  // bit for bit
  }
}

}  // namespace
