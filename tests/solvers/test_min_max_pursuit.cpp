// Min-max pursuit law (5.5)-(5.6), existence check (5.8) and worst-case link time
// (solvers/closed_form/min_max_pursuit.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include "mast/solvers/closed_form/min_max_pursuit.hpp"
#include "tests/support/property_cases.hpp"

namespace ms = mast::solvers;

namespace {

ms::PursuitLink link(double bi, double bp, int follower = 2, int parent = 1) {
  return {follower, parent, bi, bp};
}

// ---------------------------------------------------------------------------------------------
// An independent closed-loop simulation of z'' = u_i - u_p: exact parabolic arcs over chunks of
// at most kChunk seconds (the parent's input is constant on each chunk), the crossing of s_i = 0
// located by bisection (s_i is monotone along an off-curve arc under the law, whatever the
// parent does), then the final arc along the curve to the origin. On the curve every admissible
// parent leaves a relative acceleration of the law's sign and magnitude >= b = beta_i - beta_p;
// the adversarial parent leaves exactly b (a genuine arc); a helping one would push the state
// across the curve, where the law pushes it back, so the state slides along the curve with the
// Filippov equivalent acceleration b. Either way the remaining time is |zdot| / b.
// ---------------------------------------------------------------------------------------------

constexpr double kChunk = 0.05;  // s

void advance(double& z, double& zdot, double w, double t) {
  z += zdot * t + 0.5 * w * t * t;
  zdot += w * t;
}

// Parent input on a chunk starting at time t, given the follower's current input u_i.
using ParentPolicy = std::function<double(double t, double u_i)>;

struct Capture {
  double time = 0;       // s
  double z = 0, zdot = 0;  // state at the end (should be the origin)
  bool captured = false;
};

Capture simulate(const ms::PursuitLink& l, double z, double zdot, const ParentPolicy& parent) {
  const double b = l.relative_accel_bound();
  Capture c;
  double t = 0;
  for (int step = 0; step < 1'000'000; ++step) {
    if (z == 0 && zdot == 0) break;
    if (ms::on_switching_curve(z, zdot, 0, 0, b)) {
      const double w = b * ms::pursuit_feedback_sign(l, z, zdot);
      const double rest = std::abs(zdot) / b;
      advance(z, zdot, w, rest);
      t += rest;
      break;
    }
    const double u_i = ms::pursuit_acceleration(l, z, zdot);
    const double w = u_i - parent(t, u_i);
    const double s0 = ms::pursuit_switching_function(l, z, zdot);
    double z1 = z, v1 = zdot;
    advance(z1, v1, w, kChunk);
    const double s1 = ms::pursuit_switching_function(l, z1, v1);
    if ((s1 > 0) == (s0 > 0) && s1 != 0) {
      z = z1;
      zdot = v1;
      t += kChunk;
      continue;
    }
    // The arc reaches the curve inside this chunk: bisect for the crossing time.
    double lo = 0, hi = kChunk;
    for (int k = 0; k < 200 && hi - lo > 1e-16 * (t + kChunk); ++k) {
      const double mid = 0.5 * (lo + hi);
      double zm = z, vm = zdot;
      advance(zm, vm, w, mid);
      const double sm = ms::pursuit_switching_function(l, zm, vm);
      if ((sm > 0) == (s0 > 0) && sm != 0) lo = mid; else hi = mid;
    }
    advance(z, zdot, w, hi);
    t += hi;
    // Now within rounding of the curve: the final arc to the origin.
    const double w_final = b * ms::detail::sign(z);
    const double rest = std::abs(zdot) / b;
    advance(z, zdot, w_final, rest);
    t += rest;
    break;
  }
  c.time = t;
  c.z = z;
  c.zdot = zdot;
  c.captured = true;
  return c;
}

struct LinkCase {
  ms::PursuitLink l;
  double z, zdot;
};

// z in [-5, 5] m, zdot in [-3, 3] m/s, beta_p log-uniform in [0.1, 2] m/s^2, beta_i - beta_p
// log-uniform in [0.05, 3] m/s^2.
LinkCase random_case(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> zd(-5, 5), vd(-3, 3), lbp(std::log(0.1), std::log(2.0)),
      lb(std::log(0.05), std::log(3.0));
  const double bp = std::exp(lbp(rng));
  const double bi = bp + std::exp(lb(rng));
  const double z = zd(rng), zdot = vd(rng);
  return {link(bi, bp), z, zdot};
}

}  // namespace

