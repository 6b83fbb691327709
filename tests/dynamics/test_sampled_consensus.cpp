// Sampled position exchange: the per-mode map against the matrix exponential,
// and the critical exchange period against RK4 simulations on both sides of it.
#include <gtest/gtest.h>

#include <random>
#include <unsupported/Eigen/MatrixFunctions>

#include "mast/dynamics/consensus/consensus_network.hpp"
#include "mast/dynamics/consensus/sampled_consensus.hpp"
#include "tests/support/property_cases.hpp"

namespace md = mast::dynamics;

TEST(SampledConsensus, ModeMapIsTheExactDiscretisation) {
  std::mt19937_64 rng(71);
  std::uniform_real_distribution<double> u01(0, 1);
  for (int c = 0; c < mast::testing::property_cases(); ++c) {
    const double mu = 5 * u01(rng), gamma = 0.1 + 3 * u01(rng), h = 1e-3 + 2 * u01(rng);
    // Augmented state [p, v, f] with f' = 0 holding the forcing -mu p_k.
    Eigen::Matrix3d a;
    a << 0, 1, 0, 0, -gamma, 1, 0, 0, 0;
    const Eigen::Matrix3d e = (a * h).exp();
    Eigen::Matrix2d expected;
    expected << e(0, 0) - mu * e(0, 2), e(0, 1), e(1, 0) - mu * e(1, 2), e(1, 1);
    EXPECT_LT((md::sampled_consensus_mode(mu, gamma, h) - expected).norm(), 1e-12) << mu << " " << h;
  }
}

TEST(SampledConsensus, CriticalPeriodSeparatesConvergenceFromDivergence) {
  std::mt19937_64 rng(72);
  std::uniform_real_distribution<double> u01(0, 1);
  for (int c = 0; c < 40; ++c) {
    const int n = std::uniform_int_distribution<int>(3, 8)(rng);
    std::vector<std::pair<int, int>> edges;
    for (int i = 1; i < n; ++i) edges.emplace_back(i, std::uniform_int_distribution<int>(0, i - 1)(rng));
    const auto form = c % 2 ? md::InteractionForm::centroid : md::InteractionForm::laplacian;
    const Eigen::MatrixXd L = md::interaction_matrix(md::graph_from_edges(n, edges), form);
    const double gamma = 0.3 + 2 * u01(rng);
    const auto crit = md::critical_exchange(L, gamma);
    EXPECT_NEAR(md::sampled_consensus_spectral_radius(L, gamma, crit.period), 1.0, 1e-8);
    Eigen::VectorXd p0(n), v0 = Eigen::VectorXd::Zero(n);
    for (int i = 0; i < n; ++i) p0(i) = 4 * u01(rng) - 2;
    for (double factor : {0.8, 1.25}) {
      const double h = factor * crit.period;
      const double r = md::sampled_consensus_spectral_radius(L, gamma, h);
      // Enough periods for the radius to show: r^k moves the disagreement by 1e3.
      const int periods = static_cast<int>(std::min(4000.0, std::ceil(std::log(1e3) / std::abs(std::log(r)))));
      const auto tr = md::simulate_sampled_consensus(L, gamma, h, p0, v0, periods, 40);
      const double start = (p0.array() - p0.mean()).abs().maxCoeff();
      if (factor < 1) {
        EXPECT_LT(tr.disagreement.back(), 0.05 * start) << "case " << c << " below the critical period";
      } else {
        EXPECT_GT(tr.disagreement.back(), 10 * start) << "case " << c << " above the critical period";
      }
    }
  }
}
