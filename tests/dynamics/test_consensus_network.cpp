// The consensus law (6.1)-(6.4): Lemma 3 with errata 5 and Theorem 4 with errata 6
// (docs/errata.md) on 1,000 random connected graphs, against Eigen's eigenvalue solver and the
// matrix exponential.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <random>
#include <unsupported/Eigen/MatrixFunctions>

#include "mast/dynamics/consensus/consensus_network.hpp"
#include "mast/dynamics/graphs/random_graphs.hpp"
#include "tests/support/property_cases.hpp"

namespace md = mast::dynamics;

namespace {

// A connected random graph: a random spanning tree plus each other pair with probability q.
md::CommunicationGraph random_connected_graph(std::mt19937_64& rng, int n) {
  const double q = std::uniform_real_distribution<double>(0, 0.6)(rng);
  return md::random_connected_graph(rng, n, q);
}

// Greedy matching of two multisets of complex numbers: the largest nearest-neighbour distance.
double match_distance(std::vector<std::complex<double>> a, std::vector<std::complex<double>> b) {
  double worst = 0;
  for (const auto& x : a) {
    auto best = std::min_element(b.begin(), b.end(), [&](auto p, auto q) { return std::abs(p - x) < std::abs(q - x); });
    worst = std::max(worst, std::abs(*best - x));
    b.erase(best);
  }
  return worst;
}

std::vector<std::complex<double>> eigenvalues(const Eigen::MatrixXd& m) {
  const Eigen::VectorXcd e = m.eigenvalues();
  return {e.data(), e.data() + e.size()};
}

}  // namespace

TEST(ConsensusNetwork, Lemma3CorrectedAndTheorem4CorrectedOnRandomGraphs) {
  std::mt19937_64 rng(61);
  std::uniform_real_distribution<double> u01(0, 1);
  const int graphs = mast::testing::property_cases("MAST_CONSENSUS_GRAPHS", 1000);
  int complex_cases = 0;
  double worst_eig = 0, worst_point = 0;
  for (int g = 0; g < graphs; ++g) {
    const int n = std::uniform_int_distribution<int>(2, 12)(rng);
    const auto graph = random_connected_graph(rng, n);
    const double gamma = 0.2 + 3.0 * u01(rng);
    for (auto form : {md::InteractionForm::laplacian, md::InteractionForm::centroid}) {
      const Eigen::MatrixXd L = md::interaction_matrix(graph, form);
      const Eigen::MatrixXd a = md::consensus_closed_loop(L, gamma);
      // (6.3) with errata 5 against the eigenvalue solver.
      const auto actual = eigenvalues(a);
      const double d = match_distance(md::predicted_eigenvalues(L, gamma), actual);
      worst_eig = std::max(worst_eig, d);
      ASSERT_LT(d, 1e-7) << "graph " << g;
      // Lemma 3, corrected: one zero eigenvalue, every other with a negative real part; complex
      // ones (the thesis says "real") have real part -gamma / 2.
      int zeros = 0;
      for (const auto& l : actual) {
        if (std::abs(l) < 1e-9) {
          ++zeros;
        } else {
          EXPECT_LT(l.real(), -1e-9) << "graph " << g;
        }
        if (std::abs(l.imag()) > 1e-9) {
          EXPECT_NEAR(l.real(), -gamma / 2, 1e-7);
          ++complex_cases;
        }
      }
      EXPECT_EQ(zeros, 1) << "graph " << g;
      // The disagreement form has the same spectrum without the pair (0, -gamma).
      auto reduced = actual;
      for (const std::complex<double> drop : {std::complex<double>(0), std::complex<double>(-gamma)}) {
        auto it = std::min_element(reduced.begin(), reduced.end(),
                                   [&](auto p, auto q) { return std::abs(p - drop) < std::abs(q - drop); });
        reduced.erase(it);
      }
      EXPECT_LT(match_distance(eigenvalues(md::disagreement_closed_loop(L, gamma)), reduced), 1e-6);
      // Theorem 4, corrected: positions converge to sum w_i (p_i(0) + v_i(0) / gamma).
      Eigen::VectorXd x0(2 * n);
      for (int i = 0; i < 2 * n; ++i) x0(i) = 4 * u01(rng) - 2;
      double slowest = 1e300;
      for (const auto& l : actual)
        if (std::abs(l) >= 1e-9) slowest = std::min(slowest, -l.real());
      const double horizon = 40.0 / slowest;
      const Eigen::VectorXd x = (a * horizon).exp() * x0;
      const double point = md::consensus_point(L, x0.head(n), x0.tail(n), gamma);
      for (int i = 0; i < n; ++i) {
        worst_point = std::max(worst_point, std::abs(x(i) - point));
        ASSERT_NEAR(x(i), point, 1e-6 * (1 + std::abs(point))) << "graph " << g << " agent " << i;
        ASSERT_NEAR(x(n + i), 0.0, 1e-6) << "graph " << g;
      }
      if (form == md::InteractionForm::laplacian) {
        EXPECT_NEAR(point, x0.head(n).mean() + x0.tail(n).mean() / gamma, 1e-9);
      }
    }
  }
  EXPECT_GT(complex_cases, 0) << "errata 5 needs complex eigenvalues to be exercised";
  std::printf("[ consensus ] %d graphs x 2 forms: eigenvalues within %.1e, consensus point within %.1e; "
              "%d complex eigenvalues seen\n", graphs, worst_eig, worst_point, complex_cases);
}

TEST(ConsensusNetwork, TheThesisLiteralConsensusPointIsOffByTheNormalisation) {
  // Three agents on a path, gamma = 2: the thesis's (beta 1 1^T) p(0) + (1 1^T) v(0) is
  // 2 * 6 + 3 = 15, the limit is mean(p) + mean(v) / gamma = 2 + 0.5.
  const auto graph = md::graph_from_edges(3, {{0, 1}, {1, 2}});
  const Eigen::MatrixXd L = md::interaction_matrix(graph, md::InteractionForm::laplacian);
  const Eigen::Vector3d p(1, 2, 3), v(1, 1, 1);
  EXPECT_NEAR(md::consensus_point(L, p, v, 2.0), 2.5, 1e-12);
  const Eigen::VectorXd x0 = (Eigen::VectorXd(6) << p, v).finished();
  const Eigen::VectorXd x = (md::consensus_closed_loop(L, 2.0) * 60.0).exp() * x0;
  EXPECT_NEAR(x(0), 2.5, 1e-9);
  EXPECT_GT(std::abs(x(0) - 15.0), 10.0);
}

TEST(ConsensusNetwork, BadInputIsRejected) {
  const auto graph = md::graph_from_edges(3, {{0, 1}});  // agent 2 isolated
  const Eigen::MatrixXd L = md::interaction_matrix(graph, md::InteractionForm::laplacian);
  EXPECT_THROW(md::consensus_weights(L), std::invalid_argument);
  EXPECT_THROW(md::consensus_closed_loop(L, 0.0), std::invalid_argument);
  EXPECT_THROW(md::disagreement_closed_loop(Eigen::MatrixXd::Zero(1, 1), 1.0), std::invalid_argument);
}