// --- the law on hand cases --------------------------------------------------------------------

TEST(MinMaxPursuit, SwitchingFunctionHandCases) {
  const auto l = link(3, 1);  // b = 2 m/s^2
  EXPECT_DOUBLE_EQ(ms::pursuit_switching_function(l, 1, 0), 1);
  EXPECT_DOUBLE_EQ(ms::pursuit_switching_function(l, 0, 2), 1);    // 2*2 / 4
  EXPECT_DOUBLE_EQ(ms::pursuit_switching_function(l, 0, -2), -1);
  EXPECT_DOUBLE_EQ(ms::pursuit_switching_function(l, 1, -2), 0);    // on the curve
  // Errata 1 (docs/errata.md): zdot*|zdot|, not zdot*|z| (which would give
  // 0.5 - 2*0.5/4 = 0.25).
  EXPECT_DOUBLE_EQ(ms::pursuit_switching_function(l, 0.5, -2), -0.5);
  EXPECT_DOUBLE_EQ(ms::pursuit_switching_function(l, 0, 0), 0);
}

TEST(MinMaxPursuit, FeedbackLawHandCases) {
  const auto l = link(3, 1);
  EXPECT_DOUBLE_EQ(ms::pursuit_acceleration(l, 1, 1), -3);     // s > 0
  EXPECT_DOUBLE_EQ(ms::pursuit_acceleration(l, -1, 1), 3);     // s = -0.75 < 0
  EXPECT_DOUBLE_EQ(ms::pursuit_acceleration(l, 0.5, -2), 3);   // s < 0
  EXPECT_DOUBLE_EQ(ms::pursuit_acceleration(l, 1, -2), 3);     // on the curve: +beta_i sign(z)
  EXPECT_DOUBLE_EQ(ms::pursuit_acceleration(l, -1, 2), -3);    // on the curve, other branch
  EXPECT_DOUBLE_EQ(ms::pursuit_acceleration(l, 0, 0), 0);      // at the parent
  EXPECT_EQ(ms::pursuit_feedback_sign(l, 2, 0), -1);
  EXPECT_EQ(ms::pursuit_feedback_sign(l, -2, 0), 1);
  EXPECT_EQ(ms::pursuit_feedback_sign(l, 0, 1e-3), -1);
}

// --- existence (5.8) -------------------------------------------------------------------------

TEST(MinMaxPursuit, ExistenceHoldsAndFailsWithSmallestBound) {
  // beta_p = 1, r = 2, z0 = 1, zdot0 = 2: infimum = 1 + 4 / (2 * 1) = 3 m/s^2.
  const auto at = ms::check_pursuit_existence(link(3, 1, 7, 3), 1, 2, 2);
  EXPECT_FALSE(at.holds());  // strict: beta_i = infimum is not admissible
  EXPECT_EQ(at.status, ms::PursuitExistence::bound_too_small);
  EXPECT_DOUBLE_EQ(at.min_accel_bound_follower, 3);
  EXPECT_DOUBLE_EQ(at.range_margin, 1);
  EXPECT_NE(at.message.find("follower 7"), std::string::npos) << at.message;
  EXPECT_NE(at.message.find("parent 3"), std::string::npos) << at.message;
  EXPECT_NE(at.message.find("strictly"), std::string::npos) << at.message;

  const auto low = ms::check_pursuit_existence(link(2, 1), -1, -2, 2);
  EXPECT_EQ(low.status, ms::PursuitExistence::bound_too_small);
  EXPECT_DOUBLE_EQ(low.min_accel_bound_follower, 3);

  const auto ok = ms::check_pursuit_existence(link(3.0001, 1), 1, 2, 2);
  EXPECT_TRUE(ok.holds()) << ok.message;
  EXPECT_DOUBLE_EQ(ok.min_accel_bound_follower, 3);

  // At rest inside range: any beta_i > beta_p.
  const auto rest = ms::check_pursuit_existence(link(1.5, 1), 0.3, 0, 1);
  EXPECT_TRUE(rest.holds());
  EXPECT_DOUBLE_EQ(rest.min_accel_bound_follower, 1);
}

