// IDM calibration problem: the model's closed forms (free-road acceleration,
// desired gap, equilibrium gap), the replayed-leader simulation (settling to the equilibrium gap,
// sub-stepping, the speed floor and the collision guard), exact NLP derivatives, and input
// validation naming the case, the row and the quantity.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "mast/problems/traffic/idm_calibration.hpp"
#include "mast/solvers/least_squares/jacobian_check.hpp"

namespace mp = mast::problems;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

mp::IdmParameters truth() { return {16.0, 1.2, 2.5, 1.2, 1.8}; }

double accel(const mp::IdmParameters& p, double v, double s, double dv) {
  return mp::idm_acceleration<double>(p.vector(), v, s, dv);
}

// A leader at constant speed `vl` starting `gap0` ahead (bumper to bumper) of a follower at y = 0.
mp::FollowerCase constant_leader(double duration, double dt, double vl, double gap0, double v_follower) {
  mp::FollowerCase c;
  c.name = "constant leader";
  const int n = static_cast<int>(std::lround(duration / dt)) + 1;
  for (int i = 0; i < n; ++i) {
    const double t = i * dt;
    c.t.push_back(t);
    c.y.push_back(0.0);  // observations unused by the simulation beyond row 0
    c.vy.push_back(v_follower);
    c.leader_y.push_back(gap0 + 4.5 + vl * t);
    c.leader_vy.push_back(vl);
  }
  return c;
}

// A small case with observations made by the model itself plus a deterministic wiggle.
mp::FollowerCase small_case() {
  mp::FollowerCase c = constant_leader(20.0, 0.1, 8.0, 15.0, 6.0);
  c.name = "small";
  for (std::size_t i = 0; i < c.size(); ++i) c.leader_vy[i] = 8.0 + 2.0 * std::sin(0.3 * c.t[i]);
  double ly = c.leader_y[0];
  for (std::size_t i = 1; i < c.size(); ++i) {
    ly += 0.5 * (c.leader_vy[i - 1] + c.leader_vy[i]) * 0.1;
    c.leader_y[i] = ly;
  }
  const auto sim = mp::simulate_idm_follower<double>(c, truth().vector());
  for (std::size_t i = 0; i < c.size(); ++i)
    c.y[i] = sim.y(static_cast<Eigen::Index>(i)) + 0.3 * std::sin(1.7 * static_cast<double>(i));
  return c;
}

