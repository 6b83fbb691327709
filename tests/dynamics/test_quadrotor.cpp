// The quadrotor model (thesis 3.2-3.3): hover is an equilibrium, the mixer inverts (3.5)-(3.6),
// torques turn the body the documented way, and small-angle motion is the double integrator
// x'' = k_theta theta with k_theta = g per radian to first order (3.11), (3.17).
#include <gtest/gtest.h>

#include <cmath>

#include "mast/dynamics/quadrotor/quadrotor_simulation.hpp"

namespace md = mast::dynamics;

namespace {

std::vector<md::QuadrotorParameters> vehicles() { return {md::crazyflie_2_0(), md::outdoor_quadrotor()}; }

}  // namespace

TEST(QuadrotorParameters, PublishedCrazyflieValuesAndHoverMargins) {
  const auto cf = md::crazyflie_2_0();
  EXPECT_DOUBLE_EQ(cf.mass, 0.027);
  EXPECT_DOUBLE_EQ(cf.arm_length, 0.046);
  // Foerster's C_T = 3.1582e-10 N/rpm^2: hover at about 14,480 rpm, thrust to weight about 2.2.
  EXPECT_NEAR(cf.hover_rotor_speed() * 60 / (2 * M_PI), 14479, 2);
  EXPECT_NEAR(cf.thrust_to_weight(), 2.24, 0.01);
  EXPECT_NO_THROW(md::validate(cf));
  const auto out = md::outdoor_quadrotor();
  EXPECT_NEAR(out.thrust_to_weight(), 1 / 0.36, 1e-12);
  auto bad = cf;
  bad.rotor_speed_max = cf.hover_rotor_speed() * 0.9;
  try {
    md::validate(bad);
    FAIL() << "a vehicle that cannot hover must be rejected";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("hover rotor speed"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("crazyflie_2_0"), std::string::npos) << e.what();
  }
}

TEST(QuadrotorMixer, InvertsAndMatchesTheThesisPattern) {
  for (const auto& p : vehicles()) {
    const md::Mixer mixer(p);
    EXPECT_LT((mixer.forward * mixer.inverse - Eigen::Matrix4d::Identity()).norm(), 1e-9) << p.name;
    const Eigen::Vector4d hover = mixer.rotor_speeds(p.mass * p.gravity, Eigen::Vector3d::Zero());
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(hover(i), p.hover_rotor_speed(), 1e-9 * hover(i));
    // Yaw row of (3.5): k, -k, k, -k.
    EXPECT_DOUBLE_EQ(mixer.forward(3, 0), p.drag_constant);
    EXPECT_DOUBLE_EQ(mixer.forward(3, 1), -p.drag_constant);
    // Saturation: an impossible thrust clamps every rotor at its maximum.
    const Eigen::Vector4d top = mixer.rotor_speeds(100 * p.mass * p.gravity, Eigen::Vector3d::Zero());
    for (int i = 0; i < 4; ++i) EXPECT_DOUBLE_EQ(top(i), p.rotor_speed_max);
  }
  // The plus layout is (3.5) up to the body axes' orientation: rotors 2 and 4 make roll torque,
  // 1 and 3 pitch torque, each with lever d.
  const auto p = md::outdoor_quadrotor();
  const Eigen::Matrix4d q = md::mixer_matrix(p);
  const double db = p.arm_length * p.lift_constant;
  EXPECT_NEAR(q(1, 0), 0, 1e-15);
  EXPECT_NEAR(q(1, 1), db, 1e-15);
  EXPECT_NEAR(q(1, 3), -db, 1e-15);
  EXPECT_NEAR(q(2, 0), -db, 1e-15);
  EXPECT_NEAR(q(2, 2), db, 1e-15);
}

TEST(QuadrotorModel, HoverIsAnEquilibrium) {
  for (const auto& p : vehicles()) {
    const md::QuadrotorModel model(p);
    const md::QuadrotorState x = md::hover_state(1.0, -2.0, 1.5, 0.3);
    const Eigen::Vector4d w = Eigen::Vector4d::Constant(p.hover_rotor_speed());
    const auto dx = model.derivative<double>(0, x, w);
    EXPECT_LT(dx.norm(), 1e-12) << p.name;
    // And in closed loop (heading held at 0, as the thesis does): the PD outer loop holding the
    // same point keeps it for 5 s.
    const md::PositionPdGains pd;
    const md::QuadrotorState level = md::hover_state(1.0, -2.0, 1.5);
    const auto run = md::simulate_quadrotor(
        model, md::InnerLoopGains{}, level,
        [&](double, const md::QuadrotorState& s) { return md::position_pd(pd, s, 1.0, -2.0, 1.5, p.gravity); },
        5.0);
    EXPECT_LT((run.x.back() - level).norm(), 1e-9) << p.name;
  }
}