TEST(MinMaxPursuit, ExistenceFailsOutsideRange) {
  for (double z0 : {2.0, -2.0, 2.5, -7.0}) {
    const auto c = ms::check_pursuit_existence(link(100, 1, 4, 0), z0, 0, 2);
    EXPECT_FALSE(c.holds());
    EXPECT_EQ(c.status, ms::PursuitExistence::outside_range) << z0;
    EXPECT_TRUE(std::isinf(c.min_accel_bound_follower));
    EXPECT_LE(c.range_margin, 0);
    EXPECT_NE(c.message.find("r - |z(0)| > 0"), std::string::npos) << c.message;
    EXPECT_NE(c.message.find("follower 4"), std::string::npos) << c.message;
  }
  EXPECT_STREQ(ms::to_string(ms::PursuitExistence::outside_range), "outside_range");
}

// --- validation ------------------------------------------------------------------------------

TEST(MinMaxPursuit, BadInputNamesAgentsAndValues) {
  auto expect_throw = [](const std::function<void()>& f, const std::string& needle) {
    try {
      f();
      ADD_FAILURE() << "no exception, expected one mentioning " << needle;
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("follower 7"), std::string::npos) << what;
      EXPECT_NE(what.find("parent 3"), std::string::npos) << what;
      EXPECT_NE(what.find(needle), std::string::npos) << what;
    }
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  expect_throw([] { ms::validate_pursuit_link(link(1, 1, 7, 3)); }, "must exceed");
  expect_throw([] { ms::validate_pursuit_link(link(0.5, 1, 7, 3)); }, "0.5");
  expect_throw([&] { ms::validate_pursuit_link(link(nan, 1, 7, 3)); }, "beta_i");
  expect_throw([&] { ms::validate_pursuit_link(link(inf, 1, 7, 3)); }, "beta_i");
  expect_throw([] { ms::validate_pursuit_link(link(2, 0, 7, 3)); }, "beta_p = 0");
  expect_throw([] { ms::validate_pursuit_link(link(2, -1, 7, 3)); }, "beta_p = -1");
  expect_throw([] { ms::validate_pursuit_link(link(-2, -3, 7, 3)); }, "beta_i = -2");
  expect_throw([] { (void)ms::check_pursuit_existence(link(2, 1, 7, 3), 0, 0, 0); }, "r = 0");
  expect_throw([] { (void)ms::check_pursuit_existence(link(2, 1, 7, 3), 0, 0, -1); }, "r = -1");
  expect_throw([&] { (void)ms::check_pursuit_existence(link(2, 1, 7, 3), 0, 0, inf); }, "r = inf");
  expect_throw([&] { (void)ms::check_pursuit_existence(link(2, 1, 7, 3), nan, 0, 1); }, "z =");
  expect_throw([] { (void)ms::check_pursuit_existence(link(1, 2, 7, 3), 0, 0, 1); }, "beta_i");
  expect_throw([] { (void)ms::worst_case_capture(link(1, 1, 7, 3), 1, 0); }, "must exceed");
  expect_throw([&] { (void)ms::worst_case_capture(link(2, 1, 7, 3), 1, inf); }, "zdot");
  EXPECT_NO_THROW(ms::validate_pursuit_link(link(2, 1, 7, 3)));
}

// --- worst-case capture time -----------------------------------------------------------------

