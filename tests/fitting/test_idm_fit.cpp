// IDM baseline calibration: recovery of known parameters from noisy synthetic
// followers within 3 Gauss-Newton standard errors, the derivative-free BOBYQA optimum against
// Ipopt's, fixed parameters, the constant-velocity baseline, and Treiber's real follower veh24
// (relative gap error against the published 11-29 % range of calibrated IDMs).
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>

#include "mast/fitting/traffic/idm_fit.hpp"
#include "mast/solvers/least_squares/jacobian_check.hpp"
#include "tests/support/fcdata_follower.hpp"

namespace mf = mast::fitting;
namespace mp = mast::problems;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

mp::IdmParameters truth() { return {16.0, 1.2, 2.5, 1.2, 1.8}; }

// Standard normal deviates by Box-Muller from a splitmix64 stream (the same on every platform).
struct Gaussian {
  std::uint64_t state;
  double uniform() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return (static_cast<double>(z >> 11) + 0.5) * 0x1.0p-53;
  }
  double operator()() {
    return std::sqrt(-2 * std::log(uniform())) * std::cos(6.283185307179586 * uniform());
  }
};

// A follower behind a leader that cruises, slows down almost to a stop and speeds up again
// (a stop-and-go wave), observed every 0.1 s with Gaussian position noise.
mp::FollowerCase synthetic_follower(const mp::IdmParameters& p, double noise_m, std::uint64_t seed) {
  mp::FollowerCase c;
  c.name = "synthetic follower";
  const double dt = 0.1;
  double ly = 30.0;
  for (int i = 0; i <= 900; ++i) {
    const double t = i * dt;
    const double vl = std::max(0.5, 9.0 + 5.0 * std::sin(6.283185307179586 * t / 45.0) -
                                         7.0 * std::exp(-std::pow((t - 55.0) / 6.0, 2)));
    if (i > 0) ly += 0.5 * (c.leader_vy.back() + vl) * dt;
    c.t.push_back(t);
    c.leader_y.push_back(ly);
    c.leader_vy.push_back(vl);
    c.y.push_back(0.0);
    c.vy.push_back(9.0);
  }
  const auto sim = mp::simulate_idm_follower<double>(c, p.vector());
  Gaussian g{seed};
  for (std::size_t i = 0; i < c.size(); ++i) {
    c.y[i] = sim.y(static_cast<Eigen::Index>(i)) + (i == 0 ? 0.0 : noise_m * g());
    c.vy[i] = sim.v(static_cast<Eigen::Index>(i));
  }
  return c;
}

// A vehicle accelerating on a free road (no leader) from 3 m/s.
mp::FollowerCase synthetic_free_road(const mp::IdmParameters& p, double noise_m, std::uint64_t seed) {
  mp::FollowerCase c;
  c.name = "synthetic free road";
  for (int i = 0; i <= 400; ++i) {
    c.t.push_back(0.1 * i);
    c.y.push_back(0.0);
    c.vy.push_back(3.0);
    c.leader_y.push_back(kNaN);
    c.leader_vy.push_back(kNaN);
  }
  const auto sim = mp::simulate_idm_follower<double>(c, p.vector());
  Gaussian g{seed};
  for (std::size_t i = 0; i < c.size(); ++i)
    c.y[i] = sim.y(static_cast<Eigen::Index>(i)) + (i == 0 ? 0.0 : noise_m * g());
  return c;
}

using mast::testing::read_fcdata_follower;
std::string veh24_path() { return mast::testing::veh24_path(); }
mp::FollowerCase read_fcdata(const std::string& path, const std::string& name) {
  return read_fcdata_follower(path, name);
}

void print(const char* label, const mf::IdmEstimate& e) {
  std::printf("%s: %s (%s), %d evaluations over %d start(s), %d iterations, %.2f s\n", label,
              e.solve.solver.c_str(), std::string(mast::solvers::to_string(e.solve.status)).c_str(),
              e.total_evaluations, e.starts_run, e.solve.iterations, e.solve.wall_time_s);
  for (int j = 0; j < mp::kIdmParameters; ++j)
    std::printf("  %-12s %9.4f +- %.4f  %s\n", mp::idm_parameter_label(j).c_str(), e.values(j), e.stderrs(j),
                e.uncertainty.flags.empty() ? "" : mast::solvers::to_string(e.uncertainty.flags[static_cast<std::size_t>(j)]));
  std::printf("  rms position %.4f m, rms gap %.4f m, relative gap error %.4f, cost %.6f\n",
              e.errors.rms_position, e.errors.rms_gap, e.errors.relative_gap_error, e.cost);
}

}  // namespace

