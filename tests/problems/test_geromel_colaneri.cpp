// Geromel-Colaneri dwell time and the common quadratic Lyapunov function:
// certificates are re-checked here with Eigen, the bound never undercuts an unstable periodic
// switching sequence, and bad modes are named.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <random>
#include <unsupported/Eigen/MatrixFunctions>

#include "mast/problems/dwell_time/geromel_colaneri.hpp"
#include "mast/problems/dwell_time/morse_bound.hpp"
#include "mast/problems/dwell_time/switching_lower_bound.hpp"
#include "tests/support/error_of.hpp"
#include "tests/support/property_cases.hpp"

namespace mp = mast::problems;

namespace {

double min_eig(const Eigen::MatrixXd& m) { return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(m).eigenvalues()(0); }
double max_eig(const Eigen::MatrixXd& m) {
  const auto ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(m).eigenvalues();
  return ev(ev.size() - 1);
}

// The Geromel-Colaneri conditions at T for P_i, written out here rather than taken from the library.
void expect_certificate(const std::vector<Eigen::MatrixXd>& a, const std::vector<Eigen::MatrixXd>& p, double t,
                        const std::string& what) {
  ASSERT_EQ(p.size(), a.size()) << what;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_GT(min_eig(p[i]), 0) << what << ": P" << i + 1;
    EXPECT_LT(max_eig(a[i].transpose() * p[i] + p[i] * a[i]), 0) << what << ": A" << i + 1 << "'P + PA";
    const Eigen::MatrixXd e = (a[i] * t).exp();
    for (std::size_t j = 0; j < a.size(); ++j) {
      if (j == i) continue;
      EXPECT_LT(max_eig(e.transpose() * p[j] * e - p[i]), 0) << what << ": jump " << i + 1 << "->" << j + 1;
    }
  }
}

std::vector<Eigen::MatrixXd> classic_pair() {
  Eigen::MatrixXd a1(2, 2), a2(2, 2);
  a1 << 0, 1, -10, -1;
  a2 << 0, 1, -0.1, -0.5;
  return {a1, a2};
}

}  // namespace

TEST(CommonLyapunov, DissipativeFamilyHasOneAndNeedsNoDwellTime) {
  // A_i = -I + S_i with S_i skew-symmetric: A_i + A_i' = -2I, so P = I is a common Lyapunov function.
  std::mt19937_64 rng(501);
  std::normal_distribution<double> g(0, 1);
  const int families = mast::testing::property_cases("MAST_GC_FAMILIES", 6);
  for (int c = 0; c < families; ++c) {
    const int n = 2 + c % 3;
    std::vector<Eigen::MatrixXd> modes;
    for (int s = 0; s < 3; ++s) {
      const Eigen::MatrixXd m = Eigen::MatrixXd::NullaryExpr(n, n, [&] { return 3 * g(rng); });
      modes.push_back(-Eigen::MatrixXd::Identity(n, n) + (m - m.transpose()));
    }
    const auto common = mp::common_lyapunov(modes);
    ASSERT_TRUE(common.feasible) << "family " << c << ": " << common.message << ", margin " << common.margin;
    EXPECT_EQ(common.dwell_time, 0);
    EXPECT_GT(min_eig(common.p), 0) << "family " << c;
    for (const auto& a : modes) EXPECT_LT(max_eig(a.transpose() * common.p + common.p * a), 0) << "family " << c;
    const auto gc = mp::geromel_colaneri_bound(modes);
    EXPECT_LT(gc.dwell_time, 1e-3) << "family " << c;  // a common P certifies every T > 0
    expect_certificate(modes, gc.certificate.p, gc.dwell_time, "family " + std::to_string(c));
    if (c == 0)
      std::printf("[ gc ] dissipative family: common P margin %.3g, GC bound %.3g s after %d solves\n",
                  common.margin, gc.dwell_time, gc.solves);
  }
}

