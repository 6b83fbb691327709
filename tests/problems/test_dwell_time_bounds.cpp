// Dwell-time bounds: the Morse bound's (alpha, chi) hold and are tight, the
// lower bound from unstable periodic switching never exceeds it, and non-Hurwitz modes are named.
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <random>
#include <unsupported/Eigen/MatrixFunctions>

#include "mast/problems/dwell_time/morse_bound.hpp"
#include "mast/problems/dwell_time/switching_lower_bound.hpp"
#include "tests/support/property_cases.hpp"

namespace mp = mast::problems;

namespace {

double norm_exp(const Eigen::MatrixXd& a, double t) {
  return Eigen::JacobiSVD<Eigen::MatrixXd>((a * t).exp()).singularValues()(0);
}

Eigen::MatrixXd random_hurwitz(std::mt19937_64& rng, int n) {
  std::normal_distribution<double> g(0, 1);
  Eigen::MatrixXd a(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) a(i, j) = 2 * g(rng);
  const double shift = mp::spectral_abscissa(a) + 0.05 + 0.5 * std::abs(g(rng));
  return a - shift * Eigen::MatrixXd::Identity(n, n);
}

}  // namespace

TEST(MorseBound, NormalModesNeedNoDwellTime) {
  Eigen::MatrixXd a(2, 2);
  a << -2, 0.5, 0.5, -1;  // symmetric: ||exp(At)|| = exp(a t) exactly
  const auto b = mp::morse_bound(a);
  EXPECT_NEAR(b.alpha, 0, 1e-9);
  EXPECT_NEAR(b.dwell_time, 0, 1e-8);
}

TEST(MorseBound, HoldsEverywhereAndTouchesAtThePeak) {
  std::mt19937_64 rng(81);
  const int modes = mast::testing::property_cases("MAST_DWELL_MODES", 20);
  for (int c = 0; c < modes; ++c) {
    const auto a = random_hurwitz(rng, 2 + c % 3);
    const auto b = mp::morse_bound(a);
    ASSERT_GT(b.chi, 0);
    ASSERT_GE(b.alpha, 0);
    for (int k = 0; k <= 400; ++k) {
      const double t = b.peak_time * 4 * k / 400.0 + 0.05 * k / mp::spectral_abscissa(a) * -1;
      EXPECT_LE(std::log(norm_exp(a, t)), b.alpha - b.chi * t + 1e-9) << "case " << c << " t " << t;
    }
    if (b.alpha > 1e-6) {
      EXPECT_NEAR(std::log(norm_exp(a, b.peak_time)), b.alpha - b.chi * b.peak_time, 1e-7) << "case " << c;
    }
  }
}

TEST(MorseBound, NonHurwitzModeIsNamedWithItsRightmostEigenvalue) {
  Eigen::MatrixXd a(2, 2);
  a << 0.0, 1.0, -10.0, 0.5;
  try {
    mp::morse_bound(std::vector<Eigen::MatrixXd>{a}, {"climb"});
    FAIL();
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("climb is not Hurwitz"), std::string::npos) << m;
    EXPECT_NE(m.find("0.25"), std::string::npos) << m;  // real part of (0.5 +- sqrt(0.25 - 40)) / 2
  }
}

// The textbook pair (Liberzon, Switching in Systems and Control, 2003, sec. 1.1.2 style): each
// mode a stable focus, fast switching between them unstable.
TEST(SwitchingLowerBound, UnstableSwitchingIsFoundAndStaysBelowTheMorseBound) {
  Eigen::MatrixXd a1(2, 2), a2(2, 2);
  a1 << -0.1, 1.0, -10.0, -0.1;
  a2 << -0.1, 10.0, -1.0, -0.1;
  const std::vector<Eigen::MatrixXd> family{a1, a2};
  const auto upper = mp::morse_bound(family);
  const auto lower = mp::switching_lower_bound(family);
  ASSERT_TRUE(lower.found);
  EXPECT_GT(lower.dwell_time, 0);
  EXPECT_LE(lower.dwell_time, upper.dwell_time);
  // The witness is unstable and respects the dwell time.
  EXPECT_GT(mp::monodromy_spectral_radius(family, lower.witness.modes, lower.witness.durations), 1.0);
  for (double d : lower.witness.durations) EXPECT_GE(d, lower.dwell_time * (1 - 1e-12));
  std::printf("[ dwell ] textbook pair: lower bound %.4f s (witness rho %.4f), Morse bound %.4f s\n",
              lower.dwell_time, lower.witness.spectral_radius, upper.dwell_time);
}

TEST(SwitchingLowerBound, NeverAboveTheUpperBoundOnRandomFamilies) {
  std::mt19937_64 rng(82);
  const int families = mast::testing::property_cases("MAST_DWELL_FAMILIES", 20);
  int with_instability = 0;
  for (int c = 0; c < families; ++c) {
    const std::vector<Eigen::MatrixXd> family{random_hurwitz(rng, 2), random_hurwitz(rng, 2)};
    const auto upper = mp::morse_bound(family);
    mp::SwitchingLowerBoundOptions o;
    o.max_length = 2;
    o.global_evaluations = 200;
    o.local_evaluations = 100;
    o.random_starts = 1;
    const auto lower = mp::switching_lower_bound(family, o);
    EXPECT_LE(lower.dwell_time, upper.dwell_time + 1e-12) << "family " << c;
    with_instability += lower.found ? 1 : 0;
  }
  std::printf("[ dwell ] %d of %d random families have an unstable switching sequence\n",
              with_instability, families);
}
