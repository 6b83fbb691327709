#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "mast/problems/time_optimal/feedback_simulation.hpp"
#include "mast/problems/time_optimal/sampled_feedback_simulation.hpp"
#include "mast/solvers/closed_form/time_optimal_transfer.hpp"
#include "tests/support/property_cases.hpp"

namespace mp = mast::problems;
namespace ms = mast::solvers;

namespace {

mp::AxisTransfer rest_to_origin(double x0, double a_law, double a_plant) {
  return {x0, 0, 0, 0, a_law, a_plant};
}

std::string error_of(const mp::AxisTransfer& p, const mp::FeedbackSimulationOptions& o = {}) {
  try {
    mp::simulate_time_optimal_feedback(p, o);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(TimeOptimalFeedback, TunedLawSwitchesOnceAndArrivesAtTheClosedFormTime) {
  for (double x0 : {-1.0, 1.0}) {  // both directions of the thesis's tuning runs
    const auto r = mp::simulate_time_optimal_feedback(rest_to_origin(x0, 1, 1));
    EXPECT_EQ(r.ending, mp::FeedbackEnding::reached_target) << r.message;
    EXPECT_EQ(r.switch_count, 1);
    ASSERT_EQ(r.switches.size(), 1u);
    EXPECT_NEAR(r.switches[0].t, 1.0, 1e-9);
    EXPECT_EQ(r.switches[0].from, x0 < 0 ? 1 : -1);
    EXPECT_EQ(r.switches[0].to, x0 < 0 ? -1 : 1);
    EXPECT_NEAR(r.final_time, 2.0, 1e-9);
    EXPECT_LT(r.position_error, 1e-9);
    EXPECT_LT(r.velocity_error, 1e-9);
    EXPECT_EQ(r.sliding_time, 0.0);
  }
}

TEST(TimeOptimalFeedback, SamplesFollowTheExactBangBangTrajectory) {
  mp::FeedbackSimulationOptions o;
  o.sample_interval = 0.01;
  const auto r = mp::simulate_time_optimal_feedback(rest_to_origin(-1, 1, 1), o);
  ASSERT_EQ(r.t.size(), 201u);  // 0, 0.01, ..., 2.00
  for (std::size_t k = 0; k < r.t.size(); ++k) {
    const double t = r.t[k];
    EXPECT_NEAR(t, 0.01 * k, 1e-12);
    const double x = t <= 1 ? -1 + 0.5 * t * t : -0.5 + (t - 1) - 0.5 * (t - 1) * (t - 1);
    const double v = t <= 1 ? t : 2 - t;
    EXPECT_NEAR(r.x[k], x, 1e-12) << "t = " << t;
    EXPECT_NEAR(r.v[k], v, 1e-12) << "t = " << t;
    if (std::abs(t - 1) > 1e-9) {
      EXPECT_EQ(r.u[k], t < 1 ? 1.0 : -1.0) << "t = " << t;
    }
    EXPECT_NEAR(r.s[k], x + v * std::abs(v) / 2, 1e-12);
  }
}

TEST(TimeOptimalFeedback, ClosedLoopMatchesClosedFormOnRandomTransfers) {
  std::mt19937_64 rng(20190);
  std::uniform_real_distribution<double> x(-10, 10), v(-5, 5), loga(std::log(0.1), std::log(10.0));
  const int n = mast::testing::property_cases();
  for (int i = 0; i < n; ++i) {
    const double a = std::exp(loga(rng));
    const mp::AxisTransfer p{x(rng), v(rng), x(rng), v(rng), a, a};
    const auto cf = ms::time_optimal_transfer(p.x0, p.v0, p.xf, p.vf, a);
    mp::FeedbackSimulationOptions o;
    o.t_max = cf.duration + 10;
    o.sample_interval = 0.05;
    const auto r = mp::simulate_time_optimal_feedback(p, o);
    const std::string what = "case " + std::to_string(i) + ": " + r.message;
    ASSERT_EQ(r.ending, mp::FeedbackEnding::reached_target) << what;
    EXPECT_NEAR(r.final_time, cf.duration, 1e-6) << what;
    EXPECT_LT(r.position_error, 1e-6) << what;
    EXPECT_LT(r.velocity_error, 1e-6) << what;
    ASSERT_EQ(r.switch_count, cf.second_arc > 0 ? 1 : 0) << what;
    if (r.switch_count == 1) {
      EXPECT_NEAR(r.switches[0].t, cf.switch_time, 1e-6) << what;
      EXPECT_EQ(r.switches[0].from, cf.first_sign) << what;
      EXPECT_NEAR(r.switches[0].v, cf.peak_velocity, 1e-6) << what;
    }
  }
}

TEST(TimeOptimalFeedback, WeakerPlantOvershootsAndSwitchesRepeatedly) {
  // a_plant < a_law: each overshoot returns to the law's curve with speed scaled by
  // q = sqrt((a_law - a_plant) / (a_law + a_plant)), so the switch intervals shrink by q (Zeno).
  const double a_law = 1.0, a_plant = 0.8;
  const auto r = mp::simulate_time_optimal_feedback(rest_to_origin(-1, a_law, a_plant));
  EXPECT_EQ(r.ending, mp::FeedbackEnding::within_tolerance) << r.message;
  EXPECT_GT(r.switch_count, 1);
  ASSERT_GE(r.switches.size(), 4u);
  const double v1 = std::sqrt(1.0 / (0.5 / a_plant + 0.5 / a_law));
  EXPECT_NEAR(r.switches[0].t, v1 / a_plant, 1e-9);
  const double q = std::sqrt((a_law - a_plant) / (a_law + a_plant));
  for (std::size_t k = 2; k < r.switches.size(); ++k) {
    const double ratio =
        (r.switches[k].t - r.switches[k - 1].t) / (r.switches[k - 1].t - r.switches[k - 2].t);
    EXPECT_NEAR(ratio, q, 1e-6) << "switch " << k;
    EXPECT_EQ(r.switches[k].from, -r.switches[k - 1].from);
  }
  // The switches accumulate at t* = t1 + (t2 - t1) / (1 - q); the run ends just before.
  const double t_star = r.switches[0].t + (r.switches[1].t - r.switches[0].t) / (1 - q);
  EXPECT_NEAR(r.final_time, t_star, 1e-5);
  EXPECT_LE(r.position_error, 1e-6 * (1 + 1e-9));  // the ball's edge, up to the event tolerance
  EXPECT_LE(r.velocity_error, 1e-6 * (1 + 1e-9));
}

TEST(TimeOptimalFeedback, MistunedRandomTransfersEndCleanly) {
  // Any mistuning ratio in [0.5, 2]: the run ends with a stated reason, never by a failure, and
  // the reported errors agree with that reason. Towards a resting target the law converges.
  std::mt19937_64 rng(1375);
  std::uniform_real_distribution<double> x(-10, 10), v(-5, 5), loga(std::log(0.1), std::log(10.0)),
      logr(std::log(0.5), std::log(2.0));
  const int n = mast::testing::property_cases();
  for (int i = 0; i < n; ++i) {
    const double a = std::exp(loga(rng)), rho = std::exp(logr(rng));
    const bool resting = i % 2 == 0;
    const mp::AxisTransfer p{x(rng), v(rng), x(rng), resting ? 0.0 : v(rng), a, a * rho};
    // Time scale of the transfer with the weaker bound; Zeno overshoots add a geometric series.
    const double T =
        ms::time_optimal_transfer(p.x0, p.v0, p.xf, p.vf, std::min(a, a * rho)).duration;
    mp::FeedbackSimulationOptions o;
    o.t_max = 20 * T + 10;
    o.sample_interval = o.t_max / 100;
    const auto r = mp::simulate_time_optimal_feedback(p, o);
    const std::string what = "case " + std::to_string(i) + ": " + r.message;
    ASSERT_NE(r.ending, mp::FeedbackEnding::integration_failure) << what;
    if (resting) {
      EXPECT_NE(r.ending, mp::FeedbackEnding::t_max) << what;
    }
    if (r.ending == mp::FeedbackEnding::reached_target) {
      EXPECT_LT(r.position_error, 1e-6) << what;
      EXPECT_LT(r.velocity_error, 1e-6) << what;
    }
    if (r.ending == mp::FeedbackEnding::within_tolerance) {
      EXPECT_LE(r.position_error, o.position_tolerance * (1 + 1e-6)) << what;
      EXPECT_LE(r.velocity_error, o.velocity_tolerance * (1 + 1e-6)) << what;
    }
    if (r.sliding_time > 0) {
      EXPECT_GT(rho, 1.0) << what;  // chattering needs a stronger plant
    }
    EXPECT_LE(r.switch_count, o.max_switches);
    EXPECT_EQ(r.switches.size(), static_cast<std::size_t>(r.switch_count));
    for (std::size_t k = 1; k < r.switches.size(); ++k)
      EXPECT_GE(r.switches[k].t, r.switches[k - 1].t);
  }
}

TEST(TimeOptimalFeedback, SwitchCapEndsZenoChatteringCleanly) {
  mp::FeedbackSimulationOptions o;
  o.max_switches = 3;
  o.position_tolerance = 0;  // no ball: only the cap can stop it
  const auto r = mp::simulate_time_optimal_feedback(rest_to_origin(-1, 1.0, 0.8), o);
  EXPECT_EQ(r.ending, mp::FeedbackEnding::switch_cap) << r.message;
  EXPECT_EQ(r.switch_count, 3);
  EXPECT_GT(r.position_error + r.velocity_error, 1e-6);
  EXPECT_NE(r.message.find("switch_cap"), std::string::npos);
}

TEST(TimeOptimalFeedback, StrongerPlantChattersAlongTheLawsCurve) {
  // a_plant > a_law: the law chatters on its curve; the simulation slides along it with the
  // equivalent input a_law and reports the sliding time. Arrival: v1 / a_plant + v1 / a_law.
  const double a_law = 1.0, a_plant = 1.25;
  const auto r = mp::simulate_time_optimal_feedback(rest_to_origin(-1, a_law, a_plant));
  EXPECT_EQ(r.ending, mp::FeedbackEnding::reached_target) << r.message;
  const double v1 = std::sqrt(1.0 / (0.5 / a_plant + 0.5 / a_law));
  EXPECT_NEAR(r.sliding_time, v1 / a_law, 1e-9);
  EXPECT_NEAR(r.final_time, v1 / a_plant + v1 / a_law, 1e-9);
  EXPECT_GT(r.final_time, ms::time_optimal_transfer(-1, 0, 0, 0, a_plant).duration);
  EXPECT_NE(r.message.find("chattering"), std::string::npos);
}

TEST(TimeOptimalFeedback, MistunedLawSwitchesMoreThanOnceTunedExactlyOnce) {
  // The thesis's tuning criterion, in the sampled loop that a real quadrotor runs (100 Hz).
  auto switches = [](double a_law, double a_plant) {
    return mp::simulate_sampled_time_optimal_feedback<1>({rest_to_origin(-1, a_law, a_plant)})[0];
  };
  const auto tuned = switches(1.0, 1.0), weak = switches(1.0, 0.8), strong = switches(1.0, 1.25);
  EXPECT_EQ(tuned.switch_count, 1) << tuned.message;
  EXPECT_GT(weak.switch_count, 1) << weak.message;
  EXPECT_GT(strong.switch_count, 5) << strong.message;  // chatter at the loop rate
  for (const auto* r : {&tuned, &weak, &strong})
    EXPECT_EQ(r->ending, mp::FeedbackEnding::within_tolerance) << r->message;
  // Event mode: more than one switch for the weaker plant, exactly one tuned.
  EXPECT_GT(mp::simulate_time_optimal_feedback(rest_to_origin(-1, 1.0, 0.8)).switch_count, 1);
  EXPECT_EQ(mp::simulate_time_optimal_feedback(rest_to_origin(-1, 1.0, 1.0)).switch_count, 1);
}

TEST(TimeOptimalFeedback, SampledLoopArrivesNearTheContinuousTime) {
  mp::SampledFeedbackOptions o;
  o.control_period = 0.01;
  const auto r = mp::simulate_sampled_time_optimal_feedback<1>({rest_to_origin(-1, 1, 1)}, o)[0];
  ASSERT_EQ(r.ending, mp::FeedbackEnding::within_tolerance) << r.message;
  EXPECT_NEAR(r.final_time, 2.0, 0.1);
  EXPECT_LE(r.position_error, o.position_tolerance);
  EXPECT_LE(r.velocity_error, o.velocity_tolerance);
  // Zero-order hold: the command is constant between samples, and the first switch comes at the
  // first sample after the continuous switch time.
  ASSERT_FALSE(r.switches.empty());
  EXPECT_GE(r.switches[0].t, 1.0 - 1e-12);
  EXPECT_LT(r.switches[0].t, 1.0 + o.control_period + 1e-12);
  for (std::size_t k = 1; k < r.t.size(); ++k) EXPECT_NEAR(r.t[k] - r.t[k - 1], 0.01, 1e-12);
}

TEST(TimeOptimalFeedback, TMaxStopsTheRunAtTheRightState) {
  mp::FeedbackSimulationOptions o;
  o.t_max = 1.5;
  const auto r = mp::simulate_time_optimal_feedback(rest_to_origin(-1, 1, 1), o);
  EXPECT_EQ(r.ending, mp::FeedbackEnding::t_max);
  EXPECT_DOUBLE_EQ(r.final_time, 1.5);
  EXPECT_NEAR(r.final_position, -0.5 + 0.5 - 0.125, 1e-12);
  EXPECT_NEAR(r.final_velocity, 0.5, 1e-12);
}

TEST(TimeOptimalFeedback, StartOnTheCurveNeedsNoSwitch) {
  const auto r = mp::simulate_time_optimal_feedback({0, 2, 1.5, 1, 1, 1});
  EXPECT_EQ(r.ending, mp::FeedbackEnding::reached_target) << r.message;
  EXPECT_EQ(r.switch_count, 0);
  EXPECT_NEAR(r.final_time, 1.0, 1e-9);
  const auto at = mp::simulate_time_optimal_feedback({2, -1, 2, -1, 1, 1});
  EXPECT_EQ(at.ending, mp::FeedbackEnding::reached_target);
  EXPECT_EQ(at.final_time, 0.0);
}

TEST(TimeOptimalFeedback, PerAxisPlanarTransferToTheOrigin) {
  const std::array<mp::AxisTransfer, 2> axes{rest_to_origin(-1, 1, 1), rest_to_origin(2, 0.5, 0.5)};
  const auto r = mp::simulate_time_optimal_feedback_per_axis(axes);
  EXPECT_NEAR(r.final_time, 4.0, 1e-9);
  EXPECT_NEAR(r.axis[0].final_time, 2.0, 1e-9);
  EXPECT_NEAR(r.axis[1].final_time, 4.0, 1e-9);
  for (const auto& a : r.axis) {
    EXPECT_EQ(a.ending, mp::FeedbackEnding::reached_target);
    EXPECT_EQ(a.switch_count, 1);
  }
  ASSERT_EQ(r.axis[0].t.size(), r.axis[1].t.size());
  for (std::size_t k = 0; k < r.axis[0].t.size(); ++k) {
    EXPECT_EQ(r.axis[0].t[k], r.axis[1].t[k]);
    if (r.axis[0].t[k] > 2.0 + 1e-9) {  // x arrived: it coasts at rest
      EXPECT_NEAR(r.axis[0].x[k], 0.0, 1e-9);
      EXPECT_EQ(r.axis[0].u[k], 0.0);
    }
  }
  const auto sampled = mp::simulate_sampled_time_optimal_feedback<2>(axes);
  EXPECT_NEAR(sampled[0].final_time, 2.0, 0.1);
  EXPECT_NEAR(sampled[1].final_time, 4.0, 0.1);
  EXPECT_EQ(sampled[0].t.size(), sampled[1].t.size());
}

TEST(TimeOptimalFeedback, ValidationNamesTheQuantityAndValue) {
  EXPECT_NE(error_of(rest_to_origin(-1, 0, 1)).find("a_law = 0 m/s^2"), std::string::npos);
  EXPECT_NE(error_of(rest_to_origin(-1, 1, -1)).find("a_plant = -1 m/s^2"), std::string::npos);
  mp::FeedbackSimulationOptions o;
  o.sample_interval = 0;
  EXPECT_NE(error_of(rest_to_origin(-1, 1, 1), o).find("sample_interval = 0 s"), std::string::npos);
  EXPECT_NE(error_of({std::nan(""), 0, 0, 0, 1, 1}).find("x0 = nan"), std::string::npos);
  try {
    mp::simulate_time_optimal_feedback_per_axis(
        {rest_to_origin(-1, 1, 1), rest_to_origin(1, 1, 0)});
    FAIL() << "a_plant = 0 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("y axis: "), std::string::npos) << e.what();
  }
  mp::SampledFeedbackOptions so;
  so.control_period = -0.01;
  EXPECT_THROW(mp::simulate_sampled_time_optimal_feedback<1>({rest_to_origin(-1, 1, 1)}, so),
               std::invalid_argument);
}