TEST(MinMaxPursuit, WorstCaseTimeHandCase) {
  // b = 2, from rest at z = 1: T = 2 sqrt(z / b) = 2 sqrt(0.5).
  EXPECT_NEAR(ms::worst_case_capture(link(3, 1), 1, 0).duration, 2 * std::sqrt(0.5), 1e-14);
  // On the curve: one arc of |zdot| / b.
  EXPECT_NEAR(ms::worst_case_capture(link(3, 1), 1, -2).duration, 1, 1e-14);
  EXPECT_EQ(ms::worst_case_capture(link(3, 1), 0, 0).duration, 0);
}

TEST(MinMaxPursuit, WorstCaseTimeEqualsAdversarialSimulation) {
  // The adversarial parent runs away the way the follower accelerates: u_p = +beta_p sign(u_i),
  // so the disturbance -u_p opposes the follower's input and w = (beta_i - beta_p) sign(u_i).
  std::mt19937_64 rng(20261213);
  const int n = mast::testing::property_cases();
  for (int k = 0; k < n; ++k) {
    const auto c = random_case(rng);
    const double bp = c.l.accel_bound_parent;
    const auto adversary = [bp](double, double u_i) { return bp * ms::detail::sign(u_i); };
    const double worst = ms::worst_case_capture(c.l, c.z, c.zdot).duration;
    const auto sim = simulate(c.l, c.z, c.zdot, adversary);
    ASSERT_TRUE(sim.captured);
    EXPECT_NEAR(sim.time, worst, 1e-6 * std::max(worst, 1e-3))
        << "case " << k << ": z = " << c.z << ", zdot = " << c.zdot
        << ", beta_i = " << c.l.accel_bound_follower << ", beta_p = " << bp;
    const double scale = std::abs(c.z) + c.zdot * c.zdot / c.l.relative_accel_bound() + 1;
    EXPECT_NEAR(sim.z, 0, 1e-9 * scale) << "case " << k;
    EXPECT_NEAR(sim.zdot, 0, 1e-9 * (std::abs(c.zdot) + 1)) << "case " << k;
  }
}

TEST(MinMaxPursuit, NonAdversarialParentNeverCapturesLater) {
  std::mt19937_64 rng(7331);
  const int n = mast::testing::property_cases();
  int strictly_earlier = 0;
  for (int k = 0; k < n; ++k) {
    const auto c = random_case(rng);
    const double bp = c.l.accel_bound_parent;
    const double worst = ms::worst_case_capture(c.l, c.z, c.zdot).duration;
    const double tol = 1e-9 * std::max(worst, 1.0);

    const auto still = [](double, double) { return 0.0; };
    const auto sim0 = simulate(c.l, c.z, c.zdot, still);
    EXPECT_LE(sim0.time, worst + tol) << "u_p = 0, case " << k;

    // u_p = -beta_p sign(u_i): the parent moves towards the follower (relative bound
    // beta_i + beta_p off the curve): never later.
    const auto helper = [bp](double, double u_i) { return -bp * ms::detail::sign(u_i); };
    const auto simh = simulate(c.l, c.z, c.zdot, helper);
    EXPECT_LE(simh.time, worst + tol) << "helping parent, case " << k;

    // Random piecewise-constant parent input on the chunk grid, |u_p| <= beta_p.
    std::mt19937_64 prng(1000 + k);
    std::uniform_real_distribution<double> up(-bp, bp);
    const auto random_parent = [&](double, double) { return up(prng); };
    const auto simr = simulate(c.l, c.z, c.zdot, random_parent);
    EXPECT_LE(simr.time, worst + tol) << "random parent, case " << k;
    const double scale = std::abs(c.z) + c.zdot * c.zdot / c.l.relative_accel_bound() + 1;
    EXPECT_NEAR(simr.z, 0, 1e-9 * scale) << "random parent, case " << k;

    if (simr.time < worst - 1e-6 * worst) ++strictly_earlier;
  }
  // Away from the curve a random parent helps a little almost always.
  EXPECT_GT(strictly_earlier, n / 2);
}
