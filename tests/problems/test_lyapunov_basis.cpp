// Lyapunov bases for the LMIs of large consensus families (problems/dwell_time/
// lyapunov_basis.hpp): the basis is symmetric and holds the energy Lyapunov function of its mode
// (derived here by hand), an LMI over the basis is a restriction of the full LMI so its dwell time
// is never below the full one, its certificate holds on the full matrices, and switching signals
// that respect it decay.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "mast/dynamics/graphs/random_graphs.hpp"
#include "mast/problems/dwell_time/consensus_family.hpp"
#include "mast/problems/dwell_time/dwell_time_certificate.hpp"
#include "mast/problems/dwell_time/geromel_colaneri.hpp"
#include "mast/problems/dwell_time/lyapunov_basis.hpp"
#include "tests/support/property_cases.hpp"
#include "tests/support/switching_signal.hpp"

namespace md = mast::dynamics;
namespace mp = mast::problems;

namespace {

double max_eig(const Eigen::MatrixXd& m) {
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(0.5 * (m + m.transpose())).eigenvalues().maxCoeff();
}
double min_eig(const Eigen::MatrixXd& m) {
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(0.5 * (m + m.transpose())).eigenvalues().minCoeff();
}

// Distance of m from the span of `basis` (Frobenius), by least squares.
double distance_from_span(const Eigen::MatrixXd& m, const std::vector<Eigen::MatrixXd>& basis) {
  Eigen::MatrixXd columns(m.size(), static_cast<Eigen::Index>(basis.size()));
  for (std::size_t k = 0; k < basis.size(); ++k) columns.col(static_cast<Eigen::Index>(k)) = basis[k].reshaped();
  const Eigen::VectorXd coefficients = columns.colPivHouseholderQr().solve(m.reshaped().eval());
  return (columns * coefficients - m.reshaped()).norm() / m.norm();
}

mp::ModeFamily random_pair(std::mt19937_64& rng, int n, md::InteractionForm form, double damping, double q) {
  return mp::consensus_family({md::random_connected_graph(rng, n, q), md::random_connected_graph(rng, n, q)}, form,
                              damping);
}

}  // namespace

// V = z'L~z + w'Hw + 2c z'Hw + c gamma z'Hz has V' = -2(gamma - c) w'Hw - 2c z'L~z for
// z' = w, w' = -K z - gamma w with H K = L~ (expand and cancel): a Lyapunov function for
// 0 < c < gamma, of degree 1 in K. It must lie in the degree-1 basis, for both forms.
TEST(LyapunovBasis, HoldsTheEnergyLyapunovFunctionOfEachMode) {
  std::mt19937_64 rng(4101);
  for (int c = 0; c < 12; ++c) {
    const auto form = c % 2 ? md::InteractionForm::centroid : md::InteractionForm::laplacian;
    const auto family = random_pair(rng, 3 + c, form, 0.4 + 0.3 * c, 0.3);
    for (std::size_t s = 0; s < family.modes.size(); ++s) {
      const auto& m = family.second_order[s];
      const auto basis = mp::second_order_basis(m, 1);
      ASSERT_EQ(basis.size(), 6u);
      for (const auto& b : basis) EXPECT_LT((b - b.transpose()).norm(), 1e-12 * b.norm());
      const int d = static_cast<int>(m.stiffness.rows());
      const double k = 0.5 * m.damping;
      Eigen::MatrixXd p(2 * d, 2 * d);
      p << m.metric * m.stiffness + k * m.damping * m.metric, k * m.metric, k * m.metric, m.metric;
      EXPECT_LT(distance_from_span(p, basis), 1e-10) << "case " << c;
      EXPECT_GT(min_eig(p), 0) << "case " << c;
      EXPECT_LT(max_eig(family.modes[s].transpose() * p + p * family.modes[s]), 0) << "case " << c;
    }
  }
}