TEST(IdmFit, RecoversKnownParametersWithinThreeStandardErrors) {
  const mp::IdmParameters p = truth();
  for (const double noise : {0.1, 0.3}) {
    const std::vector<mp::FollowerCase> cases{synthetic_follower(p, noise, 11),
                                              synthetic_free_road(p, noise, 12)};
    const mf::IdmEstimate e = mf::calibrate_idm(cases);
    ASSERT_TRUE(e.success()) << e.solve.solver_message << " " << e.solve.message;
    ASSERT_TRUE(e.identifiable);
    print(noise == 0.1 ? "synthetic, 0.1 m noise" : "synthetic, 0.3 m noise", e);
    const Eigen::VectorXd t = p.vector();
    for (int j = 0; j < mp::kIdmParameters; ++j) {
      EXPECT_GT(e.stderrs(j), 0.0) << mp::idm_parameter_name(j);
      EXPECT_LT(std::abs(e.values(j) - t(j)), 3 * e.stderrs(j))
          << mp::idm_parameter_name(j) << " = " << e.values(j) << " +- " << e.stderrs(j)
          << ", truth " << t(j) << ", noise " << noise;
    }
    // The fit explains the data down to the noise.
    EXPECT_NEAR(e.errors.rms_position, noise, 0.1 * noise);
    EXPECT_EQ(e.per_case.size(), 2u);
    EXPECT_EQ(e.per_case[1].gap_rows, 0);
    EXPECT_TRUE(std::isnan(e.per_case[1].rms_gap));
    EXPECT_EQ(e.errors.rows, 900 + 400);
    EXPECT_EQ(e.errors.gap_rows, 900);
    for (int a = 0; a < mp::kIdmParameters; ++a) EXPECT_NEAR(e.correlation(a, a), 1.0, 1e-12);
  }
}

TEST(IdmFit, DerivativeCheckPassesAtTheCalibrationStart) {
  const std::vector<mp::FollowerCase> cases{synthetic_follower(truth(), 0.2, 3)};
  const mp::IdmProblem ip = mp::idm_problem(cases);
  const auto report = mast::solvers::check_jacobians(ip.problem, ip.problem.initial_point());
  EXPECT_TRUE(report.ok()) << report.to_string();
}

// Ipopt (Gauss-Newton through the NLP interface) and BOBYQA (derivative-free, bounds only) must
// reach Ceres's optimum: cost within 1e-6 relative and every parameter within 1 % of one
// standard error.
TEST(IdmFit, IpoptAndBobyqaReachTheCeresOptimum) {
  const std::vector<mp::FollowerCase> cases{synthetic_follower(truth(), 0.2, 21),
                                            synthetic_free_road(truth(), 0.2, 22)};
  const mf::IdmEstimate ceres = mf::calibrate_idm(cases);
  ASSERT_TRUE(ceres.success()) << ceres.solve.message;
  EXPECT_EQ(ceres.solve.status, mast::solvers::Status::solved);
  print("synthetic, ceres", ceres);
  for (const char* name : {"ipopt", "nlopt-bobyqa"}) {
    mf::IdmFitOptions o;
    o.solver = name;
    const mf::IdmEstimate other = mf::calibrate_idm(cases, o);
    ASSERT_TRUE(other.success()) << name << ": " << other.solve.message;
    print(name, other);
    EXPECT_NEAR(other.cost, ceres.cost, 1e-6 * ceres.cost) << name;
    for (int j = 0; j < mp::kIdmParameters; ++j)
      EXPECT_NEAR(other.values(j), ceres.values(j), 0.01 * ceres.stderrs(j)) << name << " " << mp::idm_parameter_name(j);
    EXPECT_GT(other.solve.residual_evaluations, 0);
    EXPECT_EQ(other.total_evaluations, other.solve.residual_evaluations);
  }
}

