// Windows of trajectory data as identification cases: a simulated run written as trajectories
// and cut into a window is reproduced by the case's simulator with the true parameters, the
// metrics (8.4)-(8.7) have their closed forms, and bad windows are named.
#include <gtest/gtest.h>

#include <cmath>

#include "mast/dynamics/traffic/lane_less_simulation.hpp"
#include "mast/fitting/traffic/fit_lane_less.hpp"

namespace {

namespace tr = mast::dynamics::traffic;
namespace mf = mast::fitting;

// Four cars and a replayed one; the pseudo-leader far out of range, so that cars with nothing
// in their cone drive at the preferred speed, as in a window cut from data.
struct SimulatedRun {
  tr::TrafficScene scene;
  tr::LaneLessOptions options;
  tr::LaneLessTrace trace;
};

SimulatedRun simulate() {
  SimulatedRun r;
  r.scene.road.width = 12;
  auto car = [](double x, double y, double vy, bool modelled = true) {
    tr::Vehicle v;
    v.x = x, v.y = y, v.vy = vy, v.modelled = modelled;
    return v;
  };
  r.scene.vehicles = {car(4, 60, 12), car(8, 40, 10, false), car(5, 30, 11), car(9, 15, 12), car(3, 5, 12)};
  r.options.cones.aov_y = 40 * M_PI / 180;
  r.options.cones.range_y = 50;
  r.options.free_vehicles = tr::FreeVehicles::preferred_speed;
  r.options.leader_y0 = 1e5;
  r.options.gains.k_y = 0.5, r.options.gains.b_y = 1.0, r.options.gains.g_y = 8, r.options.gains.v_y0 = 13;
  r.options.gains.k_x = 0.4, r.options.gains.b_x = 1.2;
  r.options.duration = 6;
  r.options.step = 0.1;
  r.options.output_interval = 0.1;
  r.trace = tr::simulate_lane_less(r.scene, {}, r.options);
  return r;
}

// The run as trajectory data with ids 10, 11, ... and times offset by 100 s.
mf::TrajectorySet as_data(const SimulatedRun& r) {
  mf::TrajectorySet set;
  set.source = "simulated.csv";
  set.road_width = r.scene.road.width;
  for (int i = 0; i < r.scene.size(); ++i) {
    mf::VehicleTrajectory v;
    v.id = 10 + i;
    for (const auto& s : r.trace.samples) {
      const auto& veh = s.vehicles[static_cast<std::size_t>(i)];
      v.t.push_back(100 + s.t);
      v.x.push_back(veh.x), v.y.push_back(veh.y), v.vx.push_back(veh.vx), v.vy.push_back(veh.vy);
    }
    set.vehicles.push_back(v);
  }
  return set;
}

TEST(WindowCase, ReproducesTheRunThatMadeTheData) {
  const SimulatedRun r = simulate();
  mf::CaseOptions o;
  o.t0 = 101.0;  // a window inside the data: its start state comes from the data
  o.duration = 4.0;
  o.replayed = {11};
  o.cones = r.options.cones;
  const mf::WindowCase w = mf::make_window_case(as_data(r), o, "sim");
  ASSERT_EQ(w.c.steps(), 40);
  ASSERT_EQ(w.c.modelled.size(), 4u);
  EXPECT_EQ(w.data_id, (std::vector<int>{10, 11, 12, 13, 14}));
  mast::problems::TrafficParameterValues truth;
  truth.gains = r.options.gains;
  const auto p = mf::predict_case(w.c, truth);
  const auto e = mf::prediction_errors(w.c, p.x, p.y);
  EXPECT_LT(e.x.max_abs, 1e-6);
  EXPECT_LT(e.y.max_abs, 1e-6);
  EXPECT_GT(e.gap_samples, 0);
  // Constant velocity does not follow the decelerating and steering cars.
  const auto cv = mf::constant_velocity_errors(w.c);
  EXPECT_GT(cv.y.max_abs, 0.1);
}

TEST(WindowCase, MetricsHaveTheirClosedForms) {
  const SimulatedRun r = simulate();
  mf::CaseOptions o;
  o.t0 = 100.0, o.duration = 2.0, o.replayed = {11}, o.cones = r.options.cones;
  const auto w = mf::make_window_case(as_data(r), o, "sim");
  // Errors of 1 m across for every vehicle, and 2 m along for vehicle 0 only.
  Eigen::MatrixXd x = w.c.observed_x.array() + 1.0, y = w.c.observed_y;
  y.col(0).array() += 2.0;
  const auto e = mf::prediction_errors(w.c, x, y);
  const double n = 4;
  EXPECT_NEAR(e.x.rms, 1.0, 1e-12);
  EXPECT_NEAR(e.x.rmsc, 1.0, 1e-12);
  EXPECT_NEAR(e.x.avg_abs, 1.0, 1e-12);
  EXPECT_NEAR(e.x.rms_thesis_t[3], std::sqrt(n) / n, 1e-12);  // (8.4) as printed: sqrt(sum)/n_c
  EXPECT_NEAR(e.y.rms, std::sqrt(4.0 / n), 1e-12);
  EXPECT_NEAR(e.y.avg_abs, 2.0 / n, 1e-12);
  EXPECT_NEAR(e.y.max_abs, 2.0, 1e-12);
  EXPECT_NEAR(e.y.vehicle_avg_abs[0], 2.0, 1e-12);
  EXPECT_NEAR(e.y.vehicle_max_abs[1], 0.0, 1e-12);
}

TEST(WindowCase, BadWindowsNameTheSourceAndTheWindow) {
  const SimulatedRun r = simulate();
  mf::CaseOptions o;
  o.cones = r.options.cones;
  o.t0 = 103, o.duration = 10;  // beyond the data: nobody is observed throughout
  try {
    mf::make_window_case(as_data(r), o, "late");
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("simulated.csv"), std::string::npos) << m;
    EXPECT_NE(m.find("'late'"), std::string::npos) << m;
  }
  o.t0 = 100, o.duration = 2, o.modelled = {99};
  EXPECT_THROW(mf::make_window_case(as_data(r), o, "unknown"), std::invalid_argument);
}

}  // namespace
