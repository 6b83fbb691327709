// The rigorous certificate checker: its interval enclosures hold the double-precision and the
// closed-form matrices and are narrow, the exact positive-definiteness test decides cases that
// floating point cannot, a Geromel-Colaneri certificate of the classic pair is verified, a slack
// that is no slack is charged against the margin, and tampered or inconsistent certificates are
// rejected with the inequality or field named.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <Eigen/Eigenvalues>
#include <unsupported/Eigen/MatrixFunctions>

#include "mast/problems/dwell_time/certificate_check.hpp"
#include "mast/problems/dwell_time/geromel_colaneri.hpp"
#include "mast/problems/dwell_time/interval_enclosure.hpp"
#include "mast/problems/dwell_time/morse_bound.hpp"
#include "mast/problems/dwell_time/power_vector.hpp"
#include "mast/problems/dwell_time/random_family.hpp"
#include "tests/support/error_of.hpp"

namespace mp = mast::problems;

namespace {

Eigen::MatrixXd random_matrix(int n, std::mt19937_64& rng) {
  std::normal_distribution<double> g(0, 1);
  Eigen::MatrixXd a(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) a(i, j) = g(rng);
  return a;
}

std::vector<Eigen::MatrixXd> classic_pair() {
  Eigen::MatrixXd a1(2, 2), a2(2, 2);
  a1 << 0, 1, -10, -1;
  a2 << 0, 1, -0.1, -0.5;
  return {a1, a2};
}

// Double-precision results (Eigen's exponential, the double lifts) are accurate to a few ulps, not
// enclosures: compare them with a tolerance far above their rounding (the "contains" checks of
// closed forms and the "does not contain" checks stay exact).
bool holds_within(const mp::MatrixEnclosure& box, const Eigen::MatrixXd& m, double tolerance) {
  return box.contains(m) ||
         ((box.lower.array() - tolerance <= m.array()).all() && (m.array() <= box.upper.array() + tolerance).all());
}

mp::LyapunovCertificate quadratic_certificate(const std::vector<Eigen::MatrixXd>& modes,
                                              const std::vector<Eigen::MatrixXd>& p, double t) {
  mp::LyapunovCertificate c;
  c.method = "geromel-colaneri";
  c.modes = modes;
  c.dwell_time = t;
  c.half_degree = 1;
  c.p = p;
  const auto n = modes[0].rows();
  for (std::size_t i = 0; i < modes.size(); ++i) c.flow_slack.push_back(Eigen::MatrixXd::Zero(n, n));
  for (std::size_t i = 0; i < modes.size(); ++i)
    for (std::size_t j = 0; j < modes.size(); ++j)
      if (i != j) c.jumps.push_back({static_cast<int>(i), static_cast<int>(j), Eigen::MatrixXd::Zero(n, n)});
  return c;
}

// The classic pair's certificate at its Geromel-Colaneri bound, solved once for all tests.
const mp::LyapunovCertificate& classic_certificate() {
  static const mp::LyapunovCertificate c = [] {
    const auto modes = classic_pair();
    mp::GeromelColaneriOptions options;
    options.upper_bound = mp::morse_bound(modes).dwell_time;
    const auto gc = mp::geromel_colaneri_bound(modes, options);
    EXPECT_TRUE(gc.certificate.certified) << gc.certificate.message;
    return quadratic_certificate(modes, gc.certificate.p, gc.dwell_time);
  }();
  return c;
}

}  // namespace

