#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "mast/solvers/closed_form/switching_curve.hpp"
#include "mast/solvers/closed_form/time_optimal_transfer.hpp"
#include "mast/solvers/closed_form/time_optimal_transfer_per_axis.hpp"
#include "tests/support/property_cases.hpp"

namespace ms = mast::solvers;

namespace {

struct Case {
  double x0, v0, xf, vf, a;
};

// Random cases from a fixed seed: positions in [-10, 10] m, velocities in [-5, 5] m/s, bounds
// log-uniform in [0.1, 10] m/s^2.
class CaseGenerator {
 public:
  explicit CaseGenerator(unsigned seed) : rng_(seed) {}
  Case next() {
    std::uniform_real_distribution<double> x(-10, 10), v(-5, 5),
        loga(std::log(0.1), std::log(10.0));
    return {x(rng_), v(rng_), x(rng_), v(rng_), std::exp(loga(rng_))};
  }

 private:
  std::mt19937_64 rng_;
};

ms::TransferProfile solve(const Case& c) {
  return ms::time_optimal_transfer(c.x0, c.v0, c.xf, c.vf, c.a);
}

// Exact integration of a piecewise-constant input: (x, v) after time t at acceleration u.
void advance(double& x, double& v, double u, double t) {
  x += v * t + 0.5 * u * t * t;
  v += u * t;
}

void expect_lands_on_target(const Case& c, const ms::TransferProfile& p, double tol) {
  double x = c.x0, v = c.v0;
  advance(x, v, p.first_sign * c.a, p.first_arc);
  EXPECT_NEAR(v, p.peak_velocity, tol);
  advance(x, v, -p.first_sign * c.a, p.second_arc);
  EXPECT_NEAR(x, c.xf, tol) << c.x0 << " " << c.v0 << " -> " << c.xf << " " << c.vf
                            << ", a = " << c.a;
  EXPECT_NEAR(v, c.vf, tol) << c.x0 << " " << c.v0 << " -> " << c.xf << " " << c.vf
                            << ", a = " << c.a;
}

std::string validation_error(double x0, double v0, double xf, double vf, double a) {
  try {
    ms::validate_transfer_inputs(x0, v0, xf, vf, a);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(TimeOptimalClosedForm, RestToRestUnitCase) {
  const auto p = ms::time_optimal_transfer(-1, 0, 0, 0, 1);
  EXPECT_DOUBLE_EQ(p.duration, 2.0);
  EXPECT_DOUBLE_EQ(p.switch_time, 1.0);
  EXPECT_EQ(p.first_sign, 1);
  EXPECT_DOUBLE_EQ(p.first_arc, 1.0);
  EXPECT_DOUBLE_EQ(p.second_arc, 1.0);
  EXPECT_DOUBLE_EQ(p.peak_velocity, 1.0);
  EXPECT_DOUBLE_EQ(p.first_input(1.0), 1.0);
}

TEST(TimeOptimalClosedForm, HandCheckedTable) {
  struct Row {
    Case c;
    double T, t_switch;
    int sign;
    double peak;
    const char* what;
  };
  const double r2 = std::sqrt(2.0), r15 = std::sqrt(1.5), r3 = std::sqrt(3.0);
  const double r11 = std::sqrt(1.1), r95 = std::sqrt(9.5), h = std::sqrt(0.5);
  const Row rows[] = {
      {{1, 0, 0, 0, 2}, r2, r2 / 2, -1, -r2, "rest to rest, backwards, a = 2"},
      {{0, 1, 0, 0, 1}, 1 + r2, 1 + h, -1, -h, "moving away: stop, come back"},
      {{-0.5, 1, 0, 0, 1}, 1, 1, -1, 0, "on the curve: one decelerating arc"},
      {{0.5, -1, 0, 0, 1}, 1, 1, 1, 0, "on the other branch"},
      {{0, 0, 1, 1, 1}, 2 * r15 - 1, r15, 1, r15, "arrive moving: vf = 1"},
      {{0, 0, 0.5, 1, 1}, 1, 1, 1, 1, "single accelerating arc to vf = 1"},
      {{0, 2, 1.5, 1, 1}, 1, 1, -1, 1, "single decelerating arc to vf = 1"},
      {{0, 2, 1.4, 1, 1}, 2 * r11 + 3, r11 + 2, -1, -r11, "just beyond the curve: must reverse"},
      {{0, 2, 1.6, 1, 1},
       2 * std::sqrt(4.1) - 3,
       std::sqrt(4.1) - 2,
       1,
       std::sqrt(4.1),
       "just short of it"},
      {{0, 1, 2, 1, 1}, 2 * r3 - 2, r3 - 1, 1, r3, "v0 = vf != 0: faster than coasting (2 s)"},
      {{0, 0, 0, 1, 2}, (2 * h + 1) / 2, h / 2, -1, -h, "same place, leave moving: back up first"},
      {{5, -3, -1, 2, 0.5}, (2 * r95 - 1) / 0.5, (r95 - 3) / 0.5, -1, -r95, "a = 0.5, mixed signs"},
      {{3, 0, 3, 0, 1}, 0, 0, 0, 0, "at the target"},
      {{2, -1, 2, -1, 1}, 0, 0, 0, -1, "at a moving target"},
  };
  for (const Row& row : rows) {
    const auto p = solve(row.c);
    EXPECT_NEAR(p.duration, row.T, 1e-12) << row.what;
    EXPECT_NEAR(p.switch_time, row.t_switch, 1e-12) << row.what;
    EXPECT_EQ(p.first_sign, row.sign) << row.what;
    EXPECT_NEAR(p.peak_velocity, row.peak, 1e-12) << row.what;
    EXPECT_NEAR(p.first_arc + p.second_arc, p.duration, 1e-15) << row.what;
    expect_lands_on_target(row.c, p, 1e-12);
  }
}

TEST(TimeOptimalClosedForm, SingleArcSwitchTimeEqualsDuration) {
  // Start states built on the curve by integrating back from the target; rounding must not
  // turn them into the (much longer) reversing transfer.
  CaseGenerator gen(7);
  for (int i = 0; i < mast::testing::property_cases(); ++i) {
    Case c = gen.next();
    const double sigma = (i % 2) ? 1.0 : -1.0;
    const double t = 0.1 + std::abs(c.v0);
    c.v0 = c.vf - sigma * c.a * t;  // arriving with u = sigma * a for time t
    c.x0 = c.xf - c.v0 * t - 0.5 * sigma * c.a * t * t;
    const auto p = solve(c);
    EXPECT_EQ(p.first_sign, static_cast<int>(sigma));
    EXPECT_NEAR(p.duration, t, 1e-9 * (1 + t));
    EXPECT_EQ(p.switch_time, p.duration);
    EXPECT_EQ(p.second_arc, 0.0);
  }
}

TEST(TimeOptimalClosedForm, OpenLoopProfileLandsOnTarget) {
  CaseGenerator gen(11);
  for (int i = 0; i < mast::testing::property_cases(); ++i) {
    const Case c = gen.next();
    const auto p = solve(c);
    ASSERT_GE(p.first_arc, 0.0);
    ASSERT_GE(p.second_arc, 0.0);
    EXPECT_NE(p.first_sign, 0);
    expect_lands_on_target(c, p, 1e-9);
  }
}

TEST(TimeOptimalClosedForm, InvariantUnderReflection) {
  CaseGenerator gen(13);
  for (int i = 0; i < mast::testing::property_cases(); ++i) {
    const Case c = gen.next();
    const auto p = solve(c), q = solve({-c.x0, -c.v0, -c.xf, -c.vf, c.a});
    EXPECT_NEAR(q.duration, p.duration, 1e-12 * p.duration);
    EXPECT_NEAR(q.switch_time, p.switch_time, 1e-12 * p.duration);
    EXPECT_EQ(q.first_sign, -p.first_sign);
    EXPECT_NEAR(q.peak_velocity, -p.peak_velocity, 1e-12 * (1 + std::abs(p.peak_velocity)));
  }
}

TEST(TimeOptimalClosedForm, RestToRestTimeAndScaling) {
  CaseGenerator gen(17);
  for (int i = 0; i < mast::testing::property_cases(); ++i) {
    const Case c = gen.next();
    const double d = c.xf - c.x0;
    const auto p = ms::time_optimal_transfer(c.x0, 0, c.xf, 0, c.a);
    EXPECT_NEAR(p.duration, 2 * std::sqrt(std::abs(d) / c.a), 1e-12 * (1 + p.duration));
    EXPECT_NEAR(p.switch_time, p.duration / 2, 1e-12 * (1 + p.duration));
    EXPECT_EQ(p.first_sign, d > 0 ? 1 : -1);
    // T ~ sqrt(distance / a): 4x the distance doubles it, 4x the bound halves it.
    const auto far = ms::time_optimal_transfer(0, 0, 4 * d, 0, c.a);
    const auto strong = ms::time_optimal_transfer(0, 0, d, 0, 4 * c.a);
    EXPECT_NEAR(far.duration, 2 * p.duration, 1e-12 * (1 + p.duration));
    EXPECT_NEAR(strong.duration, p.duration / 2, 1e-12 * (1 + p.duration));
  }
}

TEST(TimeOptimalClosedForm, GeneralScalingAndTranslation) {
  // x -> k x, v -> sqrt(k) v, t -> sqrt(k) t maps solutions to solutions; so does a shift of x.
  CaseGenerator gen(19);
  for (int i = 0; i < mast::testing::property_cases(); ++i) {
    const Case c = gen.next();
    const auto p = solve(c);
    const double k = 2.25, sk = 1.5;
    const auto q = solve({k * c.x0, sk * c.v0, k * c.xf, sk * c.vf, c.a});
    EXPECT_NEAR(q.duration, sk * p.duration, 1e-9 * (1 + p.duration));
    const auto r = solve({c.x0 + 3.0, c.v0, c.xf + 3.0, c.vf, c.a});
    EXPECT_NEAR(r.duration, p.duration, 1e-9 * (1 + p.duration));
  }
}

TEST(TimeOptimalClosedForm, NoOtherBangBangProfileIsFaster) {
  // Every other (sign, root) candidate that is feasible takes at least as long.
  CaseGenerator gen(23);
  for (int i = 0; i < mast::testing::property_cases(); ++i) {
    const Case c = gen.next();
    const auto p = solve(c);
    const double d = c.xf - c.x0;
    for (double sigma : {1.0, -1.0}) {
      const double disc = sigma * c.a * d + 0.5 * (c.v0 * c.v0 + c.vf * c.vf);
      if (disc < 0) continue;
      for (double vp : {std::sqrt(disc), -std::sqrt(disc)}) {
        const double t1 = sigma * (vp - c.v0) / c.a, t2 = sigma * (vp - c.vf) / c.a;
        if (t1 < 0 || t2 < 0) continue;
        EXPECT_GE(t1 + t2, p.duration - 1e-9);
      }
    }
  }
}

TEST(TimeOptimalClosedForm, RemainingTimeDecreasesAtUnitRateAlongTheOptimalPath) {
  // Bellman: from the state reached at time tau on the optimal path, the optimum is T - tau.
  CaseGenerator gen(29);
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> frac(0.05, 0.95);
  for (int i = 0; i < mast::testing::property_cases(); ++i) {
    const Case c = gen.next();
    const auto p = solve(c);
    const double tau = frac(rng) * p.first_arc;
    double x = c.x0, v = c.v0;
    advance(x, v, p.first_sign * c.a, tau);
    const auto q = solve({x, v, c.xf, c.vf, c.a});
    EXPECT_NEAR(q.duration, p.duration - tau, 1e-9 * (1 + p.duration));
    EXPECT_EQ(q.first_sign, p.first_sign);
  }
}

TEST(TimeOptimalClosedForm, RemainingTimeOnTheFinalArcIsWhatIsLeftOfIt) {
  // States on the final arc lie on the switching curve up to rounding: they must get the single
  // arc, not the reversing transfer that lies just beyond a branch of a moving target's curve.
  CaseGenerator gen(43);
  std::mt19937_64 rng(47);
  std::uniform_real_distribution<double> frac(0.0, 1.0);
  for (int i = 0; i < mast::testing::property_cases(); ++i) {
    const Case c = gen.next();
    const auto p = solve(c);
    double x = c.x0, v = c.v0;
    advance(x, v, p.first_sign * c.a, p.first_arc);
    const double tau = frac(rng) * p.second_arc;
    advance(x, v, -p.first_sign * c.a, tau);
    const auto q = solve({x, v, c.xf, c.vf, c.a});
    EXPECT_NEAR(q.duration, p.second_arc - tau, 1e-9 * (1 + p.duration));
    EXPECT_EQ(q.second_arc, 0.0);
  }
}

TEST(TimeOptimalClosedForm, FeedbackLawAgreesWithTheOpenLoopFirstInput) {
  CaseGenerator gen(37);
  for (int i = 0; i < mast::testing::property_cases(); ++i) {
    const Case c = gen.next();
    EXPECT_EQ(ms::feedback_sign(c.x0, c.v0, c.xf, c.vf, c.a), solve(c).first_sign);
    EXPECT_EQ(ms::feedback_acceleration(c.x0, c.v0, c.xf, c.vf, c.a), solve(c).first_sign * c.a);
  }
}

TEST(TimeOptimalClosedForm, SwitchingFunctionReducesToThesisFormForTheOrigin) {
  CaseGenerator gen(41);
  for (int i = 0; i < mast::testing::property_cases(); ++i) {
    const Case c = gen.next();
    const double thesis = c.x0 + c.v0 * std::abs(c.v0) / (2 * c.a);  // (3.19), a = k_theta * beta
    EXPECT_NEAR(ms::switching_function(c.x0, c.v0, 0, 0, c.a), thesis,
                1e-12 * (1 + std::abs(thesis)));
    const double general =
        (c.x0 - c.xf) + (c.v0 > c.vf ? 1 : -1) * (c.v0 * c.v0 - c.vf * c.vf) / (2 * c.a);
    EXPECT_NEAR(ms::switching_function(c.x0, c.v0, c.xf, c.vf, c.a), general, 1e-9);
  }
}

TEST(TimeOptimalClosedForm, FeedbackLawCases) {
  EXPECT_EQ(ms::feedback_sign(1, 0, 0, 0, 1), -1);     // s > 0: decelerate
  EXPECT_EQ(ms::feedback_sign(-1, 0, 0, 0, 1), 1);     // s < 0
  EXPECT_EQ(ms::feedback_sign(-0.5, 1, 0, 0, 1), -1);  // on the curve: -a sign(v)
  EXPECT_EQ(ms::feedback_sign(0.5, -1, 0, 0, 1), 1);
  EXPECT_EQ(ms::feedback_sign(0, 0, 0, 0, 1), 0);     // at the target
  EXPECT_EQ(ms::feedback_sign(0, 2, 1.5, 1, 1), -1);  // on the curve of a moving target
  EXPECT_TRUE(ms::on_switching_curve(0, 2, 1.5, 1, 1));
  EXPECT_FALSE(ms::on_switching_curve(0, 2, 1.4, 1, 1));
  EXPECT_DOUBLE_EQ(ms::feedback_acceleration(2, 0, 0, 0, 0.8), -0.8);
}

TEST(TimeOptimalClosedForm, ValidationNamesTheQuantityValueAndLimit) {
  for (double a : {0.0, -1.0}) {
    const std::string msg = validation_error(-1, 0, 0, 0, a);
    EXPECT_NE(msg.find("acceleration bound a (umax)"), std::string::npos) << msg;
    EXPECT_NE(msg.find("= " + std::string(a == 0 ? "0" : "-1") + " m/s^2"), std::string::npos)
        << msg;
    EXPECT_NE(msg.find("> 0"), std::string::npos) << msg;
  }
  EXPECT_NE(validation_error(std::nan(""), 0, 0, 0, 1).find("x0 = nan"), std::string::npos);
  EXPECT_NE(validation_error(0, 0, 0, INFINITY, 1).find("vf = inf"), std::string::npos);
  EXPECT_NE(validation_error(0, 0, 0, 0, INFINITY).find("a (umax) = inf"), std::string::npos);
  EXPECT_EQ(validation_error(-1, 0, 0, 0, 1), "");
}

TEST(TimeOptimalClosedForm, PerAxisPlanarTransferTakesTheSlowerAxis) {
  const auto p = ms::time_optimal_transfer_per_axis({-1, 2}, {0, 0}, {0, 0}, {0, 0}, {1, 0.5});
  EXPECT_DOUBLE_EQ(p.axis[0].duration, 2.0);
  EXPECT_NEAR(p.axis[1].duration, 4.0, 1e-12);  // 2 sqrt(2 / 0.5)
  EXPECT_EQ(p.slowest_axis, 1);
  EXPECT_NEAR(p.duration, 4.0, 1e-12);
  EXPECT_EQ(p.axis[1].first_sign, -1);
  try {
    ms::validate_transfer_inputs_per_axis({0, 0}, {0, 0}, {1, 1}, {0, 0}, {1, -2});
    FAIL() << "negative y bound accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("y axis: "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("-2"), std::string::npos) << e.what();
  }
}
