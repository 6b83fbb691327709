// The power vector and its lifts, against their defining identities at random points:
// ||x^{[N]}|| = ||x||^N, (E x)^{[N]} = E^{[N]} x^{[N]}, exp(A t)^{[N]} = exp(A^# t), and
// x^{[N]}' L x^{[N]} = 0 for every slack matrix, with the slack space of its known dimension.
#include <gtest/gtest.h>

#include <Eigen/QR>
#include <cmath>
#include <random>
#include <unsupported/Eigen/MatrixFunctions>

#include "mast/problems/dwell_time/power_vector.hpp"

namespace mp = mast::problems;

namespace {

std::uint64_t binomial(int n, int k) {
  std::uint64_t out = 1;
  for (int j = 1; j <= k; ++j) out = out * static_cast<std::uint64_t>(n - k + j) / static_cast<std::uint64_t>(j);
  return out;
}

struct Shape {
  int n, half_degree;
};
const Shape kShapes[] = {{1, 3}, {2, 1}, {2, 2}, {2, 3}, {2, 4}, {3, 2}, {3, 3}, {4, 2}};

}  // namespace

TEST(PowerVector, OrderSizeAndMultinomials) {
  const mp::PowerVector v(2, 2);
  ASSERT_EQ(v.size(), 3);
  EXPECT_EQ(v.exponents()[0], (std::vector<int>{2, 0}));
  EXPECT_EQ(v.exponents()[1], (std::vector<int>{1, 1}));
  EXPECT_EQ(v.exponents()[2], (std::vector<int>{0, 2}));
  EXPECT_EQ(v.multinomials(), (std::vector<std::uint64_t>{1, 2, 1}));
  const mp::PowerVector w(3, 4);
  EXPECT_EQ(static_cast<std::uint64_t>(w.size()), binomial(3 + 4 - 1, 4));
  EXPECT_EQ(w.multinomials()[w.index({2, 1, 1})], 12u);  // 4! / (2! 1! 1!)
  EXPECT_EQ(w.index({1, 1, 1}), -1);
  EXPECT_THROW(mp::PowerVector(0, 2), std::invalid_argument);
  EXPECT_THROW(mp::PowerVector(2, 0), std::invalid_argument);
  EXPECT_THROW(mp::PowerVector(40, 6), std::invalid_argument);  // 9,366,819 monomials
}

TEST(PowerVector, NormIsThePowerOfTheNorm) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0, 1);
  for (const auto& s : kShapes) {
    const mp::PowerVector v(s.n, s.half_degree);
    for (int rep = 0; rep < 5; ++rep) {
      Eigen::VectorXd x(s.n);
      for (int k = 0; k < s.n; ++k) x(k) = g(rng);
      EXPECT_NEAR(mp::power_of(v, x).squaredNorm(), std::pow(x.squaredNorm(), s.half_degree),
                  1e-12 * std::pow(x.squaredNorm(), s.half_degree));
    }
  }
}

TEST(PowerVector, LiftsLinearMapsAndFlows) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0, 1);
  for (const auto& s : kShapes) {
    const mp::PowerVector v(s.n, s.half_degree);
    Eigen::MatrixXd e(s.n, s.n), a(s.n, s.n);
    Eigen::VectorXd x(s.n);
    for (int i = 0; i < s.n; ++i) {
      x(i) = g(rng);
      for (int j = 0; j < s.n; ++j) {
        e(i, j) = g(rng);
        a(i, j) = 0.5 * g(rng);
      }
    }
    const Eigen::VectorXd px = mp::power_of(v, x);
    const Eigen::VectorXd lhs = mp::power_of(v, e * x);
    EXPECT_LT((lhs - mp::lift(v, e) * px).norm(), 1e-11 * (1 + lhs.norm())) << s.n << " " << s.half_degree;
    const double t = 0.7;
    const Eigen::MatrixXd lifted_exp = mp::lift(v, Eigen::MatrixXd((a * t).exp()));
    const Eigen::MatrixXd exp_of_extended = (mp::extended_matrix(v, a) * t).exp();
    EXPECT_LT((lifted_exp - exp_of_extended).norm(), 1e-10 * (1 + lifted_exp.norm())) << s.n << " " << s.half_degree;
    if (s.half_degree == 1) {
      EXPECT_LT((mp::lift(v, e) - e).norm(), 1e-14);
      EXPECT_LT((mp::extended_matrix(v, a) - a).norm(), 1e-14);
    }
  }
}

TEST(PowerVector, SlackMatricesRepresentZeroAndSpanTheirSpace) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(0, 1);
  for (const auto& s : kShapes) {
    const mp::PowerVector v(s.n, s.half_degree);
    const auto basis = mp::slack_basis(v);
    const std::uint64_t d = static_cast<std::uint64_t>(v.size());
    EXPECT_EQ(basis.size(), d * (d + 1) / 2 - binomial(s.n + 2 * s.half_degree - 1, 2 * s.half_degree))
        << s.n << " " << s.half_degree;
    if (basis.empty()) continue;
    Eigen::MatrixXd stacked(static_cast<int>(d * d), static_cast<int>(basis.size()));
    for (std::size_t k = 0; k < basis.size(); ++k) {
      stacked.col(static_cast<int>(k)) = Eigen::Map<const Eigen::VectorXd>(basis[k].data(), basis[k].size());
      for (int rep = 0; rep < 3; ++rep) {
        Eigen::VectorXd x(s.n);
        for (int i = 0; i < s.n; ++i) x(i) = g(rng);
        const Eigen::VectorXd px = mp::power_of(v, x);
        EXPECT_NEAR(px.dot(basis[k] * px), 0, 1e-12 * px.squaredNorm());
      }
      for (double c : mp::represented_coefficients<double>(v, basis[k], v.weights())) EXPECT_NEAR(c, 0, 1e-14);
    }
    EXPECT_EQ(Eigen::ColPivHouseholderQR<Eigen::MatrixXd>(stacked).rank(), static_cast<int>(basis.size()));
  }
}

TEST(PowerVector, RepresentedCoefficientsOfTheIdentityAreMultinomials) {
  // x^{[N]}' I x^{[N]} = ||x||^{2N} = sum_g C(N; g/2) x^g over even g: the coefficient of
  // x_1^2 x_2^2 for n = 2, N = 2 is 2.
  const mp::PowerVector v(2, 2);
  const auto c = mp::represented_coefficients<double>(v, Eigen::MatrixXd::Identity(3, 3), v.weights());
  ASSERT_EQ(c.size(), 5u);  // x1^4, x1^3 x2, x1^2 x2^2, x1 x2^3, x2^4
  EXPECT_NEAR(c[0], 1, 1e-15);
  EXPECT_NEAR(c[1], 0, 1e-15);
  EXPECT_NEAR(c[2], 2, 1e-14);
  EXPECT_NEAR(c[4], 1, 1e-15);
}