TEST(CertificateCheck, ExpEnclosureHoldsEigensExpAndIsNarrow) {
  std::mt19937_64 rng(11);
  for (int n : {1, 2, 3, 5}) {
    for (double t : {0.0, 0.3, 2.5, 17.0}) {
      const Eigen::MatrixXd a = random_matrix(n, rng) - 1.5 * Eigen::MatrixXd::Identity(n, n);
      const Eigen::MatrixXd e = (a * t).exp();
      const auto box = mp::exp_enclosure(a, t);
      const double scale = std::max(1.0, e.cwiseAbs().maxCoeff());
      EXPECT_TRUE(holds_within(box, e, 1e-13 * scale)) << "n = " << n << ", t = " << t << "\nlower\n" << box.lower << "\nupper\n" << box.upper;
      EXPECT_LT(box.max_width(), 1e-11 * scale) << "n = " << n << ", t = " << t;
      // An enclosure that holds everything would pass the line above's first half: a matrix
      // well off exp(A t) must fall outside.
      EXPECT_FALSE(box.contains(e + Eigen::MatrixXd::Constant(n, n, 1e-9 * scale)));
    }
  }
}

TEST(CertificateCheck, ExpEnclosureOfALargeModeStaysNarrow) {
  // Double interval squarings widen by about twice the absolute row sums of each factor: on this
  // 40-state mode they left the enclosure 6.9e-9 wide (1.1e-9 scaled to ||B|| <= 4). In 128-bit
  // intervals it is a few units in the last place of the entries.
  std::mt19937_64 rng(1);
  const Eigen::MatrixXd a = mp::random_oscillatory_modes(rng, 40, 2)[0];
  const Eigen::MatrixXd e = (a * 4.0).exp();
  const auto box = mp::exp_enclosure(a, 4.0);
  EXPECT_TRUE(holds_within(box, e, 1e-12));
  EXPECT_LT(box.max_width(), 8 * std::numeric_limits<double>::epsilon() * e.cwiseAbs().maxCoeff());
  EXPECT_FALSE(box.contains(e + Eigen::MatrixXd::Constant(40, 40, 1e-12)));
}

TEST(CertificateCheck, ExpEnclosureHoldsClosedForms) {
  Eigen::MatrixXd d(2, 2);
  d << -1, 0, 0, -2;
  const auto diag = mp::exp_enclosure(d, 1.5);
  Eigen::MatrixXd expected = Eigen::MatrixXd::Zero(2, 2);
  expected(0, 0) = std::exp(-1.5);
  expected(1, 1) = std::exp(-3.0);
  EXPECT_TRUE(diag.contains(expected));
  EXPECT_LT(diag.max_width(), 1e-14);

  const double w = 3.0, t = 2.0;
  Eigen::MatrixXd r(2, 2);
  r << 0, w, -w, 0;
  const auto rotation = mp::exp_enclosure(r, t);
  Eigen::MatrixXd rot(2, 2);
  rot << std::cos(w * t), std::sin(w * t), -std::sin(w * t), std::cos(w * t);
  EXPECT_TRUE(rotation.contains(rot)) << rotation.lower << "\n" << rotation.upper;
  EXPECT_LT(rotation.max_width(), 1e-12);
  rot(0, 1) += 1e-10;
  EXPECT_FALSE(rotation.contains(rot));

  EXPECT_THROW(mp::exp_enclosure(Eigen::MatrixXd::Zero(2, 3), 1.0), std::invalid_argument);
  EXPECT_THROW(mp::exp_enclosure(d, std::nan("")), std::invalid_argument);
}

