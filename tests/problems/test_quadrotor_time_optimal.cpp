// The time-optimal outer loop (3.19)-(3.20) flying the quadrotor model: with the right k_theta
// it reaches the target with one switch per axis in about the double integrator's minimum time;
// a k_theta that is too small stops short and a too large one overshoots (the tuning criterion
// of Fig. 3.4).
#include <gtest/gtest.h>

#include <cmath>

#include "mast/problems/quadrotor/time_optimal_outer_loop.hpp"
#include "mast/solvers/closed_form/time_optimal_transfer.hpp"

namespace md = mast::dynamics;
namespace mp = mast::problems;

namespace {

struct Flight {
  double handoff_time = -1;
  std::array<int, 2> switches{};
  double overshoot_x = 0;  // m past the target along +x (the start is at -x)
  double closest_short_x = 0;
};

Flight fly(const md::QuadrotorParameters& p, double k_theta_law, double start_x, double beta_deg) {
  const md::QuadrotorModel model(p);
  mp::TimeOptimalOuterLoopSettings s;
  s.angle_limit = beta_deg * M_PI / 180;
  s.k_theta_law = {k_theta_law, k_theta_law};
  s.altitude = 1;
  mp::TimeOptimalOuterLoop loop(s);
  const auto run = md::simulate_quadrotor(
      model, md::InnerLoopGains{}, md::hover_state(start_x, 0, 1),
      [&](double t, const md::QuadrotorState& x) { return loop(t, x); }, 15.0);
  Flight f;
  f.handoff_time = loop.handoff_time();
  f.switches = loop.switches();
  for (const auto& x : run.x) f.overshoot_x = std::max(f.overshoot_x, x(0));
  std::printf("[ %s k_law/k_true-ish %.3f ] handoff %.3f s, switches %d/%d, overshoot %.3f m\n",
              p.name.c_str(), k_theta_law / (p.gravity * std::tan(beta_deg * M_PI / 180) / (beta_deg * M_PI / 180)),
              f.handoff_time, f.switches[0], f.switches[1], f.overshoot_x);
  return f;
}

}  // namespace

TEST(QuadrotorTimeOptimal, RightGainReachesTheTargetWithOneSwitchNearTheMinimumTime) {
  const double beta_deg = 7, beta = beta_deg * M_PI / 180;
  // The Crazyflie reverses its 14 degree tilt in about 40 ms (torque-limited), so the law of the
  // double integrator with k_theta = g tan(beta) / beta flies it with one switch.
  const auto cf = md::crazyflie_2_0();
  const double k_cf = cf.gravity * std::tan(beta) / beta;
  const auto f = fly(cf, k_cf, -2.0, beta_deg);
  ASSERT_GT(f.handoff_time, 0);
  EXPECT_EQ(f.switches[0], 1);
  EXPECT_EQ(f.switches[1], 0);
  const double ideal = mast::solvers::time_optimal_transfer(-2.0, 0, 0, 0, k_cf * beta).duration;
  EXPECT_NEAR(f.handoff_time, ideal, 0.25) << "ideal " << ideal;
  EXPECT_LT(f.overshoot_x, 0.15);
  // The outdoor vehicle's rotors can give only about a tenth of the torque its attitude gains
  // ask for (about 2.3 N m against 23 N m), so a reversal at full torque takes 2 sqrt(0.244 /
  // 195) = 71 ms instead of 38 ms for the Crazyflie: the same law needs an extra switch and arrives
  // later. This is where the double-integrator picture starts to bend.
  const auto out = md::outdoor_quadrotor();
  const auto g = fly(out, k_cf, -2.0, beta_deg);
  ASSERT_GT(g.handoff_time, 0);
  EXPECT_GE(g.switches[0], 1);
  EXPECT_LE(g.switches[0], 3);
  EXPECT_GT(g.handoff_time, f.handoff_time);
  EXPECT_LT(g.handoff_time, 1.4 * ideal);
}

TEST(QuadrotorTimeOptimal, WrongGainsShowAsExtraSwitchesAndOvershootOrShortfall) {
  const auto p = md::crazyflie_2_0();
  const double beta_deg = 7, beta = beta_deg * M_PI / 180;
  const double k_true = p.gravity * std::tan(beta) / beta;
  const auto high = fly(p, 2.0 * k_true, -2.0, beta_deg);   // switches too late: overshoot
  const auto low = fly(p, 0.5 * k_true, -2.0, beta_deg);    // switches too early: stops short
  const auto right = fly(p, k_true, -2.0, beta_deg);
  EXPECT_GT(high.overshoot_x, 0.3);
  EXPECT_GT(high.switches[0], 1);
  EXPECT_GT(low.switches[0], 1);
  EXPECT_LT(low.overshoot_x, right.overshoot_x + 1e-3);
  EXPECT_LT(right.overshoot_x, 0.15);
}
