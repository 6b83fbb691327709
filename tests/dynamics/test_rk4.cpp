#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <random>
#include <unsupported/Eigen/AutoDiff>

#include "mast/dynamics/double_integrator.hpp"
#include "mast/dynamics/integrators/rk4.hpp"

namespace md = mast::dynamics;

namespace {

using Vec1 = Eigen::Matrix<double, 1, 1>;

double rk4_error_on_decay(double lambda, long steps) {
  auto f = [lambda](double, const Vec1& x) { return Vec1(lambda * x); };
  const Vec1 x1 = md::rk4_final_state(f, 0.0, Vec1(1.0), 1.0, steps);
  return std::abs(x1[0] - std::exp(lambda));
}

// Pendulum theta'' = -sin(theta) - c theta': nonlinear, so the sensitivity is not trivial.
template <class T>
Eigen::Matrix<T, 2, 1> pendulum(const T& /*t*/, const Eigen::Matrix<T, 2, 1>& x) {
  using std::sin;
  Eigen::Matrix<T, 2, 1> dx;
  dx << x[1], -sin(x[0]) - 0.1 * x[1];
  return dx;
}

}  // namespace

TEST(Rk4, FourthOrderErrorRatioOnLinearDecay) {
  for (double lambda : {-1.0, -3.0, 2.0}) {
    const double e1 = rk4_error_on_decay(lambda, 40);
    const double e2 = rk4_error_on_decay(lambda, 80);
    EXPECT_NEAR(e1 / e2, 16.0, 1.0) << "lambda = " << lambda;
    EXPECT_NEAR(std::log2(e1 / e2), 4.0, 0.1) << "observed order, lambda = " << lambda;
  }
}

TEST(Rk4, DynamicSizeStateMatchesFixedSize) {
  auto f_fixed = [](double t, const Eigen::Vector2d& x) { return pendulum(t, x); };
  auto f_dyn = [](double t, const Eigen::VectorXd& x) {
    return Eigen::VectorXd(pendulum(t, Eigen::Vector2d(x)));
  };
  const Eigen::Vector2d a = md::rk4_final_state(f_fixed, 0.0, Eigen::Vector2d(1.0, 0.0), 3.0, 50);
  const Eigen::VectorXd b =
      md::rk4_final_state(f_dyn, 0.0, Eigen::VectorXd(Eigen::Vector2d(1.0, 0.0)), 3.0, 50);
  EXPECT_EQ(a[0], b[0]);
  EXPECT_EQ(a[1], b[1]);
}

TEST(Rk4, ExactForTheDoubleIntegratorUnderConstantInput) {
  using DI = md::DoubleIntegrator1D;
  const DI::Input<double> u(0.7);
  auto f = [&](double t, const DI::State<double>& x) { return DI::derivative(t, x, u); };
  const auto sol =
      md::integrate(f, 0.0, DI::State<double>(1.0, -2.0), 3.0, md::Rk4Options{7, true});
  ASSERT_EQ(sol.t.size(), 8u);
  EXPECT_DOUBLE_EQ(sol.t.back(), 3.0);
  EXPECT_NEAR(sol.x_final[0], 1.0 - 2.0 * 3.0 + 0.5 * 0.7 * 9.0, 1e-12);
  EXPECT_NEAR(sol.x_final[1], -2.0 + 0.7 * 3.0, 1e-12);
  EXPECT_EQ(sol.evaluations, 28);
}