// Multi-start with the derivative-free method (Ipopt from random corners of the box can spend
// thousands of line-search evaluations, so the random-start runs use BOBYQA here).
TEST(IdmFit, MultiStartIsDeterministicAndKeepsTheBest) {
  const std::vector<mp::FollowerCase> cases{synthetic_follower(truth(), 0.2, 5)};
  mf::IdmFitOptions o;
  o.solver = "nlopt-bobyqa";
  o.starts = 4;
  o.seed = 7;
  const mf::IdmEstimate a = mf::calibrate_idm(cases, o), b = mf::calibrate_idm(cases, o);
  o.starts = 1;
  const mf::IdmEstimate single = mf::calibrate_idm(cases, o);
  ASSERT_TRUE(a.success());
  EXPECT_EQ(a.starts_run, 4);
  EXPECT_GE(a.starts_succeeded, 1);
  for (int j = 0; j < mp::kIdmParameters; ++j)
    EXPECT_LT(std::abs(a.values(j) - truth().vector()(j)), 3 * a.stderrs(j)) << mp::idm_parameter_name(j);
  EXPECT_EQ(a.values, b.values);
  EXPECT_EQ(a.total_evaluations, b.total_evaluations);
  EXPECT_LE(a.cost, single.cost * (1 + 1e-9));
  EXPECT_GT(a.total_evaluations, a.solve.residual_evaluations);
}

// A global stochastic method on the same problem (finite bounds by construction): it stops on its
// evaluation budget (status Acceptable) and, seeded, repeats itself; BOBYQA polishing from its
// point reaches Ipopt's optimum.
TEST(IdmFit, GlobalCrs2RunsOnItsBudget) {
  const std::vector<mp::FollowerCase> cases{synthetic_follower(truth(), 0.2, 41)};
  mf::IdmFitOptions o;
  o.solver = "nlopt-crs2";
  o.seed = 3;
  o.solver_options.nlp.max_evaluations = 3000;
  const mf::IdmEstimate a = mf::calibrate_idm(cases, o), b = mf::calibrate_idm(cases, o);
  ASSERT_TRUE(a.success()) << a.solve.message;
  print("synthetic, crs2", a);
  EXPECT_EQ(a.solve.status, mast::solvers::Status::acceptable);
  EXPECT_LE(a.total_evaluations, 3000 + 10);
  EXPECT_EQ(a.values, b.values);
  mf::IdmFitOptions polish;
  polish.solver = "nlopt-bobyqa";
  polish.start = a.parameters;
  const mf::IdmEstimate p = mf::calibrate_idm(cases, polish);
  const mf::IdmEstimate ceres = mf::calibrate_idm(cases);
  ASSERT_TRUE(p.success() && ceres.success());
  EXPECT_NEAR(p.cost, ceres.cost, 1e-6 * ceres.cost);
}

TEST(IdmFit, FixedParametersStayAtTheirValues) {
  const std::vector<mp::FollowerCase> cases{synthetic_follower(truth(), 0.2, 9)};
  mf::IdmFitOptions o;
  o.free = {false, true, true, true, true};
  o.start.v0 = truth().v0;
  const mf::IdmEstimate e = mf::calibrate_idm(cases, o);
  ASSERT_TRUE(e.success());
  EXPECT_EQ(e.values(mp::desired_speed), truth().v0);
  EXPECT_EQ(e.stderrs(mp::desired_speed), 0.0);
  EXPECT_EQ(e.free, (std::vector<int>{1, 2, 3, 4}));
  EXPECT_LT(std::abs(e.parameters.T - truth().T), 3 * e.stderrs(mp::time_gap));
}

TEST(IdmFit, GapObjectivesAlsoRecoverTheParameters) {
  const std::vector<mp::FollowerCase> cases{synthetic_follower(truth(), 0.1, 31)};
  mf::IdmFitOptions o;
  o.free = {false, true, true, true, true};
  o.start.v0 = truth().v0;
  for (auto objective : {mp::IdmObjective::gap, mp::IdmObjective::log_gap}) {
    o.objective = objective;
    const mf::IdmEstimate e = mf::calibrate_idm(cases, o);
    ASSERT_TRUE(e.success()) << mp::to_string(objective);
    EXPECT_EQ(e.residuals, 900);
    for (int j = 1; j < mp::kIdmParameters; ++j)
      EXPECT_LT(std::abs(e.values(j) - truth().vector()(j)), 3 * e.stderrs(j) + 1e-3 * truth().vector()(j))
          << mp::to_string(objective) << " " << mp::idm_parameter_name(j);
    EXPECT_LT(e.errors.relative_gap_error, 0.05) << mp::to_string(objective);
  }
}

