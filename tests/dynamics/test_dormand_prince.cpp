#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <limits>

#include "mast/dynamics/integrators/dormand_prince.hpp"

namespace md = mast::dynamics;

namespace {

using Vec1 = Eigen::Matrix<double, 1, 1>;

// x'' = -w^2 x with x(0) = 1, x'(0) = 0: x = cos(w t), v = -w sin(w t).
struct Oscillator {
  double w = 2.0;
  Eigen::Vector2d operator()(double, const Eigen::Vector2d& x) const {
    return {x[1], -w * w * x[0]};
  }
  Eigen::Vector2d exact(double t) const { return {std::cos(w * t), -w * std::sin(w * t)}; }
};

double max_error_on_samples(const md::Solution<Eigen::Vector2d>& sol, const Oscillator& osc) {
  double e = 0;
  for (std::size_t i = 0; i < sol.t.size(); ++i)
    e = std::max(e, (sol.x[i] - osc.exact(sol.t[i])).cwiseAbs().maxCoeff());
  return e;
}

}  // namespace

TEST(DormandPrince, MeetsToleranceOnHarmonicOscillator) {
  const Oscillator osc;
  double previous_error = std::numeric_limits<double>::infinity();
  for (double tol : {1e-5, 1e-8, 1e-11}) {
    md::DormandPrinceOptions o;
    o.rtol = tol;
    o.atol = tol;
    const auto sol = md::integrate(osc, 0.0, Eigen::Vector2d(1.0, 0.0), 10.0, o);
    ASSERT_EQ(sol.status, md::IntegrationStatus::completed) << sol.message;
    EXPECT_DOUBLE_EQ(sol.t_final, 10.0);
    const double err = (sol.x_final - osc.exact(10.0)).cwiseAbs().maxCoeff();
    // Global error over ~3 periods stays within a small multiple of the local tolerance.
    EXPECT_LT(err, 50 * tol) << "tol = " << tol;
    EXPECT_LT(err, previous_error);
    EXPECT_LT(max_error_on_samples(sol, osc), 50 * tol);
    previous_error = err;
  }
}

TEST(DormandPrince, TakesFewerStepsAtLooserTolerance) {
  const Oscillator osc;
  md::DormandPrinceOptions loose, tight;
  loose.rtol = loose.atol = 1e-4;
  tight.rtol = tight.atol = 1e-10;
  const auto a = md::integrate(osc, 0.0, Eigen::Vector2d(1.0, 0.0), 10.0, loose);
  const auto b = md::integrate(osc, 0.0, Eigen::Vector2d(1.0, 0.0), 10.0, tight);
  EXPECT_LT(a.steps, b.steps);
  // Fifth order: steps grow like tol^(-1/5), so 6 decades give roughly 10^(6/5) ~ 16 times more.
  EXPECT_GT(static_cast<double>(b.steps) / a.steps, 6.0);
  EXPECT_LT(static_cast<double>(b.steps) / a.steps, 40.0);
}

TEST(DormandPrince, DenseOutputSamplesAreAccurateBetweenSteps) {
  const Oscillator osc;
  md::DormandPrinceOptions o;
  o.rtol = o.atol = 1e-9;
  o.sample_interval = 0.01;
  const auto sol = md::integrate(osc, 0.0, Eigen::Vector2d(1.0, 0.0), 5.0, o);
  ASSERT_EQ(sol.t.size(), 501u);
  EXPECT_LT(sol.steps, 200);  // the samples come from the interpolant, not from short steps
  for (std::size_t i = 0; i < sol.t.size(); ++i) EXPECT_NEAR(sol.t[i], 0.01 * i, 1e-12);
  EXPECT_LT(max_error_on_samples(sol, osc), 1e-7);
}

TEST(DormandPrince, DenseOutputIsFourthOrderInsideOneStep) {
  // One step of x' = x of length h from x = 1: the interpolant at mid-step has local error
  // O(h^5), so halving h divides it by about 32. Exact at both ends of the step.
  auto f = [](double, const Vec1& x) { return x; };
  auto mid_error = [&](double h) {
    md::DormandPrinceOptions o;
    o.initial_step = h;
    o.rtol = o.atol = 1.0;  // accept the single step whatever its error
    double error = 0;
    auto observer = [&](const md::DenseStep<Vec1>& step, double) {
      EXPECT_EQ(step(step.t0)[0], 1.0);
      EXPECT_NEAR(step(step.t1())[0], step.r1[0] + step.r2[0], 1e-15);
      error = std::abs(step(0.5 * h)[0] - std::exp(0.5 * h));
    };
    md::integrate(f, 0.0, Vec1(1.0), h, o, {}, observer);
    return error;
  };
  const double ratio = mid_error(0.1) / mid_error(0.05);
  EXPECT_NEAR(std::log2(ratio), 5.0, 0.3);
}

TEST(DormandPrince, ReportsMaxStepsWithAClearMessage) {
  const Oscillator osc;
  md::DormandPrinceOptions o;
  o.max_steps = 10;
  const auto sol = md::integrate(osc, 0.0, Eigen::Vector2d(1.0, 0.0), 100.0, o);
  EXPECT_EQ(sol.status, md::IntegrationStatus::max_steps_reached);
  EXPECT_FALSE(sol.ok());
  EXPECT_NE(sol.message.find("max_steps = 10"), std::string::npos) << sol.message;
  EXPECT_LT(sol.t_final, 100.0);
  EXPECT_EQ(sol.steps + sol.rejected, 10);
}

TEST(DormandPrince, ReportsNonFiniteState) {
  auto f = [](double t, const Vec1& x) {
    return Vec1(t > 0.5 ? std::numeric_limits<double>::quiet_NaN() : x[0]);
  };
  const auto sol = md::integrate(f, 0.0, Vec1(1.0), 1.0, md::DormandPrinceOptions{});
  EXPECT_EQ(sol.status, md::IntegrationStatus::non_finite_state);
  EXPECT_LE(sol.t_final, 0.5 + 1e-9);
}

TEST(DormandPrince, RejectsBadOptions) {
  auto f = [](double, const Vec1& x) { return x; };
  md::DormandPrinceOptions o;
  o.rtol = 0;
  try {
    md::integrate(f, 0.0, Vec1(1.0), 1.0, o);
    FAIL() << "rtol = 0 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("rtol = 0"), std::string::npos) << e.what();
  }
  EXPECT_THROW(md::integrate(f, 1.0, Vec1(1.0), 0.0, md::DormandPrinceOptions{}),
               std::invalid_argument);
}

TEST(DormandPrince, DynamicSizeStatesWork) {
  auto f = [](double, const Eigen::VectorXd& x) { return Eigen::VectorXd(-x); };
  md::DormandPrinceOptions o;
  o.rtol = o.atol = 1e-10;
  const auto sol = md::integrate(f, 0.0, Eigen::VectorXd::Ones(3), 2.0, o);
  ASSERT_TRUE(sol.ok());
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(sol.x_final[i], std::exp(-2.0), 1e-9);
}