// The exact step of dynamics/double_integrator.hpp against the model's derivative integrated
// by RK4 (exact for a quadratic), over random states, inputs and steps.
TEST(DoubleIntegratorExactStep, EqualsTheIntegratedDerivative) {
  using DI = md::DoubleIntegrator1D;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> w(-5.0, 5.0), hd(0.0, 3.0);
  for (int k = 0; k < 200; ++k) {
    const double p = w(rng), v = w(rng), a = w(rng), h = hd(rng);
    const DI::Input<double> u(a);
    auto f = [&](double t, const DI::State<double>& x) { return DI::derivative(t, x, u); };
    const auto sol = md::integrate(f, 0.0, DI::State<double>(p, v), h, md::Rk4Options{3, false});
    const auto m = md::exact_step(p, v, a, h);
    EXPECT_NEAR(m.position, sol.x_final[0], 1e-12 * (1 + std::abs(m.position)));
    EXPECT_NEAR(m.velocity, sol.x_final[1], 1e-12 * (1 + std::abs(m.velocity)));
  }
  // Two steps compose into one (the flow property), and a zero step changes nothing.
  const auto one = md::exact_step(1.0, -2.0, 0.7, 0.5), two = md::exact_step(one.position, one.velocity, 0.7, 0.75);
  const auto whole = md::exact_step(1.0, -2.0, 0.7, 1.25);
  EXPECT_NEAR(two.position, whole.position, 1e-14);
  EXPECT_NEAR(two.velocity, whole.velocity, 1e-14);
  EXPECT_EQ(md::exact_step(1.0, -2.0, 0.7, 0.0).position, 1.0);
}

TEST(Rk4, AutoDiffSensitivityOfEndStateMatchesFiniteDifferences) {
  using AD = Eigen::AutoDiffScalar<Eigen::Vector2d>;
  using StateAD = Eigen::Matrix<AD, 2, 1>;
  const Eigen::Vector2d x0(1.2, -0.3);
  const double T = 4.0;
  const long steps = 80;

  StateAD x0_ad;
  x0_ad[0] = AD(x0[0], 2, 0);  // seed d/dx0
  x0_ad[1] = AD(x0[1], 2, 1);  // seed d/dv0
  auto f_ad = [](double t, const StateAD& x) { return pendulum(AD(t), x); };
  const StateAD end = md::rk4_final_state(f_ad, 0.0, x0_ad, T, steps);

  auto f = [](double t, const Eigen::Vector2d& x) { return pendulum(t, x); };
  const double h = 1e-6;
  for (int j = 0; j < 2; ++j) {
    Eigen::Vector2d xp = x0, xm = x0;
    xp[j] += h;
    xm[j] -= h;
    const Eigen::Vector2d fd =
        (md::rk4_final_state(f, 0.0, xp, T, steps) - md::rk4_final_state(f, 0.0, xm, T, steps)) /
        (2 * h);
    for (int i = 0; i < 2; ++i) {
      EXPECT_NEAR(end[i].derivatives()[j], fd[i], 1e-7) << "d x_" << i << "(T) / d x0_" << j;
    }
  }
  // The values equal the plain double run: the AD scalar changes nothing but the derivatives.
  const Eigen::Vector2d plain = md::rk4_final_state(f, 0.0, x0, T, steps);
  EXPECT_EQ(end[0].value(), plain[0]);
  EXPECT_EQ(end[1].value(), plain[1]);
}

TEST(Rk4, AutoDiffThroughTheDoubleIntegratorModel) {
  // d p(T) / d v0 = T and d v(T) / d v0 = 1, exactly: the model's template runs on AD scalars.
  using AD = Eigen::AutoDiffScalar<Eigen::VectorXd>;
  using DI = md::DoubleIntegrator1D;
  DI::State<AD> x0;
  x0[0] = AD(0.5, 2, 0);
  x0[1] = AD(-1.0, 2, 1);
  const DI::Input<AD> u(AD(2.0));
  auto f = [&](const AD& t, const DI::State<AD>& x) { return DI::derivative(t, x, u); };
  const DI::State<AD> end = md::rk4_final_state(f, AD(0.0), x0, AD(1.5), 10);
  EXPECT_NEAR(end[0].value(), 0.5 - 1.5 + 0.5 * 2.0 * 1.5 * 1.5, 1e-12);
  EXPECT_NEAR(end[0].derivatives()[1], 1.5, 1e-12);
  EXPECT_NEAR(end[0].derivatives()[0], 1.0, 1e-12);
  EXPECT_NEAR(end[1].derivatives()[1], 1.0, 1e-12);
  EXPECT_NEAR(end[1].derivatives()[0], 0.0, 1e-12);
}

TEST(Rk4, RejectsZeroSteps) {
  auto f = [](double, const Vec1& x) { return x; };
  EXPECT_THROW(md::integrate(f, 0.0, Vec1(1.0), 1.0, md::Rk4Options{0, true}),
               std::invalid_argument);
}
