#pragma once
// Seeded random switched families with a nontrivial minimum dwell time, for tests, benchmarks and
// `[family] kind = "random"`: each mode is a lightly damped rotation seen through its own random
// change of coordinates, A_s = S_s R_s S_s^{-1} with R_s = [[-d, w], [-w, -d]] (d in [0.05, 0.3)
// 1/s, w in [0.5, 2.5) rad/s) plus, above two states, stable real modes with rates in [0.2, 1.2)
// 1/s, and S_s = 2 I + G (G standard normal). Different coordinates make fast switching unstable
// (the classic Geromel-Colaneri pair is of this kind), so there is a gap between the witness and
// the upper bounds to study. Gaussian random Hurwitz matrices rarely do this: most such pairs
// share a quadratic Lyapunov function.
#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <vector>

namespace mast::problems {

/// `modes` matrices of size n x n (n >= 2), drawn from rng.
std::vector<Eigen::MatrixXd> random_oscillatory_modes(std::mt19937_64& rng, int n, int modes);

}  // namespace mast::problems
