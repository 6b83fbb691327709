// The full dwell-time certificate: on random families the lower bound never exceeds any
// upper bound, random switching signals whose intervals all respect the LMI bound decay (the
// Geromel-Colaneri Lyapunov function, recomputed here, never grows), and the witness is unstable.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cstdlib>
#include <random>
#include <string>

#include "mast/dynamics/graphs/random_graphs.hpp"
#include "mast/problems/dwell_time/certificate_check.hpp"
#include "mast/problems/dwell_time/consensus_family.hpp"
#include "mast/problems/dwell_time/dwell_time_certificate.hpp"
#include "mast/problems/dwell_time/lyapunov_certificate.hpp"
#include "mast/problems/dwell_time/random_family.hpp"
#include "tests/support/property_cases.hpp"
#include "tests/support/switching_signal.hpp"

namespace md = mast::dynamics;
namespace mp = mast::problems;

namespace {

Eigen::MatrixXd random_hurwitz(std::mt19937_64& rng, int n) {
  std::normal_distribution<double> g(0, 1);
  Eigen::MatrixXd a = Eigen::MatrixXd::NullaryExpr(n, n, [&] { return 2 * g(rng); });
  const double shift = mp::spectral_abscissa(a) + 0.05 + 0.5 * std::abs(g(rng));
  return a - shift * Eigen::MatrixXd::Identity(n, n);
}

mp::DwellTimeCertificateOptions quick() {
  mp::DwellTimeCertificateOptions o;
  o.switching.max_length = 2;
  o.switching.global_evaluations = 200;
  o.switching.local_evaluations = 100;
  o.switching.random_starts = 1;
  o.polynomial_half_degrees = {2};  // the polynomial bounds have their own tests
  return o;
}

}  // namespace

TEST(DwellTimeCertificate, LowerBoundNeverExceedsAnUpperBoundAndLmiSignalsDecay) {
  std::mt19937_64 rng(4044);
  const int families = mast::testing::property_cases("MAST_DWELL_FAMILIES", 20);
  int with_lower = 0, with_lmi = 0;
  for (int c = 0; c < families; ++c) {
    const int n = 2 + c % 2;
    const auto family = mp::mode_family({random_hurwitz(rng, n), random_hurwitz(rng, n)});
    const auto cert = mp::certify_dwell_time(family, quick());
    ASSERT_TRUE(cert.lower_bound.has_value() || cert.dwell_time == 0) << "family " << c;
    const double lower = cert.lower_bound ? cert.lower_bound->dwell_time : 0;
    EXPECT_LE(lower, cert.morse.dwell_time + 1e-12) << "family " << c;
    ASSERT_TRUE(cert.lyapunov.has_value());
    EXPECT_LE(lower, cert.lyapunov->dwell_time + 1e-12) << "family " << c;
    EXPECT_GE(cert.lyapunov->dwell_time, cert.morse.dwell_time * (1 - 1e-4)) << "family " << c;
    if (cert.lmi) {
      EXPECT_LE(lower, cert.lmi->dwell_time + 1e-12) << "family " << c;
    }
    EXPECT_LE(lower, cert.dwell_time + 1e-12) << "family " << c;
    if (cert.lower_bound && cert.lower_bound->found) {
      ++with_lower;
      const auto& w = cert.lower_bound->witness;
      EXPECT_GT(mp::monodromy_spectral_radius(family.modes, w.modes, w.durations), 1.0) << "family " << c;
      for (double d : w.durations) EXPECT_GE(d, lower * (1 - 1e-12)) << "family " << c;
    }
    if (!cert.lmi) continue;
    ++with_lmi;
    // Random signals, every interval in [T, 3T]: V = x'P_sigma x must not grow at any switch
    // (Geromel-Colaneri's argument), so the state decays.
    for (int signal = 0; signal < 5; ++signal) {
      const auto v = mast::testing::lyapunov_along_random_signal(family.modes, cert.lmi->certificate.p,
                                                                 cert.lmi->dwell_time, signal % 2, 40, rng);
      for (std::size_t k = 1; k < v.size(); ++k)
        ASSERT_LE(v[k], v[k - 1] * (1 + 1e-9)) << "family " << c << " signal " << signal << " switch " << k - 1;
      EXPECT_LT(v.back(), v.front()) << "family " << c;
    }
  }
  std::printf("[ certify ] %d families: %d with an LMI bound, %d with an unstable periodic sequence\n", families,
              with_lmi, with_lower);
}

TEST(DwellTimeCertificate, CommonLyapunovFamilyIsStableUnderArbitrarySwitching) {
  Eigen::MatrixXd a1(2, 2), a2(2, 2);
  a1 << -1, 2, -2, -1;  // A + A' = -2I: P = I works for both
  a2 << -1, -5, 5, -1;
  const auto cert = mp::certify_dwell_time(mp::mode_family({a1, a2}), quick());
  ASSERT_TRUE(cert.common_lyapunov.has_value());
  EXPECT_TRUE(cert.common_lyapunov->feasible);
  EXPECT_EQ(cert.dwell_time, 0);
  EXPECT_EQ(cert.status, "stable under arbitrary switching");
}

