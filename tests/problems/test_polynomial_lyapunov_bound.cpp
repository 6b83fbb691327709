// Polynomial Lyapunov dwell-time bounds: at degree 2 the bound is the Geromel-Colaneri LMI's;
// higher degrees never do worse than degree 2 (powers of a certificate are certificates) and,
// empirically, than the degree below; no bound falls below the witnessed lower bound; on the
// classic pair the published refinement is reproduced; and random switching signals that respect
// a polynomial bound make every v_i fall.
#include <gtest/gtest.h>

#include <random>
#include <unsupported/Eigen/MatrixFunctions>

#include "mast/problems/dwell_time/certificate_check.hpp"
#include "mast/problems/dwell_time/dwell_time_certificate.hpp"
#include "mast/problems/dwell_time/lyapunov_certificate.hpp"
#include "mast/problems/dwell_time/polynomial_lyapunov_bound.hpp"
#include "mast/problems/dwell_time/power_vector.hpp"
#include "mast/problems/dwell_time/random_family.hpp"
#include "tests/support/property_cases.hpp"

namespace mp = mast::problems;

namespace {

std::vector<Eigen::MatrixXd> classic_pair() {
  Eigen::MatrixXd a1(2, 2), a2(2, 2);
  a1 << 0, 1, -10, -1;
  a2 << 0, 1, -0.1, -0.5;
  return {a1, a2};
}

mp::DwellTimeCertificateOptions degrees(std::vector<int> halves) {
  mp::DwellTimeCertificateOptions o;
  o.polynomial_half_degrees = std::move(halves);
  return o;
}

}  // namespace

TEST(PolynomialLyapunov, DegreeTwoIsTheGeromelColaneriLmi) {
  std::mt19937_64 rng(21);
  std::vector<std::vector<Eigen::MatrixXd>> families = {classic_pair()};
  for (int k = 0; k < 3; ++k) families.push_back(mp::random_oscillatory_modes(rng, 2 + k % 2, 2));
  for (std::size_t f = 0; f < families.size(); ++f) {
    const auto lmi = mp::geromel_colaneri_bound(families[f]);
    mp::PolynomialLyapunovOptions o;
    o.upper_bound = 2 * lmi.dwell_time;  // bisect from scratch, not from the LMI's answer
    const auto poly = mp::polynomial_lyapunov_bound(families[f], 1, o);
    EXPECT_NEAR(poly.dwell_time, lmi.dwell_time, 2e-6 * lmi.dwell_time) << "family " << f;
    EXPECT_EQ(poly.monomials, 2 + static_cast<int>(f > 0 && (f - 1) % 2 == 1));
  }
}

TEST(PolynomialLyapunov, ClassicPairClosesTheGapToTheWitness) {
  const auto cert = mp::certify_dwell_time(mp::mode_family(classic_pair()), degrees({2, 3}));
  ASSERT_TRUE(cert.lmi && cert.lower_bound && cert.lower_bound->found);
  ASSERT_EQ(cert.polynomial.size(), 2u);
  const double witness = cert.lower_bound->dwell_time;
  EXPECT_NEAR(cert.lmi->dwell_time, 2.7508, 1e-4);      // Geromel and Colaneri's published LMI bound
  EXPECT_NEAR(witness, 2.7077, 1e-4);
  EXPECT_NEAR(cert.polynomial[0].dwell_time, 2.7136, 1e-4);  // degree 4
  EXPECT_LT(cert.polynomial[1].dwell_time, witness * (1 + 1e-3));  // degree 6: within 0.1 %
  for (const auto& p : cert.polynomial) {
    EXPECT_GE(p.dwell_time, witness);
    EXPECT_TRUE(p.certificate.certified);
    EXPECT_TRUE(p.certificate.check.passed());
    EXPECT_LT(p.certificate.check.max_slack_defect, 1e-12);
  }
  EXPECT_EQ(cert.best, "polynomial");
  EXPECT_DOUBLE_EQ(cert.dwell_time, cert.polynomial[1].dwell_time);
}

TEST(PolynomialLyapunov, BoundsFallWithTheDegreeAndStayAboveTheWitness) {
  std::mt19937_64 rng(33);
  const int families = mast::testing::property_cases("MAST_DWELL_FAMILIES", 20);
  int with_witness = 0;
  for (int f = 0; f < families; ++f) {
    const int n = 2 + f % 2;
    const auto family = mp::mode_family(mp::random_oscillatory_modes(rng, n, 2));
    const auto cert = mp::certify_dwell_time(family, degrees(n == 2 ? std::vector<int>{2, 3, 4} : std::vector<int>{2, 3}));
    ASSERT_TRUE(cert.lmi.has_value()) << "family " << f;
    const double lower = cert.lower_bound && cert.lower_bound->found ? cert.lower_bound->dwell_time : 0;
    with_witness += lower > 0;
    double previous = cert.lmi->dwell_time;
    for (const auto& p : cert.polynomial) {
      EXPECT_GE(p.dwell_time, lower) << "family " << f << " degree " << 2 * p.half_degree;
      // Degree 2N <= degree 2 is a theorem (powers of the quadratic certificate); against the
      // degree just below it is observed, up to the bisection's and the solver's accuracy.
      EXPECT_LE(p.dwell_time, cert.lmi->dwell_time * (1 + 1e-6)) << "family " << f << " degree " << 2 * p.half_degree;
      EXPECT_LE(p.dwell_time, previous * (1 + 1e-4)) << "family " << f << " degree " << 2 * p.half_degree;
      previous = p.dwell_time;
    }
    EXPECT_LE(cert.dwell_time, cert.lmi->dwell_time);
  }
  EXPECT_GE(with_witness, families / 2);  // the generator makes fast switching unstable
}