TEST(CertificateCheck, IntervalLiftsHoldTheDoubleOnes) {
  std::mt19937_64 rng(5);
  for (int n : {2, 3}) {
    for (int half : {1, 2, 3}) {
      const mp::PowerVector v(n, half);
      const Eigen::MatrixXd a = random_matrix(n, rng) - Eigen::MatrixXd::Identity(n, n);
      const double t = 0.7;
      const auto ext = mp::extended_matrix_enclosure(v, a);
      EXPECT_TRUE(holds_within(ext, mp::extended_matrix(v, a), 1e-14)) << "n = " << n << ", N = " << half;
      EXPECT_LT(ext.max_width(), 1e-12 * std::max(1.0, ext.upper.cwiseAbs().maxCoeff()));
      const auto lifted = mp::lifted_exp_enclosure(v, a, t);
      const Eigen::MatrixXd e = (a * t).exp();
      EXPECT_TRUE(holds_within(lifted, mp::lift(v, e), 1e-13)) << "n = " << n << ", N = " << half;
      // exp(A t)^{[N]} = exp(A# t): the same matrix by another road.
      EXPECT_TRUE(holds_within(lifted, (mp::extended_matrix(v, a) * t).exp(), 1e-13)) << "n = " << n << ", N = " << half;
      EXPECT_LT(lifted.max_width(), 1e-11 * std::max(1.0, lifted.upper.cwiseAbs().maxCoeff()));
    }
  }
  // The slack defect of an exact slack basis element is at the level of the weights' rounding.
  const mp::PowerVector v(2, 2);
  for (const auto& l : mp::slack_basis(v)) EXPECT_LT(mp::slack_defect_bound(v, l), 1e-14);
  EXPECT_EQ(mp::slack_defect_bound(v, Eigen::MatrixXd::Zero(3, 3)), 0.0);
  Eigen::MatrixXd not_slack = Eigen::MatrixXd::Zero(3, 3);
  not_slack(0, 0) = 0.25;
  EXPECT_GE(mp::slack_defect_bound(v, not_slack), 0.25);
}

TEST(CertificateCheck, PositiveDefinitenessIsDecidedExactly) {
  Eigen::MatrixXd s(2, 2);
  s << 1, 1, 1, 1;  // singular: not positive definite
  EXPECT_FALSE(mp::positive_definite_exactly(s, 0));
  s(1, 1) = 1 + std::ldexp(1.0, -52);  // determinant 2^-52 > 0, below floating resolution
  EXPECT_TRUE(mp::positive_definite_exactly(s, 0));
  EXPECT_FALSE(mp::positive_definite_exactly(s, std::ldexp(1.0, -52)));
  Eigen::MatrixXd tiny = Eigen::MatrixXd::Identity(2, 2);
  tiny(1, 1) = 1e-300;
  EXPECT_TRUE(mp::positive_definite_exactly(tiny, 0));
  EXPECT_FALSE(mp::positive_definite_exactly(tiny, 1e-300));
}

TEST(CertificateCheck, ClassicPairsGeromelColaneriCertificateIsVerified) {
  const auto& c = classic_certificate();
  EXPECT_NEAR(c.dwell_time, 2.7508, 2e-3);
  const auto verdict = mp::verify_certificate(c);
  EXPECT_TRUE(verdict.verified) << (verdict.first_failure ? verdict.first_failure->name : "");
  ASSERT_EQ(verdict.inequalities.size(), 6u);  // 2 positivity, 2 flow, 2 switches
  EXPECT_EQ(verdict.inequalities[0].name, "positivity P[mode 1]");
  EXPECT_EQ(verdict.inequalities[2].name, "flow in mode 1");
  EXPECT_EQ(verdict.inequalities[4].name, "switch mode 1 -> mode 2");
  EXPECT_FALSE(verdict.first_failure.has_value());
  EXPECT_GT(verdict.smallest_margin, 0);
  for (const auto& q : verdict.inequalities) {
    EXPECT_TRUE(q.passed) << q.name;
    EXPECT_LT(q.enclosure_radius, 1e-10) << q.name;
    EXPECT_EQ(q.slack_defect, 0.0) << q.name;
    std::printf("[ cert ] classic pair at T = %.6g s: %-26s margin %.6g (enclosure radius %.3g)\n", c.dwell_time,
                q.name.c_str(), q.margin, q.enclosure_radius);
  }
  // A certified margin never exceeds the margin Eigen computes for the same matrix, and is at
  // least half of it (the search starts at 0.9 of the estimate and bisects upwards).
  const auto lambda_min = [](const Eigen::MatrixXd& m) {
    return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(0.5 * (m + m.transpose())).eigenvalues()(0);
  };
  std::vector<double> eigen_margins;
  for (int i = 0; i < 2; ++i) eigen_margins.push_back(lambda_min(c.p[i]));
  for (int i = 0; i < 2; ++i) eigen_margins.push_back(lambda_min(-(c.modes[i].transpose() * c.p[i] + c.p[i] * c.modes[i])));
  for (const auto& j : c.jumps) {
    const Eigen::MatrixXd e = (c.modes[j.from] * c.dwell_time).exp();
    eigen_margins.push_back(lambda_min(-(e.transpose() * c.p[j.to] * e - c.p[j.from])));
  }
  for (std::size_t k = 0; k < eigen_margins.size(); ++k) {
    EXPECT_LE(verdict.inequalities[k].margin, eigen_margins[k] + 1e-12) << verdict.inequalities[k].name;
    EXPECT_GE(verdict.inequalities[k].margin, 0.5 * eigen_margins[k]) << verdict.inequalities[k].name;
  }
}