TEST(IdmFit, ConstantVelocityBaselineClosedForms) {
  mp::FollowerCase c;
  c.name = "cv";
  for (int i = 0; i < 11; ++i) {
    const double t = 0.5 * i;
    c.t.push_back(t);
    c.y.push_back(10.0 + 4.0 * t + 0.5 * t * t);  // accelerating at 1 m/s^2
    c.vy.push_back(4.0 + t);
    c.leader_y.push_back(100.0 + 4.0 * t);
    c.leader_vy.push_back(4.0);
  }
  const mf::FollowerPrediction p = mf::constant_velocity_prediction(c);
  double e2 = 0, s2 = 0;
  for (int i = 1; i < 11; ++i) {
    const double t = 0.5 * i;
    EXPECT_DOUBLE_EQ(p.y(i), 10.0 + 4.0 * t);
    e2 += std::pow(0.5 * t * t, 2);
    const double s = 100.0 + 4.0 * t - (10.0 + 4.0 * t + 0.5 * t * t) - 4.5;
    s2 += s * s;
  }
  EXPECT_NEAR(p.errors.rms_position, std::sqrt(e2 / 10), 1e-12);
  EXPECT_NEAR(p.errors.rms_gap, std::sqrt(e2 / 10), 1e-12);
  EXPECT_NEAR(p.errors.relative_gap_error, std::sqrt(e2 / s2), 1e-12);
  EXPECT_EQ(p.errors.rows, 10);
  EXPECT_EQ(p.errors.gap_rows, 10);
}

TEST(IdmFit, BadInputFailsEarly) {
  mp::FollowerCase c = synthetic_follower(truth(), 0.2, 1);
  c.name = "veh-x";
  c.y[40] = kNaN;
  try {
    mf::calibrate_idm({c});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'veh-x': row 40: y"), std::string::npos) << e.what();
  }
  mf::IdmFitOptions o;
  o.solver = "levenberg";
  EXPECT_THROW(mf::calibrate_idm({synthetic_follower(truth(), 0.2, 1)}, o), std::invalid_argument);
  o = {};
  o.starts = 0;
  EXPECT_THROW(mf::calibrate_idm({synthetic_follower(truth(), 0.2, 1)}, o), std::invalid_argument);
}

// Treiber's real follower (61 s, 0.1 s steps, stop-and-go city traffic). The published relative
// gap errors of calibrated IDMs are 11-29 %; the band asserted here is < 35 %, and the IDM must
// beat the constant-velocity baseline by far.
TEST(IdmFit, Veh24RelativeGapErrorIsInTheSensibleBand) {
  const mp::FollowerCase veh24 = read_fcdata(veh24_path(), "veh24");
  ASSERT_EQ(veh24.size(), 613u);
  EXPECT_NEAR(veh24.observed_gap(0), 23.410, 1e-9);
  const mf::IdmEstimate fit = mf::calibrate_idm({veh24});
  ASSERT_TRUE(fit.success()) << fit.solve.solver_message << " " << fit.solve.message;
  // Converged (not merely acceptable), in a few dozen evaluations, with no flag.
  EXPECT_EQ(fit.solve.status, mast::solvers::Status::solved);
  EXPECT_LE(fit.solve.residual_evaluations, 90);
  EXPECT_TRUE(fit.identifiable);
  for (int j = 0; j < mp::kIdmParameters; ++j)
    EXPECT_EQ(fit.uncertainty.flags[static_cast<std::size_t>(j)], mast::solvers::ParameterFlag::none) << j;
  print("veh24, ceres", fit);
  EXPECT_GT(fit.errors.relative_gap_error, 0.01);
  EXPECT_LT(fit.errors.relative_gap_error, 0.35);
  mf::IdmFitOptions o;
  o.solver = "nlopt-bobyqa";
  const mf::IdmEstimate bobyqa = mf::calibrate_idm({veh24}, o);
  ASSERT_TRUE(bobyqa.success()) << bobyqa.solve.message;
  print("veh24, bobyqa", bobyqa);
  EXPECT_NEAR(bobyqa.cost, fit.cost, 1e-3 * fit.cost);
  const mf::FollowerPrediction cv = mf::constant_velocity_prediction(veh24);
  std::printf("veh24, constant velocity: rms position %.3f m, rms gap %.3f m, relative gap error %.4f\n",
              cv.errors.rms_position, cv.errors.rms_gap, cv.errors.relative_gap_error);
  EXPECT_GT(cv.errors.relative_gap_error, 2 * fit.errors.relative_gap_error);
  mf::IdmFitOptions g;
  g.objective = mp::IdmObjective::gap;
  const mf::IdmEstimate gap = mf::calibrate_idm({veh24}, g);
  print("veh24, ceres, gap objective", gap);
  // With a leader on every row the gap residuals are the negated position residuals.
  EXPECT_NEAR(gap.cost, fit.cost, 1e-9 * fit.cost);
  // The log-gap fit puts T on its lower bound (0.1 s), where Ipopt's limited-memory iteration
  // creeps along the bound for its whole budget; BOBYQA ends there cleanly.
  g.objective = mp::IdmObjective::log_gap;
  g.solver = "nlopt-bobyqa";
  const mf::IdmEstimate log_gap = mf::calibrate_idm({veh24}, g);
  ASSERT_TRUE(log_gap.success()) << log_gap.solve.message;
  EXPECT_TRUE(log_gap.at_bound[mp::time_gap]);  // T = 0.1 s, its lower bound: flagged
  EXPECT_TRUE(std::isnan(log_gap.stderrs(mp::time_gap)));
  print("veh24, bobyqa, log-gap objective", log_gap);
  EXPECT_LT(log_gap.errors.relative_gap_error, 0.35);
}