// The large case: 50 agents (dimension 98). The per-mode bounds use the 2x2 blocks; the
// LMIs run over the second-order basis, and the certificate is checked on the full 98x98
// matrices. About 35 s in a Release build, so the sanitizer leg sets MAST_DWELL_FIFTY_LMI=0 and
// checks the per-mode bounds only.
TEST(DwellTimeCertificate, FiftyAgentConsensusUsesTheBlocksAndALmiOverTheBasis) {
  std::mt19937_64 rng(4045);
  const int n = 50;
  const auto family = mp::consensus_family({md::random_connected_graph(rng, n, 0.05),
                                            md::random_connected_graph(rng, n, 0.05)},
                                           md::InteractionForm::laplacian, 1.0);
  ASSERT_EQ(family.dimension(), 2 * (n - 1));
  auto o = quick();
  o.lower_bound = false;  // the reduced 98-dimensional search is measured in the benchmark
  const char* fifty_lmi = std::getenv("MAST_DWELL_FIFTY_LMI");
  o.lmi = fifty_lmi == nullptr || std::string(fifty_lmi) != "0";
  const auto cert = mp::certify_dwell_time(family, o);
  EXPECT_GT(cert.morse.dwell_time, 0);
  ASSERT_TRUE(cert.lyapunov.has_value());
  EXPECT_GE(cert.lyapunov->dwell_time, cert.morse.dwell_time * (1 - 1e-4));
  if (!o.lmi) return;
  EXPECT_NE(cert.lmi_basis.find("second-order basis"), std::string::npos) << cert.lmi_basis;
  ASSERT_TRUE(cert.common_lyapunov.has_value());
  if (cert.common_lyapunov->feasible) {
    EXPECT_TRUE(cert.common_lyapunov->check.passed());
    return;
  }
  ASSERT_TRUE(cert.lmi.has_value()) << (cert.skipped.empty() ? "" : cert.skipped.front());
  EXPECT_TRUE(cert.lmi->certificate.check.passed());
  EXPECT_TRUE(mp::check_lmi_certificate(family.modes, cert.lmi->certificate.p, cert.lmi->dwell_time).passed());
  EXPECT_LT(cert.lmi->dwell_time, cert.morse.dwell_time);
}

// Without second-order structure, large modes skip the LMIs and say why.
TEST(DwellTimeCertificate, LargeUnstructuredFamilyGetsThePenaltyLmiAboveTheSdpSize) {
  // 14 states, above lmi_max_dimension = 12 and without second-order structure: the LMI comes
  // from L-BFGS on its penalty and agrees with CSDP's interior-point bisection (both bisected to
  // their tolerances, 1e-3 and 1e-6 relative; the penalty's misses near the threshold can only
  // raise its bound).
  std::mt19937_64 rng(4046);
  const auto family = mp::mode_family(mp::random_oscillatory_modes(rng, 14, 2));
  auto o = quick();
  o.lower_bound = false;
  const auto cert = mp::certify_dwell_time(family, o);
  ASSERT_TRUE(cert.lmi.has_value());
  EXPECT_TRUE(cert.lmi->certificate.check.passed());
  EXPECT_NE(cert.lmi_basis.find("L-BFGS"), std::string::npos) << cert.lmi_basis;
  const auto interior = mp::geromel_colaneri_bound(family.modes);
  EXPECT_GE(cert.lmi->dwell_time, interior.dwell_time * (1 - 1e-6));
  EXPECT_LE(cert.lmi->dwell_time, interior.dwell_time * 1.01);
  // The penalty's margin scales with P, so the rigorous checker proves what it claims.
  const auto certificates = mp::lyapunov_certificates(family, cert);
  ASSERT_EQ(certificates.size(), 1u);
  for (const auto& c : certificates) {
    const auto verdict = mp::verify_certificate(c);
    EXPECT_TRUE(verdict.verified) << (verdict.first_failure ? verdict.first_failure->name : "");
    EXPECT_GT(verdict.smallest_margin, 0);
  }
  ASSERT_FALSE(cert.skipped.empty());
  EXPECT_NE(cert.skipped.back().find("common_lyapunov: not run"), std::string::npos) << cert.skipped.back();
  o.penalty_max_dimension = 13;  // below the family: skipped, with the reason
  const auto skipped = mp::certify_dwell_time(family, o);
  EXPECT_FALSE(skipped.lmi.has_value());
  ASSERT_FALSE(skipped.skipped.empty());
  EXPECT_NE(skipped.skipped.front().find("dimension 14"), std::string::npos) << skipped.skipped.front();
  EXPECT_NE(skipped.skipped.front().find("no second-order structure"), std::string::npos) << skipped.skipped.front();
}