TEST(LyapunovBasis, DegreeIsCappedAtTheDistinctEigenvalues) {
  // The complete graph's Laplacian has one nonzero eigenvalue, n, repeated: only degree 0 is new.
  md::CommunicationGraph complete;
  complete.neighbours.resize(5);
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j)
      if (i != j) complete.neighbours[i].push_back(j);
  const auto family = mp::consensus_family({complete}, md::InteractionForm::laplacian, 1.0);
  EXPECT_EQ(mp::second_order_basis(family.second_order[0], 6).size(), 3u);
  EXPECT_THROW(mp::second_order_basis(family.second_order[0], -1), std::invalid_argument);
  auto bad = family.second_order[0];
  bad.metric(0, 1) += 0.5;  // not symmetric
  EXPECT_THROW(mp::second_order_basis(bad, 1), std::invalid_argument);
}

// A restriction of the full LMI: never a smaller dwell time, and its certificate is checked on
// the full matrices. Small families, where the full LMI is cheap.
TEST(LyapunovBasis, LmiOverTheBasisIsNeverBelowTheFullLmiAndIsChecked) {
  std::mt19937_64 rng(4102);
  const int cases = mast::testing::property_cases("MAST_DWELL_FAMILIES", 8);
  int compared = 0;
  for (int c = 0; c < cases; ++c) {
    const auto form = c % 2 ? md::InteractionForm::centroid : md::InteractionForm::laplacian;
    const auto family = random_pair(rng, 4 + c % 3, form, 0.5, 0.3);
    const auto full = mp::geromel_colaneri_bound(family.modes);
    for (int levels : {0, 1}) {
      mp::GeromelColaneriOptions o;
      o.basis = mp::second_order_bases(family, 1);
      o.jump_image_levels = levels;
      const auto restricted = mp::geromel_colaneri_bound(family.modes, o);
      // (- 1e-6: with a common Lyapunov function both bounds are ~1e-7, set by the tolerances.)
      EXPECT_GE(restricted.dwell_time, full.dwell_time * (1 - 1e-5) - 1e-6) << "case " << c << " levels " << levels;
      EXPECT_TRUE(restricted.certificate.check.passed()) << "case " << c;
      EXPECT_TRUE(mp::check_lmi_certificate(family.modes, restricted.certificate.p, restricted.dwell_time).passed());
      ++compared;
    }
  }
  EXPECT_EQ(compared, 2 * cases);
}

// The certificate pipeline above lmi_max_dimension: 20 agents (dimension 38), where only the basis
// LMI runs. Random signals with every interval in [T, 3T] must not increase x'P_sigma x at any
// switch, and the lower bound stays below the LMI bound.
TEST(LyapunovBasis, LargeFamilyGetsAnLmiCertificateThatSignalsRespect) {
  std::mt19937_64 rng(4103);
  const auto family = random_pair(rng, 20, md::InteractionForm::laplacian, 1.0, 0.15);
  mp::DwellTimeCertificateOptions o;
  o.lower_bound = true;
  const auto c = mp::certify_dwell_time(family, o);
  ASSERT_NE(c.lmi_basis.find("second-order basis"), std::string::npos) << c.lmi_basis;
  ASSERT_TRUE(c.common_lyapunov);
  if (c.common_lyapunov->feasible) GTEST_SKIP() << "this family has a common Lyapunov function";
  ASSERT_TRUE(c.lmi) << (c.skipped.empty() ? "" : c.skipped.front());
  EXPECT_TRUE(c.lmi->certificate.check.passed());
  EXPECT_LE(c.lmi->dwell_time, c.morse.dwell_time) << "the LMI should improve on the Morse bound here";
  if (c.lower_bound) {
    EXPECT_LE(c.lower_bound->dwell_time, c.lmi->dwell_time);
  }
  for (int signal = 0; signal < 4; ++signal) {
    const auto v = mast::testing::lyapunov_along_random_signal(family.modes, c.lmi->certificate.p,
                                                               c.lmi->dwell_time, signal % 2, 20, rng);
    for (std::size_t k = 1; k < v.size(); ++k)
      ASSERT_LE(v[k], v[k - 1] * (1 + 1e-9)) << "signal " << signal << " switch " << k - 1;
    EXPECT_LT(v.back(), 1e-3 * v.front()) << "signal " << signal;
  }
}
