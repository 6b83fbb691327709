// The follower's open-loop minimum time against a known leader input (multi-phase collocation,
// Ipopt), checked against two independent references:
//   * the closed-form worst-case capture time of the min-max law (solvers/closed_form), for the
//     leader's worst-case input: no follower, even one that knows u_0 in advance, beats it;
//   * a semi-analytic capture time for any piecewise-constant leader: capture at T is possible
//     iff the state the follower must produce from rest lies in the double integrator's
//     reachable set at time T (closed-form boundary), and feasibility is monotone in T, so
//     bisection finds the minimum.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <ctime>
#include <iostream>
#include <random>

#include "mast/problems/consensus_tracking/follower_min_time.hpp"
#include "mast/solvers/closed_form/min_max_pursuit.hpp"
#include "mast/solvers/closed_form/time_optimal_transfer.hpp"
#include "tests/support/property_cases.hpp"
#include "tests/support/error_of.hpp"

using namespace mast;
using dynamics::PiecewiseConstantInput;

namespace {

// Leader switches sit on phase boundaries, where the optimal follower switches too, so the
// states are piecewise quadratic and Hermite-Simpson is exact on a coarse grid.
const problems::CollocationGrid kWorstCaseGrid{21, problems::CollocationScheme::hermite_simpson};
const problems::CollocationGrid kGrid{41, problems::CollocationScheme::hermite_simpson};

// Can z'' = u - u0(t), |u| <= beta, go from (z0, zdot0) to the origin at exactly T? The follower
// must produce V = int u = -zdot0 + int u0 and P = int (T - s) u ds = -z0 - zdot0 T +
// int (T - s) u0 ds. For given V the largest P puts +beta first: beta (T^2/2 - (T - V/beta)^2/4);
// the smallest is its mirror image.
bool capture_possible_at(double T, double z0, double zdot0, double beta,
                         const PiecewiseConstantInput& u0) {
  double V = -zdot0, P = -z0 - zdot0 * T;
  for (std::size_t k = 0; k < u0.values.size(); ++k) {
    const double a = k == 0 ? 0.0 : u0.switch_times[k - 1];
    const double b = k < u0.switch_times.size() ? std::min(u0.switch_times[k], T) : T;
    if (a >= T) break;
    V += u0.values[k] * (b - a);
    P += u0.values[k] * ((T - a) * (T - a) - (T - b) * (T - b)) / 2;
  }
  if (std::abs(V) > beta * T) return false;
  const double p_max = beta * (T * T / 2 - (T - V / beta) * (T - V / beta) / 4);
  const double p_min = -beta * (T * T / 2 - (T + V / beta) * (T + V / beta) / 4);
  return P >= p_min && P <= p_max;
}

// Monotone in T because a captured follower can stay captured (|u0| <= beta).
double reference_capture_time(double z0, double zdot0, double beta,
                              const PiecewiseConstantInput& u0) {
  double hi = 1e-3;
  while (!capture_possible_at(hi, z0, zdot0, beta, u0)) {
    hi *= 2;
    if (hi > 1e6) return NAN;
  }
  double lo = 0;
  for (int i = 0; i < 200 && hi - lo > 1e-13 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (capture_possible_at(mid, z0, zdot0, beta, u0) ? hi : lo) = mid;
  }
  return hi;
}

// The returned trajectory itself: starts at (z0, zdot0), ends at the origin, respects the
// follower's bound, and its time axis follows the phases.
void expect_consistent(const problems::FollowerMinTime& r, double z0, double zdot0, double beta,
                       const PiecewiseConstantInput& u0) {
  ASSERT_GT(r.t.size(), 0);
  EXPECT_NEAR(r.z(0), z0, 1e-6);
  EXPECT_NEAR(r.zdot(0), zdot0, 1e-6);
  EXPECT_NEAR(r.z(r.z.size() - 1), 0, 1e-6);
  EXPECT_NEAR(r.zdot(r.zdot.size() - 1), 0, 1e-6);
  EXPECT_DOUBLE_EQ(r.t(r.t.size() - 1), r.duration);
  for (Eigen::Index i = 0; i < r.t.size(); ++i) {
    EXPECT_LE(std::abs(r.u_follower(i)), beta * (1 + 1e-6) + 1e-8);
    EXPECT_NEAR(r.u_follower(i) - r.w(i), u0.values[r.phase(i)], 1e-12);
    if (i > 0) {
      EXPECT_GE(r.t(i), r.t(i - 1) - 1e-12);
    }
  }
}

}  // namespace