TEST(CertificateCheck, ChangedPIsRejectedAtItsInequality) {
  auto c = classic_certificate();
  c.p[1](1, 1) = -c.p[1](1, 1);
  const auto verdict = mp::verify_certificate(c);
  EXPECT_FALSE(verdict.verified);
  ASSERT_TRUE(verdict.first_failure.has_value());
  EXPECT_EQ(verdict.first_failure->name, "positivity P[mode 2]");
  EXPECT_LT(verdict.first_failure->margin, 0);

  // Scaling P[mode 1] up keeps it positive definite and its flow decreasing (both homogeneous
  // in P), but the switch into mode 1 now lands on a larger v: at the bound T, no room for that.
  auto d = classic_certificate();
  d.p[0] *= 3;
  const auto v2 = mp::verify_certificate(d);
  EXPECT_FALSE(v2.verified);
  ASSERT_TRUE(v2.first_failure.has_value());
  EXPECT_EQ(v2.first_failure->name, "switch mode 2 -> mode 1");
  EXPECT_TRUE(v2.inequalities[0].passed);  // P[mode 1]
  EXPECT_TRUE(v2.inequalities[2].passed);  // flow in mode 1
}

TEST(CertificateCheck, DwellTimeBelowTheLowerBoundFailsASwitch) {
  auto c = classic_certificate();
  c.dwell_time = 2.0;  // below the 2.70 s of an unstable periodic switching sequence
  const auto verdict = mp::verify_certificate(c);
  EXPECT_FALSE(verdict.verified);
  ASSERT_TRUE(verdict.first_failure.has_value());
  EXPECT_EQ(verdict.first_failure->name.rfind("switch", 0), 0u) << verdict.first_failure->name;
  EXPECT_LT(verdict.first_failure->margin, 0);
  EXPECT_EQ(verdict.smallest_at, verdict.first_failure->name);
  // Longer dwell times are certified by the same P_i (the flow condition makes the jump one
  // hold for every T' >= T).
  c.dwell_time = 1.7 * classic_certificate().dwell_time;
  EXPECT_TRUE(mp::verify_certificate(c).verified);
}

TEST(CertificateCheck, InconsistentCertificatesAreNamed) {
  using mast::testing::error_of;
  const auto& good = classic_certificate();
  auto c = good;
  c.jumps.pop_back();
  EXPECT_NE(error_of([&] { mp::verify_certificate(c); }).find("expected every ordered pair"), std::string::npos);
  c = good;
  c.jumps[1] = c.jumps[0];
  EXPECT_NE(error_of([&] { mp::verify_certificate(c); }).find("pair given twice"), std::string::npos);
  c = good;
  c.p[1] = Eigen::MatrixXd::Identity(3, 3);
  EXPECT_NE(error_of([&] { mp::verify_certificate(c); }).find("P[1] is 3x3, expected 2x2"), std::string::npos);
  c = good;
  c.half_degree = 2;  // the power vector now has 3 entries
  EXPECT_NE(error_of([&] { mp::verify_certificate(c); }).find("expected 3x3"), std::string::npos);
  c = good;
  c.dwell_time = -1;
  EXPECT_NE(error_of([&] { mp::verify_certificate(c); }).find("dwell time T = -1"), std::string::npos);
  c = good;
  c.dwell_time = std::numeric_limits<double>::infinity();
  EXPECT_NE(error_of([&] { mp::verify_certificate(c); }).find("must be finite"), std::string::npos);
  c = good;
  c.modes[1] = Eigen::MatrixXd::Zero(2, 3);
  EXPECT_NE(error_of([&] { mp::verify_certificate(c); }).find("mode 2 A is 2x3"), std::string::npos);
  c = good;
  c.jumps[0].to = 0;
  EXPECT_NE(error_of([&] { mp::verify_certificate(c); }).find("from a mode to itself"), std::string::npos);
  c = good;
  c.flow_slack.pop_back();
  EXPECT_NE(error_of([&] { mp::verify_certificate(c); }).find("1 flow slacks for 2 modes"), std::string::npos);
}

