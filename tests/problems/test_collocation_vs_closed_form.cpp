// Property test: for random transfers (x0, v0) -> (xf, vf) under |u| <= a, the minimum time found
// by collocation (an NLP solved by Ipopt, knowing nothing of the closed form) agrees with the
// closed form within 1e-3 relative, and so does the first input sign.
#include <gtest/gtest.h>

#include <random>

#include "mast/problems/time_optimal/double_integrator_collocation.hpp"
#include "mast/solvers/closed_form/time_optimal_transfer.hpp"
#include "tests/support/property_cases.hpp"

using namespace mast;

TEST(CollocationVsClosedForm, RandomTransfersAgreeWithinOnePerMille) {
  // Each case is three local NLP solves, so this test has its own, smaller case count.
  const int cases = mast::testing::property_cases("MAST_COLLOCATION_CASES", 200);
  std::mt19937_64 rng(20261213);
  std::uniform_real_distribution<double> state(-2.0, 2.0), bound(0.2, 3.0);
  const problems::CollocationGrid grid{101, problems::CollocationScheme::hermite_simpson};
  int solved = 0;
  double worst = 0;
  for (int c = 0; c < cases; ++c) {
    const double x0 = state(rng), v0 = state(rng), xf = state(rng), vf = state(rng), a = bound(rng);
    const auto exact = solvers::time_optimal_transfer(x0, v0, xf, vf, a);
    const auto num = problems::min_time_by_collocation(x0, v0, xf, vf, a, grid);
    SCOPED_TRACE("case " + std::to_string(c) + ": (" + std::to_string(x0) + ", " +
                 std::to_string(v0) + ") -> (" + std::to_string(xf) + ", " + std::to_string(vf) +
                 "), a = " + std::to_string(a));
    EXPECT_TRUE(num.result.success())
        << solvers::to_string(num.result.status) << ": " << num.result.solver_message;
    const double rel = std::abs(num.duration - exact.duration) / exact.duration;
    worst = std::max(worst, rel);
    EXPECT_LT(rel, 1e-3) << "collocation " << num.duration << " s, closed form " << exact.duration;
    // The first input is resolved only when its arc spans more than a couple of intervals.
    if (exact.first_arc > 2.0 * exact.duration / (grid.points() - 1)) {
      EXPECT_EQ(num.u_first, exact.first_sign);
    }
    ++solved;
  }
  EXPECT_EQ(solved, cases);
  std::cout << "[ info ] " << cases << " cases, worst relative time difference " << worst << "\n";
}