TEST(FollowerMinTime, WorstCaseLeaderInputCannotBeBeatenEvenWhenKnown) {
  // Each case is two or three local solves (about 0.2 s CPU in Release). The count is
  // MAST_FOLLOWER_CASES, else MAST_COLLOCATION_CASES (10 in the sanitizer leg), else 300.
  const int cases = mast::testing::property_cases(
      "MAST_FOLLOWER_CASES", mast::testing::property_cases("MAST_COLLOCATION_CASES", 300));
  std::mt19937_64 rng(20261214);
  std::uniform_real_distribution<double> state(-2.0, 2.0), parent(0.01, 1.0), extra(0.01, 2.0),
      margin(0.1, 2.0);
  double worst = 0, worst_reference = 0;
  int ended_after_switch = 0;
  const auto start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  for (int c = 0; c < cases; ++c) {
    solvers::PursuitLink link{1, 0, 0, 0};
    double z0 = 0, zdot0 = 0;
    do {  // the existence condition (5.8) for some radius r = |z0| + margin
      z0 = state(rng);
      zdot0 = state(rng);
      link.accel_bound_parent = parent(rng);
      link.accel_bound_follower = link.accel_bound_parent + extra(rng);
    } while (
        !solvers::check_pursuit_existence(link, z0, zdot0, std::abs(z0) + margin(rng)).holds());
    const auto exact = solvers::worst_case_capture(link, z0, zdot0);
    // The leader moves the way the follower first pushes, then reverses with it.
    const double sigma = exact.first_sign, bp = link.accel_bound_parent;
    const PiecewiseConstantInput u0{{exact.first_arc}, {sigma * bp, -sigma * bp}};
    SCOPED_TRACE("case " + std::to_string(c) + ": z0 = " + std::to_string(z0) +
                 " m, zdot0 = " + std::to_string(zdot0) + " m/s, beta_p = " + std::to_string(bp) +
                 ", beta_i = " + std::to_string(link.accel_bound_follower) + " m/s^2");
    // The semi-analytic reference agrees with the closed form to rounding.
    const double ref = reference_capture_time(z0, zdot0, link.accel_bound_follower, u0);
    worst_reference = std::max(worst_reference, std::abs(ref - exact.duration) / exact.duration);
    EXPECT_NEAR(ref, exact.duration, 1e-9 * exact.duration);

    const auto num = problems::follower_min_time_against(z0, zdot0, link.accel_bound_follower, u0,
                                                         kWorstCaseGrid);
    ASSERT_TRUE(num.result.success())
        << solvers::to_string(num.result.status) << ": " << num.result.solver_message;
    const double rel = std::abs(num.duration - exact.duration) / exact.duration;
    worst = std::max(worst, rel);
    EXPECT_LT(rel, 1e-3) << "collocation " << num.duration << " s, closed form " << exact.duration
                         << " s, end phase " << num.end_phase;
    ended_after_switch += num.end_phase == 1;
    expect_consistent(num, z0, zdot0, link.accel_bound_follower, u0);
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double cpu = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  std::cout << "[ info ] " << cases << " links, worst relative difference collocation vs "
            << "worst_case_capture " << worst << ", semi-analytic vs closed form "
            << worst_reference << "; " << ended_after_switch << " ended after the leader's "
            << "switch; " << seconds / cases << " s wall, " << cpu / cases << " s CPU per case\n";
}

TEST(FollowerMinTime, ZeroLeaderInputGivesThePlainTimeOptimalTransfer) {
  const problems::CollocationGrid grid{101, problems::CollocationScheme::hermite_simpson};
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> state(-2.0, 2.0), bound(0.2, 3.0);
  double worst = 0;
  for (int c = 0; c < 10; ++c) {
    const double z0 = state(rng), zdot0 = state(rng), beta = bound(rng);
    const auto exact = solvers::time_optimal_transfer(z0, zdot0, 0, 0, beta);
    const auto num = problems::follower_min_time_against(z0, zdot0, beta,
                                                         PiecewiseConstantInput::constant(0), grid);
    ASSERT_TRUE(num.result.success()) << solvers::to_string(num.result.status);
    EXPECT_EQ(num.end_phase, 0);
    worst = std::max(worst, std::abs(num.duration - exact.duration) / exact.duration);
    EXPECT_NEAR(num.duration, exact.duration, 1e-3 * exact.duration)
        << "case " << c << ": z0 = " << z0 << ", zdot0 = " << zdot0 << ", beta = " << beta;
    expect_consistent(num, z0, zdot0, beta, PiecewiseConstantInput::constant(0));
  }
  std::cout << "[ info ] u_0 = 0: worst relative difference to the closed form " << worst << "\n";
}

TEST(FollowerMinTime, LeaderWithSeveralSwitchesBeforeCapture) {
  // Leader inputs with 4-6 switches 0.2-0.6 s apart, starts far enough away that capture comes
  // after several of them; the reference is the semi-analytic bisection.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int many = 0;
  double worst = 0;
  const int cases = mast::testing::property_cases("MAST_FOLLOWER_SWITCH_CASES", 8);
  for (int c = 0; c < cases; ++c) {
    const double beta = 1.0 + unit(rng), bp = 0.8 * beta * unit(rng);
    PiecewiseConstantInput u0;
    const int switches = 4 + static_cast<int>(3 * unit(rng));
    double t = 0;
    for (int k = 0; k < switches; ++k) {
      t += 0.2 + 0.4 * unit(rng);
      u0.switch_times.push_back(t);
    }
    for (int k = 0; k <= switches; ++k) u0.values.push_back(bp * (2 * unit(rng) - 1));
    const double z0 = (unit(rng) < 0.5 ? -1 : 1) * (1.0 + 2.0 * unit(rng)),
                 zdot0 = 2 * unit(rng) - 1;
    const double ref = reference_capture_time(z0, zdot0, beta, u0);
    const auto num = problems::follower_min_time_against(z0, zdot0, beta, u0, kGrid);
    SCOPED_TRACE("case " + std::to_string(c) + ": z0 = " + std::to_string(z0) + ", zdot0 = " +
                 std::to_string(zdot0) + ", reference " + std::to_string(ref) + " s");
    ASSERT_TRUE(num.result.success()) << solvers::to_string(num.result.status);
    // The end phase is the one containing the reference time.
    int phase = 0;
    while (phase < switches && u0.switch_times[phase] <= ref) ++phase;
    EXPECT_EQ(num.end_phase, phase);
    many += num.end_phase >= 2;
    worst = std::max(worst, std::abs(num.duration - ref) / ref);
    EXPECT_NEAR(num.duration, ref, 1e-3 * ref);
    expect_consistent(num, z0, zdot0, beta, u0);
  }
  EXPECT_GE(many, cases / 2) << "too few cases ended after two or more switches";
  std::cout << "[ info ] several switches: worst relative difference " << worst << ", " << many
            << " of " << cases << " ended after >= 2 switches\n";
}

TEST(FollowerMinTime, BadInputsNameTheQuantityAndTheLimit) {
  const auto expect_error = [](auto&& call, const std::string& needle) {
    const std::string m = mast::testing::error_of(call);
    EXPECT_NE(m.find(needle), std::string::npos) << "expected an error mentioning '" << needle << "': " << m;
  };
  const PiecewiseConstantInput ok{{1.0}, {0.5, -0.5}};
  using problems::follower_min_time_against;
  expect_error([&] { follower_min_time_against(NAN, 0, 1, ok, kGrid); }, "z0 = nan");
  expect_error([&] { follower_min_time_against(0, INFINITY, 1, ok, kGrid); }, "must be finite");
  expect_error([&] { follower_min_time_against(1, 0, 0, ok, kGrid); }, "beta_i = 0");
  expect_error([&] { follower_min_time_against(1, 0, -2, ok, kGrid); }, "must be finite and > 0");
  // The leader may not out-accelerate the follower: it could never be held once caught.
  expect_error([&] { follower_min_time_against(1, 0, 0.4, ok, kGrid); }, "exceeds the bound 0.4");
  expect_error(
      [&] {
        follower_min_time_against(1, 0, 1, {{1.0, 0.5}, {0, 0, 0}}, kGrid);
      },
      "switch time 1 = 0.5");
  expect_error(
      [&] {
        follower_min_time_against(1, 0, 1, {{1.0}, {0}}, kGrid);
      },
      "1 values for 1 switch times");
  expect_error([&] { follower_min_time_against(1, 0, 1, ok, {2}); }, "nodes = 2 must be >= 3");
  expect_error([&] { follower_min_time_against(1, 0, 1, ok, kGrid, "no-such-solver"); },
               "no-such-solver");
}