// Ceres fits side by side in threads give the serial results bit for bit: veh24's 5 s windows,
// each calibrated on its own, four threads at a time.
TEST(IdmFit, ConcurrentCeresCalibrationsEqualSerialOnes) {
  const std::vector<mp::FollowerCase> windows = mp::split_into_windows(read_fcdata(veh24_path(), "veh24"), 5.0);
  std::vector<mf::IdmEstimate> serial, parallel(windows.size());
  for (const mp::FollowerCase& w : windows) serial.push_back(mf::calibrate_idm({w}));
  std::vector<std::thread> threads;
  std::atomic<std::size_t> next{0};
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&] {
      for (std::size_t k = next++; k < windows.size(); k = next++) parallel[k] = mf::calibrate_idm({windows[k]});
    });
  for (std::thread& t : threads) t.join();
  for (std::size_t k = 0; k < windows.size(); ++k) {
    EXPECT_EQ(serial[k].values, parallel[k].values) << windows[k].name;
    EXPECT_EQ(serial[k].solve.residual_evaluations, parallel[k].solve.residual_evaluations) << windows[k].name;
    EXPECT_EQ(serial[k].solve.status, parallel[k].solve.status) << windows[k].name;
  }
}

// The baselines on the same windows: veh24 cut into 5 s windows, each predicted from its own
// observed initial state; the IDM calibrated on all windows together must beat constant-velocity
// extrapolation.
TEST(IdmFit, Veh24WindowsIdmBeatsConstantVelocity) {
  const mp::FollowerCase veh24 = read_fcdata(veh24_path(), "veh24");
  const std::vector<mp::FollowerCase> windows = mp::split_into_windows(veh24, 5.0);
  ASSERT_EQ(windows.size(), 13u);
  const mf::IdmEstimate idm = mf::calibrate_idm(windows);
  ASSERT_TRUE(idm.success()) << idm.solve.message;
  print("veh24 in 5 s windows, ceres", idm);
  mf::IdmFitOptions o;
  o.solver = "nlopt-bobyqa";
  const mf::IdmEstimate bobyqa = mf::calibrate_idm(windows, o);
  ASSERT_TRUE(bobyqa.success()) << bobyqa.solve.message;
  print("veh24 in 5 s windows, bobyqa", bobyqa);
  EXPECT_NEAR(bobyqa.cost, idm.cost, 1e-3 * idm.cost);
  std::vector<Eigen::VectorXd> cv;
  for (const mp::FollowerCase& w : windows) cv.push_back(mf::constant_velocity_prediction(w).y);
  const mf::TrajectoryErrors cve = mf::pooled_errors(windows, cv);
  std::printf("veh24 in 5 s windows, constant velocity: rms position %.4f m, rms gap %.4f m, "
              "relative gap error %.4f\n",
              cve.rms_position, cve.rms_gap, cve.relative_gap_error);
  EXPECT_EQ(cve.rows, idm.errors.rows);
  EXPECT_LT(idm.errors.rms_position, cve.rms_position);
  EXPECT_LT(idm.errors.relative_gap_error, cve.relative_gap_error);
}
