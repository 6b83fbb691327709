// The consensus switching family: orthonormal disagreement coordinates reproduce the
// eigenvalues of (6.4), the 2x2 block split of Laplacian modes is exact, and the Morse bound
// computed on the blocks equals the one computed on the full matrix.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <random>

#include "mast/dynamics/graphs/random_graphs.hpp"
#include "mast/problems/dwell_time/consensus_family.hpp"
#include "mast/problems/dwell_time/morse_bound.hpp"
#include "tests/support/error_of.hpp"
#include "tests/support/property_cases.hpp"

namespace md = mast::dynamics;
namespace mp = mast::problems;

namespace {

std::vector<double> sorted_moduli(const Eigen::VectorXcd& ev) {
  std::vector<double> out;
  for (const auto& z : ev) out.push_back(std::abs(z) + 1e-3 * z.real());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

TEST(ConsensusFamily, BasisIsOrthonormalAndOrthogonalToConsensus) {
  for (int n : {2, 3, 7, 50}) {
    const Eigen::MatrixXd q = mp::disagreement_basis(n);
    EXPECT_LT((q.transpose() * q - Eigen::MatrixXd::Identity(n - 1, n - 1)).norm(), 1e-12) << n;
    EXPECT_LT((q.transpose() * Eigen::VectorXd::Ones(n)).norm(), 1e-12) << n;
  }
}

TEST(ConsensusFamily, ModesHaveTheEigenvaluesOfTheDisagreementForm) {
  std::mt19937_64 rng(4041);
  const int cases = mast::testing::property_cases("MAST_DWELL_MODES", 20);
  for (int c = 0; c < cases; ++c) {
    const int n = 2 + c % 9;
    const auto graph = md::random_connected_graph(rng, n, 0.3);
    for (auto form : {md::InteractionForm::laplacian, md::InteractionForm::centroid}) {
      const double gamma = 0.5 + c % 3;
      const auto family = mp::consensus_family({graph}, form, gamma);
      const Eigen::MatrixXd thesis = md::disagreement_closed_loop(md::interaction_matrix(graph, form), gamma);
      const auto a = sorted_moduli(family.modes[0].eigenvalues());
      const auto b = sorted_moduli(thesis.eigenvalues());
      ASSERT_EQ(a.size(), b.size());
      for (std::size_t k = 0; k < a.size(); ++k) EXPECT_NEAR(a[k], b[k], 1e-8) << "case " << c;
    }
  }
}

TEST(ConsensusFamily, LaplacianModesSplitExactlyIntoTwoByTwoBlocks) {
  std::mt19937_64 rng(4042);
  for (int c = 0; c < 10; ++c) {
    const int n = 3 + c;
    const auto family = mp::consensus_family({md::random_connected_graph(rng, n, 0.2),
                                              md::random_connected_graph(rng, n, 0.5)},
                                             md::InteractionForm::laplacian, 1.0);
    ASSERT_EQ(family.blocks.size(), 2u);
    for (int s = 0; s < 2; ++s) {
      const Eigen::MatrixXd& w = family.block_bases[s];
      const int d = static_cast<int>(w.rows());
      EXPECT_LT((w.transpose() * w - Eigen::MatrixXd::Identity(d, d)).norm(), 1e-10);
      Eigen::MatrixXd diag = Eigen::MatrixXd::Zero(d, d);
      for (int k = 0; k < d / 2; ++k) diag.block(2 * k, 2 * k, 2, 2) = family.blocks[s][k];
      EXPECT_LT((w * diag * w.transpose() - family.modes[s]).norm(), 1e-9 * family.modes[s].norm());
    }
  }
}

TEST(ConsensusFamily, BlockMorseBoundEqualsTheFullMatrixBound) {
  std::mt19937_64 rng(4043);
  for (int c = 0; c < 4; ++c) {
    const auto family = mp::consensus_family({md::random_connected_graph(rng, 3 + c % 2, 0.3)},
                                             md::InteractionForm::laplacian, 0.6 + 0.3 * c);
    const auto full = mp::morse_bound(family.modes[0]);
    const auto split = mp::morse_bound_of_blocks(family.blocks[0]);
    // Each block has its own grid, the full matrix one for the fastest rotation: the two agree to
    // the accuracy of the peak refinement and of the golden section over chi.
    EXPECT_NEAR(split.dwell_time, full.dwell_time, 1e-4 * std::max(1.0, full.dwell_time)) << "case " << c;
    EXPECT_NEAR(split.alpha, full.alpha, 1e-4) << "case " << c;
  }
}

TEST(ConsensusFamily, DisconnectedGraphIsNamed) {
  const auto split = md::graph_from_edges(4, {{0, 1}, {2, 3}});
  const auto path = md::graph_from_edges(4, {{0, 1}, {1, 2}, {2, 3}});
  const std::string m = mast::testing::error_of([&] {
    mp::consensus_family({path, split}, md::InteractionForm::laplacian, 1.0, {"path", "two pairs"});
  });
  EXPECT_NE(m.find("two pairs is not connected"), std::string::npos) << m;
  const std::string c = mast::testing::error_of([&] {
    mp::consensus_family({path, split}, md::InteractionForm::centroid, 1.0, {"path", "two pairs"});
  });
  EXPECT_NE(c.find("two pairs is not connected"), std::string::npos) << c;
  EXPECT_NE(mast::testing::error_of([&] { mp::consensus_family({path}, md::InteractionForm::laplacian, 0.0); })
                .find("damping"),
            std::string::npos);
}
