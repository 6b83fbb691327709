// The Lyapunov equation solver against its definition and the Kronecker form, and the Lyapunov
// bound it gives above the SDP size against the Morse bound it can never beat.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "mast/problems/dwell_time/lyapunov_bound.hpp"
#include "mast/problems/dwell_time/lyapunov_equation.hpp"
#include "mast/problems/dwell_time/morse_bound.hpp"
#include "mast/problems/dwell_time/random_family.hpp"

namespace mp = mast::problems;

TEST(LyapunovEquation, SolvesItsDefinitionAndMatchesTheKroneckerForm) {
  std::mt19937_64 rng(8);
  for (int n : {1, 2, 5, 12, 40}) {
    const Eigen::MatrixXd a = mp::random_oscillatory_modes(rng, std::max(n, 2), 1)[0].topLeftCorner(n, n) -
                              (n == 1 ? 1.0 : 0.0) * Eigen::MatrixXd::Identity(n, n);
    if (!(mp::spectral_abscissa(a) < 0)) continue;
    Eigen::MatrixXd q = Eigen::MatrixXd::Random(n, n);
    q = q * q.transpose() + Eigen::MatrixXd::Identity(n, n);
    const Eigen::MatrixXd p = mp::solve_lyapunov_equation(a, q);
    const Eigen::MatrixXd residual = a.transpose() * p + p * a + q;
    EXPECT_LT(residual.norm(), 1e-10 * (1 + q.norm()) * (1 + p.norm())) << "n = " << n;
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(p).eigenvalues()(0), 0) << "n = " << n;
    if (n <= 12) {
      // (I kron A' + A' kron I) vec P = -vec Q.
      const Eigen::MatrixXd id = Eigen::MatrixXd::Identity(n, n);
      Eigen::MatrixXd k(n * n, n * n);
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
          k.block(i * n, j * n, n, n) = (i == j ? Eigen::MatrixXd(a.transpose()) : Eigen::MatrixXd::Zero(n, n)) + a(j, i) * id;
      const Eigen::VectorXd vq = Eigen::Map<const Eigen::VectorXd>(q.data(), n * n);
      const Eigen::VectorXd vp = k.fullPivLu().solve(-vq);
      EXPECT_LT((Eigen::Map<const Eigen::MatrixXd>(vp.data(), n, n) - p).norm(), 1e-9 * (1 + p.norm())) << "n = " << n;
    }
  }
  EXPECT_THROW(mp::solve_lyapunov_equation(Eigen::MatrixXd::Identity(2, 3), Eigen::MatrixXd::Identity(2, 2)),
               std::invalid_argument);
}

TEST(LyapunovEquation, LyapunovBoundAboveTheSdpSizeIsValidAndNeverBelowMorse) {
  // Any P certifying decay chi bounds ||exp(A t)|| from above, so its alpha / chi can never fall
  // below the Morse bound (the exact transient norm); with the SDP the bound is tighter.
  std::mt19937_64 rng(9);
  for (int n : {3, 6}) {
    const Eigen::MatrixXd a = mp::random_oscillatory_modes(rng, n, 1)[0];
    const double morse = mp::morse_bound(a).dwell_time;
    const auto by_equation = mp::lyapunov_bound(a, "mode", 0);  // every size above the SDP's
    const auto by_sdp = mp::lyapunov_bound(a, "mode", 12);
    EXPECT_GE(by_equation.dwell_time, morse * (1 - 1e-4)) << "n = " << n;
    EXPECT_GE(by_equation.dwell_time, by_sdp.dwell_time * (1 - 1e-4)) << "n = " << n;
    EXPECT_GE(by_sdp.dwell_time, morse * (1 - 1e-4)) << "n = " << n;
  }
}
