#include <gtest/gtest.h>

#include <cmath>

#include "mast/dynamics/integrators/root_finding.hpp"

namespace md = mast::dynamics;

TEST(BrentRoot, FindsSmoothRootToTolerance) {
  auto f = [](double x) { return std::cos(x) - x; };
  const double r = md::brent_root(f, 0.0, 1.0, f(0.0), f(1.0), 1e-14);
  EXPECT_NEAR(r, 0.7390851332151607, 1e-13);
}

TEST(BrentRoot, HandlesKinksAndFlatSides) {
  auto kink = [](double x) { return std::abs(x - 0.3) - 0.1; };  // roots 0.2 and 0.4
  const double r = md::brent_root(kink, 0.3, 1.0, kink(0.3), kink(1.0), 1e-13);
  EXPECT_NEAR(r, 0.4, 1e-12);
  int calls = 0;
  auto cubic = [&](double x) {
    ++calls;
    return (x - 1.0 / 3.0) * (x - 1.0 / 3.0) * (x - 1.0 / 3.0);
  };
  const double c = md::brent_root(cubic, -2.0, 3.0, cubic(-2.0), cubic(3.0), 1e-12);
  EXPECT_NEAR(c, 1.0 / 3.0, 1e-11);
  EXPECT_LT(calls, 150);  // a triple root: Brent falls back towards bisection
}

TEST(BrentRoot, ReturnsAnEndpointThatIsARoot) {
  auto f = [](double x) { return x - 2.0; };
  EXPECT_EQ(md::brent_root(f, 2.0, 3.0, 0.0, 1.0, 1e-12), 2.0);
}

TEST(BrentRoot, RejectsAMissingBracket) {
  auto f = [](double x) { return x * x + 1; };
  EXPECT_THROW(md::brent_root(f, -1.0, 1.0, 2.0, 2.0, 1e-12), std::invalid_argument);
}