TEST(GeromelColaneri, ClassicPairNeedsADwellTimeAndItsCertificateChecks) {
  const auto modes = classic_pair();
  const auto common = mp::common_lyapunov(modes);
  EXPECT_FALSE(common.feasible) << "margin " << common.margin;
  EXPECT_TRUE(std::isinf(common.dwell_time));

  // The Morse bound is a valid dwell time: it serves as the bisection's first upper end.
  const auto morse = mp::morse_bound(modes);
  mp::GeromelColaneriOptions options;
  options.upper_bound = morse.dwell_time;
  const auto gc = mp::geromel_colaneri_bound(modes, options, {"A1", "A2"});
  ASSERT_TRUE(gc.certificate.certified) << gc.certificate.message;
  EXPECT_GT(gc.dwell_time, 0);
  EXPECT_GT(gc.certificate.margin, 0);
  EXPECT_LE(gc.dwell_time - gc.uncertified_below, 1e-6 * gc.dwell_time * 1.0001);
  expect_certificate(modes, gc.certificate.p, gc.dwell_time, "classic pair at the bound");
  // Monotone in T: the same P_i certify any longer dwell time.
  expect_certificate(modes, gc.certificate.p, 1.7 * gc.dwell_time, "classic pair at 1.7 T");
  // And the bracket is consistent: just below it the LMIs give no certificate.
  EXPECT_FALSE(mp::geromel_colaneri_test(modes, gc.uncertified_below).certified);

  // Searched up to 3 T, so a lower bound above T (an unsound certificate) would be found.
  mp::SwitchingLowerBoundOptions lo;
  lo.tau_max = 3 * gc.dwell_time;
  const auto lower = mp::switching_lower_bound(modes, lo);
  ASSERT_TRUE(lower.found);
  EXPECT_GE(gc.dwell_time, lower.dwell_time);
  EXPECT_GT(morse.dwell_time, 0);
  std::printf("[ gc ] classic pair A1=[0 1;-10 -1], A2=[0 1;-0.1 -0.5]: Geromel-Colaneri T = %.6g s "
              "(margin %.3g, check: min eig P %.3g, max eig A'P+PA %.3g, max eig jump %.3g; %d solves, "
              "%d iterations)\n",
              gc.dwell_time, gc.certificate.margin, gc.certificate.check.min_eig_p,
              gc.certificate.check.max_eig_lyapunov, gc.certificate.check.max_eig_jump, gc.solves,
              gc.total_iterations);
  std::printf("[ gc ] classic pair: unstable switching lower bound %.6g s <= GC %.6g s; Morse bound %.6g s "
              "(GC / Morse = %.3g)\n",
              lower.dwell_time, gc.dwell_time, morse.dwell_time, gc.dwell_time / morse.dwell_time);
}

TEST(GeromelColaneri, NeverBelowAnUnstableSwitchingSequenceOnRandomPairs) {
  std::mt19937_64 rng(502);
  std::normal_distribution<double> g(0, 1);
  const int families = mast::testing::property_cases("MAST_GC_FAMILIES", 6);
  for (int c = 0; c < families; ++c) {
    std::vector<Eigen::MatrixXd> modes;
    for (int s = 0; s < 2; ++s) {
      Eigen::MatrixXd a = Eigen::MatrixXd::NullaryExpr(2, 2, [&] { return 2 * g(rng); });
      a -= (mp::spectral_abscissa(a) + 0.1 + 0.5 * std::abs(g(rng))) * Eigen::MatrixXd::Identity(2, 2);
      modes.push_back(a);
    }
    const auto gc = mp::geromel_colaneri_bound(modes);
    expect_certificate(modes, gc.certificate.p, gc.dwell_time, "family " + std::to_string(c));
    mp::SwitchingLowerBoundOptions o;
    o.max_length = 2;
    o.global_evaluations = 200;
    o.local_evaluations = 100;
    o.random_starts = 1;
    o.tau_max = 3 * gc.dwell_time;
    const auto lower = mp::switching_lower_bound(modes, o);
    EXPECT_GE(gc.dwell_time, lower.dwell_time) << "family " << c;
  }
}

TEST(GeromelColaneri, NonHurwitzModeIsNamed) {
  auto modes = classic_pair();
  modes[1](1, 1) = 0.3;  // trace > 0: not Hurwitz
  const std::string gc = mast::testing::error_of([&] { mp::geromel_colaneri_bound(modes, {}, {"fast", "slow"}); });
  EXPECT_NE(gc.find("slow is not Hurwitz"), std::string::npos) << gc;
  const std::string common = mast::testing::error_of([&] { mp::common_lyapunov(modes); });
  EXPECT_NE(common.find("mode 2 is not Hurwitz"), std::string::npos) << common;
  modes[1] = -Eigen::MatrixXd::Identity(3, 3);
  const std::string size = mast::testing::error_of([&] { mp::geromel_colaneri_test(modes, 1.0); });
  EXPECT_NE(size.find("mode 2 has size 3"), std::string::npos) << size;
}