TEST(QuadrotorModel, TorquesTurnTheBodyTheDocumentedWay) {
  const auto p = md::crazyflie_2_0();
  const md::QuadrotorModel model(p);
  const md::Mixer mixer(p);
  const auto x = md::hover_state(0, 0, 1);
  for (int axis = 0; axis < 3; ++axis) {
    Eigen::Vector3d torque = Eigen::Vector3d::Zero();
    torque(axis) = 1e-6;
    const auto dx = model.derivative<double>(0, x, mixer.rotor_speeds(p.mass * p.gravity, torque));
    const double inertia[] = {p.inertia_xx, p.inertia_yy, p.inertia_zz};
    EXPECT_NEAR(dx(9 + axis), 1e-6 / inertia[axis], 1e-9 / inertia[axis]) << "axis " << axis;
  }
  // Positive pitch accelerates +x, negative model roll (the thesis's positive theta_r) +y.
  auto tilted = x;
  tilted(7) = 0.1;
  const Eigen::Vector4d w = Eigen::Vector4d::Constant(p.hover_rotor_speed());
  EXPECT_NEAR(model.derivative<double>(0, tilted, w)(3), p.gravity * std::sin(0.1), 1e-12);
  tilted(7) = 0;
  tilted(6) = -0.1;
  EXPECT_NEAR(model.derivative<double>(0, tilted, w)(4), p.gravity * std::sin(0.1), 1e-12);
}

// (3.17) with k_theta = g per radian: with thrust = weight the model's x'' = g sin(theta), so the
// double integrator's g theta is right to first order, with relative error theta^2 / 6.
TEST(QuadrotorModel, SmallAnglesAreADoubleIntegratorToFirstOrder) {
  const auto p = md::crazyflie_2_0();
  const md::QuadrotorModel model(p);
  const Eigen::Vector4d w = Eigen::Vector4d::Constant(p.hover_rotor_speed());
  for (double theta : {1e-3, 1e-2, 0.05, 0.1, 0.2}) {
    auto x = md::hover_state(0, 0, 1);
    x(7) = theta;
    const double a = model.derivative<double>(0, x, w)(3);
    const double rel = std::abs(a / (p.gravity * theta) - 1);
    EXPECT_NEAR(rel, theta * theta / 6, 1e-3 * theta * theta) << theta;
  }
}

// Closed loop: a held pitch command with altitude hold. Once the attitude has settled the
// horizontal acceleration is g tan(theta) (the altitude loop restores F cos(theta) = m g), i.e.
// the effective gain k_theta = g per radian to first order.
TEST(QuadrotorModel, HeldPitchCommandGivesTheEffectiveGainInClosedLoop) {
  for (const auto& p : vehicles()) {
    const md::QuadrotorModel model(p);
    for (double theta_deg : {1.0, 5.0, 10.0}) {
      const double theta = theta_deg * M_PI / 180;
      md::AttitudeCommand c;
      c.pitch = theta;
      c.altitude = 1;
      const auto run = md::simulate_quadrotor(model, md::InnerLoopGains{}, md::hover_state(0, 0, 1),
                                              [&](double, const md::QuadrotorState&) { return c; }, 3.0);
      // Acceleration from the velocity slope over the last second (100 Hz samples).
      const std::size_t n = run.x.size();
      const double a = (run.x[n - 1](3) - run.x[n - 101](3)) / (run.t[n - 1] - run.t[n - 101]);
      const double k_theta = a / theta;  // m/s^2 per rad
      EXPECT_NEAR(k_theta / p.gravity, std::tan(theta) / theta, 2e-3)
          << p.name << " at " << theta_deg << " deg";
      EXPECT_NEAR(run.x.back()(7), theta, 1e-4);
    }
  }
}