TEST(PolynomialLyapunov, SignalsRespectingTheBoundDecay) {
  // Along any signal with every interval >= T, v_sigma decreases inside each interval and does
  // not grow across a switch: v_j(x(t_k)) < v_i(x(t_{k-1})).
  std::mt19937_64 rng(45);
  const int families = std::max(2, mast::testing::property_cases("MAST_DWELL_FAMILIES", 20) / 4);
  std::uniform_real_distribution<double> u(1, 3);
  int tested = 0;
  for (int f = 0; f < families; ++f) {
    const int n = 2 + f % 2;
    const auto modes = f == 0 ? classic_pair() : mp::random_oscillatory_modes(rng, n, 2);
    const auto cert = mp::certify_dwell_time(mp::mode_family(modes), degrees({3}));
    if (cert.common_lyapunov && cert.common_lyapunov->feasible) continue;  // no dwell time to respect
    ASSERT_EQ(cert.polynomial.size(), 1u) << "family " << f << ": " << (cert.skipped.empty() ? "" : cert.skipped[0]);
    ++tested;
    const auto& b = cert.polynomial[0];
    const mp::PowerVector power(n, b.half_degree);
    const auto v = [&](int mode, const Eigen::VectorXd& x) {
      const Eigen::VectorXd z = mp::power_of(power, x);
      return z.dot(b.certificate.p[mode] * z);
    };
    for (int signal = 0; signal < 4; ++signal) {
      Eigen::VectorXd x = Eigen::VectorXd::Random(n);
      int mode = signal % 2;
      double before = v(mode, x);
      const double first = before;
      for (int k = 0; k < 30; ++k) {
        const double interval = b.dwell_time * u(rng);
        // Inside the interval, at its middle: below the value at its start.
        const Eigen::VectorXd middle = (modes[mode] * (0.5 * interval)).exp() * x;
        ASSERT_LT(v(mode, middle), before) << "family " << f << " signal " << signal << " interval " << k;
        x = (modes[mode] * interval).exp() * x;
        mode = 1 - mode;
        const double after = v(mode, x);
        ASSERT_LT(after, before) << "family " << f << " signal " << signal << " switch " << k;
        before = after;
      }
      EXPECT_LT(before, 1e-3 * first) << "family " << f;
    }
  }
  EXPECT_GE(tested, 2);
}

TEST(PolynomialLyapunov, CheckRejectsAChangedCertificate) {
  const auto modes = classic_pair();
  const auto b = mp::polynomial_lyapunov_bound(modes, 2, {});
  ASSERT_TRUE(b.certificate.check.passed());
  auto p = b.certificate.p;
  p[0](0, 0) *= 0.5;  // v_1 too small for the switch to mode 2
  const auto bad = mp::check_polynomial_certificate(modes, 2, b.dwell_time, p, b.certificate.flow_slack,
                                                    b.certificate.jump_slack);
  EXPECT_FALSE(bad.passed());
  // Below the witnessed lower bound no function of any degree can certify: the same P fail.
  const auto early = mp::check_polynomial_certificate(modes, 2, 2.0, b.certificate.p, b.certificate.flow_slack,
                                                      b.certificate.jump_slack);
  EXPECT_GE(early.max_eig_jump, 0);
  EXPECT_THROW(mp::polynomial_lyapunov_bound({modes[0]}, 2, {}), std::invalid_argument);
  EXPECT_THROW(mp::polynomial_lyapunov_bound(modes, 0, {}), std::invalid_argument);
}

TEST(PolynomialLyapunov, CertificatesOfEveryDegreeAreVerifiedRigorously) {
  // The certificates certify writes are proven by the interval and rational checker, and the
  // same certificate with T lowered below the witness is rejected at a switch.
  const auto family = mp::mode_family(classic_pair());
  const auto cert = mp::certify_dwell_time(family, degrees({2, 3}));
  const auto certificates = mp::lyapunov_certificates(family, cert);
  ASSERT_EQ(certificates.size(), 3u);  // the LMI and degrees 4 and 6
  for (const auto& c : certificates) {
    const auto verdict = mp::verify_certificate(c);
    EXPECT_TRUE(verdict.verified) << c.method << " degree " << 2 * c.half_degree << ": " << verdict.smallest_at;
    EXPECT_GT(verdict.smallest_margin, 0);
    auto early = c;
    early.dwell_time = 2.0;  // below the witnessed 2.7077 s: no function can certify it
    const auto rejected = mp::verify_certificate(early);
    EXPECT_FALSE(rejected.verified);
    ASSERT_TRUE(rejected.first_failure.has_value());
    EXPECT_NE(rejected.first_failure->name.find("switch"), std::string::npos) << rejected.first_failure->name;
  }
}

TEST(PolynomialLyapunov, TimeLimitCutsTheBisectionShortAndSaysSo) {
  auto o = degrees({3});
  o.time_limit_s = 1e-9;  // every check of the clock is past it: each search keeps its first certified T
  const auto cert = mp::certify_dwell_time(mp::mode_family(classic_pair()), o);
  ASSERT_TRUE(cert.lmi.has_value());
  EXPECT_TRUE(cert.lmi->cut_short);
  EXPECT_TRUE(cert.lmi->certificate.check.passed());
  bool said = false;
  for (const auto& s : cert.skipped) said = said || s.find("lmi: cut short by time_limit") != std::string::npos;
  EXPECT_TRUE(said);
}
