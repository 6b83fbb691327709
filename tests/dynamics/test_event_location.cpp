#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <numbers>

#include "mast/dynamics/double_integrator.hpp"
#include "mast/dynamics/integrators/dormand_prince.hpp"

namespace md = mast::dynamics;

namespace {

using DI = md::DoubleIntegrator1D;
using State = DI::State<double>;
constexpr double g0 = 9.81;

md::Solution<State> drop(double y0, double v0, md::DormandPrinceOptions o = {}) {
  const DI::Input<double> u(-g0);
  auto f = [&](double t, const State& x) { return DI::derivative(t, x, u); };
  md::Event<State> ground{[](double, const State& x) { return x[0]; }, md::EventDirection::falling,
                          true};
  return md::integrate(f, 0.0, State(y0, v0), 100.0, o, {ground});
}

}  // namespace

TEST(EventLocation, FallingBallHitsTheGroundAtTheClosedFormTime) {
  for (auto [y0, v0] : {std::pair{10.0, 0.0}, {2.0, 5.0}, {0.3, -1.0}, {100.0, 20.0}}) {
    const auto sol = drop(y0, v0);
    ASSERT_EQ(sol.status, md::IntegrationStatus::terminal_event) << sol.message;
    const double t_hit = (v0 + std::sqrt(v0 * v0 + 2 * g0 * y0)) / g0;
    ASSERT_EQ(sol.events.size(), 1u);
    EXPECT_NEAR(sol.events[0].t, t_hit, 1e-10) << "y0 = " << y0 << ", v0 = " << v0;
    EXPECT_NEAR(sol.t_final, t_hit, 1e-10);
    EXPECT_NEAR(sol.x_final[0], 0.0, 1e-9);
    EXPECT_NEAR(sol.x_final[1], v0 - g0 * t_hit, 1e-9);
    EXPECT_FALSE(sol.events[0].rising);
  }
}

TEST(EventLocation, DirectionFiltersCrossings) {
  // x = sin(t) crosses zero at k*pi: rising at even k, falling at odd k.
  auto f = [](double, const Eigen::Vector2d& x) { return Eigen::Vector2d(x[1], -x[0]); };
  auto g = [](double, const Eigen::Vector2d& x) { return x[0]; };
  md::DormandPrinceOptions o;
  o.rtol = o.atol = 1e-12;
  const double t1 = 10.5;  // crossings at pi, 2pi, 3pi
  for (auto dir :
       {md::EventDirection::rising, md::EventDirection::falling, md::EventDirection::any}) {
    const auto sol = md::integrate(f, 0.0, Eigen::Vector2d(0.0, 1.0), t1, o, {{g, dir, false}});
    ASSERT_EQ(sol.status, md::IntegrationStatus::completed);
    std::vector<double> expected;
    for (int k = 1; k * std::numbers::pi < t1; ++k) {
      const bool rising = k % 2 == 0;
      if (dir == md::EventDirection::any || rising == (dir == md::EventDirection::rising))
        expected.push_back(k * std::numbers::pi);
    }
    ASSERT_EQ(sol.events.size(), expected.size());
    for (std::size_t i = 0; i < expected.size(); ++i) {
      EXPECT_NEAR(sol.events[i].t, expected[i], 1e-10);
      EXPECT_NEAR(sol.events[i].x[0], 0.0, 1e-10);
    }
  }
}

TEST(EventLocation, StartingOnTheSurfaceIsNotAnEvent) {
  auto f = [](double, const Eigen::Vector2d& x) { return Eigen::Vector2d(x[1], -x[0]); };
  auto g = [](double, const Eigen::Vector2d& x) { return x[0]; };
  md::DormandPrinceOptions o;
  o.rtol = o.atol = 1e-12;
  const auto sol = md::integrate(f, 0.0, Eigen::Vector2d(0.0, 1.0), 4.0, o,
                                 {{g, md::EventDirection::any, true}});
  ASSERT_EQ(sol.status, md::IntegrationStatus::terminal_event);
  EXPECT_NEAR(sol.t_final, std::numbers::pi, 1e-10);
}

TEST(EventLocation, EarliestOfSeveralEventsInOneStepWins) {
  // Two thresholds crossed inside one long step: the non-terminal earlier one is recorded,
  // the terminal later one stops; a third, after the terminal one, is never reported.
  auto f = [](double, const Eigen::Matrix<double, 1, 1>& x) {
    return Eigen::Matrix<double, 1, 1>(1.0 + 0 * x[0]);
  };
  using S = Eigen::Matrix<double, 1, 1>;
  std::vector<md::Event<S>> events{
      {[](double, const S& x) { return x[0] - 0.7; }, md::EventDirection::rising, true},
      {[](double, const S& x) { return x[0] - 0.3; }, md::EventDirection::rising, false},
      {[](double, const S& x) { return x[0] - 0.9; }, md::EventDirection::rising, false}};
  md::DormandPrinceOptions o;
  o.initial_step = 1.0;
  const auto sol = md::integrate(f, 0.0, S(0.0), 1.0, o, events);
  ASSERT_EQ(sol.status, md::IntegrationStatus::terminal_event);
  ASSERT_EQ(sol.events.size(), 2u);
  EXPECT_EQ(sol.events[0].event, 1u);
  EXPECT_NEAR(sol.events[0].t, 0.3, 1e-12);
  EXPECT_EQ(sol.events[1].event, 0u);
  EXPECT_NEAR(sol.events[1].t, 0.7, 1e-12);
  EXPECT_NEAR(sol.t_final, 0.7, 1e-12);
  EXPECT_EQ(sol.steps, 1);
}

TEST(EventLocation, SamplesStopAtATerminalEvent) {
  md::DormandPrinceOptions o;
  o.sample_interval = 0.1;
  const auto sol = drop(10.0, 0.0, o);
  const double t_hit = std::sqrt(2 * 10.0 / g0);
  ASSERT_FALSE(sol.t.empty());
  EXPECT_DOUBLE_EQ(sol.t.back(), sol.t_final);  // include_endpoints
  EXPECT_NEAR(sol.t_final, t_hit, 1e-10);
  for (std::size_t i = 0; i + 1 < sol.t.size(); ++i) {
    EXPECT_NEAR(sol.t[i], 0.1 * i, 1e-12);
    EXPECT_NEAR(sol.x[i][0], 10.0 - 0.5 * g0 * sol.t[i] * sol.t[i], 1e-9);
  }
}