std::string error_of(const mp::FollowerCase& c) {
  try {
    mp::validate(c);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(IdmModel, FreeRoadAccelerationClosedForm) {
  const mp::IdmParameters p = truth();
  const Eigen::VectorXd pv = p.vector();
  EXPECT_DOUBLE_EQ(mp::idm_free_acceleration<double>(pv, 0.0), p.a);
  EXPECT_NEAR(mp::idm_free_acceleration<double>(pv, p.v0), 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(mp::idm_free_acceleration<double>(pv, 0.5 * p.v0), p.a * (1 - 1.0 / 16));
  EXPECT_DOUBLE_EQ(mp::idm_free_acceleration<double>(pv, 2.0 * p.v0), p.a * (1 - 16.0));
}

TEST(IdmModel, DesiredGapHasTheIntelligentBrakingTermAndIsClipped) {
  const mp::IdmParameters p = truth();
  const Eigen::VectorXd pv = p.vector();
  const double v = 10, dv = 3;
  EXPECT_NEAR(mp::idm_desired_gap<double>(pv, v, dv),
              p.s0 + v * p.T + v * dv / (2 * std::sqrt(p.a * p.b)), 1e-12);
  // Fast-receding leader: the dynamic part would be negative, s* stays at s0.
  EXPECT_DOUBLE_EQ(mp::idm_desired_gap<double>(pv, v, -20.0), p.s0);
  // Full acceleration: free term minus (s*/s)^2 times a.
  const double s = 25, sstar = p.s0 + v * p.T + v * dv / (2 * std::sqrt(p.a * p.b));
  EXPECT_NEAR(accel(p, v, s, dv), p.a * (1 - std::pow(v / p.v0, 4) - (sstar / s) * (sstar / s)), 1e-12);
}

TEST(IdmModel, EquilibriumGapClosedFormZeroesTheAcceleration) {
  const mp::IdmParameters p = truth();
  // By hand: v = 8 m/s, v/v0 = 0.5: s_e = (2.5 + 9.6) / sqrt(1 - 1/16) = 12.1 / sqrt(0.9375).
  EXPECT_NEAR(mp::idm_equilibrium_gap(p, 8.0), 12.1 / std::sqrt(0.9375), 1e-12);
  EXPECT_DOUBLE_EQ(mp::idm_equilibrium_gap(p, 0.0), p.s0);
  EXPECT_TRUE(std::isinf(mp::idm_equilibrium_gap(p, p.v0)));
  for (double v : {0.5, 3.0, 8.0, 12.0, 15.0}) {
    const double se = mp::idm_equilibrium_gap(p, v);
    EXPECT_NEAR(accel(p, v, se, 0.0), 0.0, 1e-12) << "v = " << v;
    EXPECT_LT(accel(p, v, 0.9 * se, 0.0), 0.0) << "closer than equilibrium must brake, v = " << v;
    EXPECT_GT(accel(p, v, 1.1 * se, 0.0), 0.0) << "farther than equilibrium must accelerate, v = " << v;
  }
}

TEST(IdmSimulation, FollowerSettlesToTheEquilibriumGapBehindAConstantSpeedLeader) {
  const mp::IdmParameters p = truth();
  for (double vl : {5.0, 10.0, 14.0}) {
    const mp::FollowerCase c = constant_leader(300.0, 0.1, vl, 40.0, 2.0);
    const auto sim = mp::simulate_idm_follower<double>(c, p.vector());
    const Eigen::Index last = sim.y.size() - 1;
    const double gap = c.leader_y.back() - sim.y(last) - 4.5;
    EXPECT_NEAR(gap, mp::idm_equilibrium_gap(p, vl), 1e-3) << "leader speed " << vl;
    EXPECT_NEAR(sim.v(last), vl, 1e-4) << "leader speed " << vl;
  }
}

TEST(IdmSimulation, SubstepsOfCoarseSamplesMatchFineSamples) {
  // A constant-speed leader is interpolated exactly, so 0.5 s samples with 0.1 s sub-steps
  // must reproduce the 0.1 s sampled simulation at the common times.
  const mp::IdmParameters p = truth();
  const mp::FollowerCase fine = constant_leader(30.0, 0.1, 9.0, 30.0, 3.0);
  const mp::FollowerCase coarse = constant_leader(30.0, 0.5, 9.0, 30.0, 3.0);
  const auto a = mp::simulate_idm_follower<double>(fine, p.vector());
  const auto b = mp::simulate_idm_follower<double>(coarse, p.vector());
  for (Eigen::Index i = 0; i < b.y.size(); ++i) {
    EXPECT_NEAR(b.y(i), a.y(5 * i), 1e-9) << "t = " << coarse.t[static_cast<std::size_t>(i)];
    EXPECT_NEAR(b.v(i), a.v(5 * i), 1e-9);
  }
  // Without sub-steps (max_step = 0.5 s) the ballistic scheme differs, but only a little.
  mp::IdmSimulationOptions o;
  o.max_step = 0.5;
  const auto c = mp::simulate_idm_follower<double>(coarse, p.vector(), o);
  EXPECT_GT((c.y - b.y).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT((c.y - b.y).cwiseAbs().maxCoeff(), 2.0);
}

TEST(IdmSimulation, SpeedIsFlooredAndAnOverlapStaysFinite) {
  // Leader standing 0.5 m ahead of a follower at 15 m/s: a collision the model cannot avoid.
  mp::FollowerCase c = constant_leader(10.0, 0.1, 0.0, 0.5, 15.0);
  const auto sim = mp::simulate_idm_follower<double>(c, truth().vector());
  for (Eigen::Index i = 0; i < sim.v.size(); ++i) {
    ASSERT_TRUE(std::isfinite(sim.y(i)) && std::isfinite(sim.v(i))) << "row " << i;
    EXPECT_GE(sim.v(i), 0.0) << "row " << i;
  }
  EXPECT_EQ(sim.v(sim.v.size() - 1), 0.0);
  EXPECT_EQ(sim.y(sim.y.size() - 1), sim.y(sim.y.size() - 2)) << "a stopped vehicle stays put";
  // The AD derivatives stay finite through the floors.
  mp::IdmProblemOptions o;
  o.start = truth();
  const mp::IdmProblem ip = mp::idm_problem({c}, o);
  Eigen::VectorXd r;
  Eigen::MatrixXd J;
  ip.problem.evaluate(truth().vector(), r, &J);
  EXPECT_TRUE(J.allFinite());
}

TEST(IdmSimulation, FreeRoadWithoutLeaderUsesOnlyTheFreeTerm) {
  mp::FollowerCase c = constant_leader(200.0, 0.1, 0.0, 5.0, 0.0);
  for (std::size_t i = 0; i < c.size(); ++i) c.leader_y[i] = c.leader_vy[i] = kNaN;
  const auto sim = mp::simulate_idm_follower<double>(c, truth().vector());
  EXPECT_NEAR(sim.v(sim.v.size() - 1), truth().v0, 1e-2);
  // First step from rest: v = a h, y = a h^2 / 2 exactly (ballistic update).
  EXPECT_NEAR(sim.v(1), truth().a * 0.1, 1e-15);
  EXPECT_NEAR(sim.y(1), 0.5 * truth().a * 0.01, 1e-15);
}

TEST(IdmProblem, DerivativeCheckPassesAtTheStartForEveryObjective) {
  const std::vector<mp::FollowerCase> cases{small_case()};
  for (auto objective : {mp::IdmObjective::position, mp::IdmObjective::gap, mp::IdmObjective::log_gap}) {
    mp::IdmProblemOptions o;
    o.objective = objective;
    const mp::IdmProblem ip = mp::idm_problem(cases, o);
    EXPECT_EQ(ip.problem.num_parameters(), 5);
    const auto report = mast::solvers::check_jacobians(ip.problem, ip.problem.initial_point());
    EXPECT_TRUE(report.ok()) << mp::to_string(objective) << ": " << report.to_string();
    EXPECT_EQ(report.entries_checked, 5 * ip.problem.num_residuals());
    // The scaling gives unit residual-Jacobian columns at the start.
    Eigen::VectorXd r;
    Eigen::MatrixXd J;
    ip.problem.evaluate(ip.problem.initial_point(), r, &J);
    const Eigen::VectorXd scale = ip.problem.scale();
    for (Eigen::Index k = 0; k < J.cols(); ++k)
      EXPECT_NEAR(J.col(k).norm() * scale(k), 1.0, 1e-12) << mp::to_string(objective);
  }
}

TEST(IdmProblem, ParameterSubsetAndRoundTrip) {
  mp::IdmProblemOptions o;
  o.free = {false, true, true, false, false};
  o.start.v0 = 30;
  const mp::IdmProblem ip = mp::idm_problem({small_case()}, o);
  EXPECT_EQ(ip.problem.num_parameters(), 5);
  EXPECT_EQ(ip.problem.fixed(), (std::vector<bool>{true, false, false, true, true}));
  EXPECT_EQ(ip.free, (std::vector<int>{mp::time_gap, mp::minimum_gap}));
  const Eigen::VectorXd p = ip.problem.initial_point();
  EXPECT_EQ(p(mp::desired_speed), 30.0);
  EXPECT_EQ(ip.problem.lower()(mp::desired_speed), 30.0);
  EXPECT_EQ(p, o.start.vector());
  EXPECT_TRUE(mast::solvers::check_jacobians(ip.problem, ip.problem.initial_point()).ok());
}

TEST(IdmProblem, BadCasesFailNamingTheCaseRowAndQuantity) {
  mp::FollowerCase one = small_case();
  one.name = "one sample";
  one.t.resize(1);
  one.y.resize(1);
  one.vy.resize(1);
  one.leader_y.resize(1);
  one.leader_vy.resize(1);
  EXPECT_NE(error_of(one).find("'one sample': 1 samples"), std::string::npos) << error_of(one);

  mp::FollowerCase back = small_case();
  back.name = "backwards";
  back.t[7] = back.t[6] - 0.05;
  EXPECT_NE(error_of(back).find("'backwards': row 7: t = "), std::string::npos) << error_of(back);
  EXPECT_NE(error_of(back).find("does not increase"), std::string::npos) << error_of(back);

  mp::FollowerCase nan_y = small_case();
  nan_y.name = "nan y";
  nan_y.y[12] = kNaN;
  EXPECT_NE(error_of(nan_y).find("'nan y': row 12: y = nan"), std::string::npos) << error_of(nan_y);

  mp::FollowerCase leader = small_case();
  leader.name = "half leader";
  leader.leader_vy[3] = kNaN;
  EXPECT_NE(error_of(leader).find("'half leader': row 3: leader_y"), std::string::npos) << error_of(leader);

  mp::FollowerCase sizes = small_case();
  sizes.name = "short vy";
  sizes.vy.pop_back();
  EXPECT_NE(error_of(sizes).find("'short vy': vy has"), std::string::npos) << error_of(sizes);

  EXPECT_THROW(mp::idm_problem({back}), std::invalid_argument);
  EXPECT_EQ(error_of(small_case()), "");
}

TEST(IdmProblem, BadOptionsFailNamingTheParameter) {
  mp::IdmProblemOptions o;
  o.start.T = 7.0;
  try {
    mp::idm_problem({small_case()}, o);
    FAIL() << "a start outside the bounds must throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("T [s] = 7"), std::string::npos) << e.what();
  }
  o = {};
  o.free = {false, false, false, false, false};
  EXPECT_THROW(mp::idm_problem({small_case()}, o), std::invalid_argument);
  o = {};
  o.bounds.lower.a = 0;
  EXPECT_THROW(mp::idm_problem({small_case()}, o), std::invalid_argument);
  o = {};
  o.objective = mp::IdmObjective::log_gap;
  mp::FollowerCase overlap = small_case();
  overlap.name = "overlap";
  overlap.y[5] = overlap.leader_y[5];
  try {
    mp::idm_problem({overlap}, o);
    FAIL() << "a non-positive observed gap must throw for the log-gap objective";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'overlap': row 5: observed gap"), std::string::npos) << e.what();
  }
}

TEST(IdmProblem, SplitIntoWindowsSharesBoundarySamples) {
  const mp::FollowerCase c = small_case();  // 0 .. 20 s, 0.1 s steps, 201 rows
  const auto w = mp::split_into_windows(c, 5.0);
  ASSERT_EQ(w.size(), 4u);
  for (std::size_t k = 0; k < w.size(); ++k) {
    EXPECT_EQ(w[k].size(), 51u) << k;
    EXPECT_NEAR(w[k].t.front(), 5.0 * static_cast<double>(k), 1e-9);
    EXPECT_EQ(w[k].y.back(), c.y[50 * (k + 1)]);
    EXPECT_NO_THROW(mp::validate(w[k]));
  }
  EXPECT_EQ(w[1].name, "small[5, 10]");
  // Residual rows: each window drops only its initial row, so the windows cover every row once.
  EXPECT_EQ(mp::idm_residual_count(w, mp::IdmObjective::position),
            mp::idm_residual_count({c}, mp::IdmObjective::position));
  const auto tail = mp::split_into_windows(c, 6.0);  // 0-6, 6-12, 12-18, 18-20
  ASSERT_EQ(tail.size(), 4u);
  EXPECT_EQ(tail.back().size(), 21u);
  EXPECT_THROW(mp::split_into_windows(c, 0.0), std::invalid_argument);
}