TEST(CertificateCheck, CommonLyapunovFunctionNeedsNoSwitchInequality) {
  Eigen::MatrixXd a1(2, 2), a2(2, 2);
  a1 << -1, 0.5, -0.5, -2;
  a2 << -2, -0.3, 0.3, -1;
  auto c = quadratic_certificate({a1, a2}, {Eigen::MatrixXd::Identity(2, 2)}, 0);
  c.method = "common lyapunov";
  c.jumps.clear();
  const auto verdict = mp::verify_certificate(c);
  EXPECT_TRUE(verdict.verified);
  ASSERT_EQ(verdict.inequalities.size(), 3u);
  EXPECT_EQ(verdict.inequalities[0].name, "positivity P[common]");
  // Both flows have -A'I - IA with smallest eigenvalue 2 (the skew parts cancel), so the margin is 1
  // for P itself and just below 2 for the flows; the checker finds at least 0.9 of them.
  EXPECT_NEAR(verdict.inequalities[0].margin, 1.0, 0.1);
  EXPECT_NEAR(verdict.inequalities[1].margin, 2.0, 0.2);
  EXPECT_NEAR(verdict.smallest_margin, 1.0, 0.1);
}

TEST(CertificateCheck, SlackDefectIsChargedAgainstTheMargin) {
  // Degree 4 (N = 2) in two variables, v = ||x||^4 = x^{[2]}' I x^{[2]}.
  const mp::PowerVector v(2, 2);
  mp::LyapunovCertificate c;
  c.method = "polynomial lyapunov";
  c.half_degree = 2;
  c.p = {Eigen::MatrixXd::Identity(3, 3)};

  // A stable rotation-and-decay: dv/dt = -4 ||x||^4, and a genuine slack leaves that unchanged.
  Eigen::MatrixXd stable(2, 2);
  stable << -1, 1, -1, -1;
  c.modes = {stable};
  c.flow_slack = {0.3 * mp::slack_basis(v)[0]};
  const auto good = mp::verify_certificate(c);
  EXPECT_TRUE(good.verified) << (good.first_failure ? good.first_failure->name : "");
  ASSERT_EQ(good.inequalities.size(), 2u);
  EXPECT_LT(good.inequalities[1].slack_defect, 1e-12);
  EXPECT_GT(good.inequalities[1].margin, 3.0);  // -M = 4 I - 0.3 L, L's eigenvalues within +-1

  // A growing mode with a "slack" -100 I that is none: M + L ≺ 0 holds as a matrix, but
  // x^{[2]}' L x^{[2]} = -100 ||x||^4 is no zero polynomial; its defect, 100 (1 + 2 + 1), must
  // defeat the claim.
  Eigen::MatrixXd growing(2, 2);
  growing << 0.1, 1, -1, 0.1;
  c.modes = {growing};
  c.flow_slack = {-100 * Eigen::MatrixXd::Identity(3, 3)};
  const auto bad = mp::verify_certificate(c);
  EXPECT_FALSE(bad.verified);
  ASSERT_TRUE(bad.first_failure.has_value());
  EXPECT_EQ(bad.first_failure->name, "flow in mode 1");
  EXPECT_GE(bad.first_failure->slack_defect, 400.0);
  EXPECT_LT(bad.first_failure->slack_defect, 400.0 * (1 + 1e-12));
}
