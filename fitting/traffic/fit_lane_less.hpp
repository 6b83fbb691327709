#pragma once
// Identification of the lane-less model from trajectories: windows cut from
// a TrajectorySet become IdentificationCases (problems/traffic/lane_less_identification.hpp),
// the parameters are estimated by the least-squares layer (Ceres's Levenberg-Marquardt on exact
// derivatives by default, Ipopt Gauss-Newton, or any NLopt method, with multiple starts), and
// predictions are scored with the thesis's metrics (8.4)-(8.7) and the per-vehicle errors of
// Tables 8.2-8.3, beside the constant-velocity baseline.
//
// Standard errors and flags come from solvers/least_squares/uncertainty.hpp (Gauss-Newton, from
// the SVD of the equilibrated Jacobian of the scaled residuals). They assume independent errors
// of the stated relative scales (sigma_x, sigma_y); errors correlated in time (e.g. a shaking
// camera that moves every vehicle of a frame together) make them optimistic.
#include <functional>
#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "mast/fitting/traffic_data/trajectory_set.hpp"
#include "mast/problems/traffic/lane_less_identification.hpp"
#include "mast/solvers/least_squares/least_squares_solver.hpp"
#include "mast/solvers/least_squares/uncertainty.hpp"

namespace mast::fitting {

namespace traffic = mast::dynamics::traffic;

/// How a window of data becomes a case.
struct CaseOptions {
  double t0 = 0;            // s, start of the window (data time)
  double duration = 15;     // s
  double step = 0.1;        // s, graph and sample step
  double road_width = 0;    // m; 0: the data's road_width
  std::vector<int> replayed;  // data ids replayed from the data; every other vehicle present
                              // over the whole window is modelled
  std::vector<int> modelled;  // if not empty: only these data ids are modelled, every other
                              // vehicle present over the window is replayed
  std::vector<int> only;    // if not empty: only these data ids take part (modelled or replayed)
  traffic::ConeOptions cones;  // range_y (finite) bounds who sees whom; the pseudo-leader is
                               // put beyond it, so vehicles with nothing ahead drive at v_y0
  double min_distance = 0.1;   // m
  double sigma_x = 1, sigma_y = 1;  // m, residual scales
};

/// The window as a case: positions on the grid t0 + k step by linear interpolation, the initial
/// velocities from the data (or estimated), graphs observed at every step, the pseudo-leader
/// out of range (range_y + 1 m beyond the foremost position of the window; range_y must be
/// finite). Vehicles not observed over the whole
/// window are left out (listed in `dropped`). `data_id` maps case ids to data ids. Throws
/// std::invalid_argument naming the source and the window when no vehicle is modelled, an id of
/// modelled, replayed or only is not observed throughout, the window leaves the data, range_y is
/// not finite, or a footprint is off the road (vehicle, time, position).
struct WindowCase {
  problems::IdentificationCase c;
  std::vector<int> data_id;   // case id -> data id
  std::vector<int> dropped;   // data ids seen in the window but not throughout it
};
WindowCase make_window_case(const TrajectorySet& set, const CaseOptions& options,
                            const std::string& name);

/// Errors along one axis of a prediction (positions at steps 1..K of each modelled vehicle).
struct AxisErrors {
  std::vector<double> rms_t;         // m, usual RMS over vehicles at each step (errata 9, docs/errata.md)
  std::vector<double> rms_thesis_t;  // m, (8.4) as printed: sqrt(sum e^2) / n_c
  double rmsc = 0;       // m, mean of rms_t over steps (8.5)
  double avg_abs = 0;    // m, (8.6)
  double max_abs = 0;    // m, (8.7)
  double rms = 0;        // m, RMS over every residual
  std::vector<double> vehicle_avg_abs, vehicle_max_abs;  // m, Tables 8.2-8.3
};

struct PredictionErrors {
  AxisErrors x, y;
  double gap_rms = 0;       // m, RMS error of the bumper-to-bumper gap to the vehicle leader
                            // with the largest Y weight in the observed graph
  double gap_relative = 0;  // sqrt(sum (s_sim - s_obs)^2 / sum s_obs^2) (Treiber's measure)
  int gap_samples = 0;      // (vehicle, step) pairs with a vehicle leader
};

/// Scores simulated positions ((K + 1) x modelled, row 0 the start) against the case.
PredictionErrors prediction_errors(const problems::IdentificationCase& c, const Eigen::MatrixXd& x,
                                   const Eigen::MatrixXd& y);
/// Constant-velocity extrapolation from the observed initial states.
PredictionErrors constant_velocity_errors(const problems::IdentificationCase& c);

struct LaneLessFitOptions {
  std::string solver = "ceres";   // or any name of solvers::least_squares_solver_names();
                                  // replaces solver_options.solver
  solvers::LeastSquaresOptions solver_options;
  solvers::UncertaintyOptions uncertainty;
  int starts = 1;                 // > 1: more starts, uniform in the bounds of the free parameters
  std::uint64_t seed = 1;
  /// Called before each start with (start index from 0, starts): for progress displays.
  std::function<void(int, int)> on_start;
};

struct LaneLessEstimate {
  problems::TrafficParameterValues values;     // all nine, the free ones estimated
  std::vector<problems::TrafficParameter> free;
  Eigen::VectorXd estimate, stderrs;           // free parameters, in `free` order (stderr NaN
                                               // at a bound, +inf along a null direction)
  Eigen::MatrixXd correlation;                 // free x free
  std::vector<solvers::ParameterFlag> flags;   // free parameters, in `free` order
  solvers::Uncertainty uncertainty;            // over the whole of theta
  Eigen::VectorXd theta;                       // the whole estimated vector
  solvers::LeastSquaresResult solve;           // the best start's result
  int starts_run = 0, evaluations = 0;         // all starts together (residual evaluations)
  double residual_scale = 0;                   // s of the Gauss-Newton covariance
  std::string message;                         // why standard errors are missing, if they are
  bool success() const { return solve.success(); }
};

/// Estimates the free parameters on the cases (stacked). Throws std::invalid_argument for bad
/// cases; a failed solve is reported in .solve with the standard errors left NaN.
LaneLessEstimate fit_lane_less(const std::vector<problems::IdentificationCase>& cases,
                               const problems::IdentificationSetup& setup,
                               const LaneLessFitOptions& options = {});

/// Profile-likelihood interval (solvers::profile_interval) of free parameter `q` (an index into
/// setup.free) of a successful estimate, every other entry of theta re-optimised at each point,
/// with the fit's solver. Throws std::invalid_argument for q out of range or a failed estimate.
solvers::ProfileInterval lane_less_profile(const std::vector<problems::IdentificationCase>& cases,
                                           const problems::IdentificationSetup& setup,
                                           const LaneLessEstimate& estimate, int q,
                                           const LaneLessFitOptions& options = {},
                                           const solvers::ProfileOptions& profile = {});

/// Simulated (x, y) of a case at estimated values; with `theta` from a fit with fitted initial
/// states, `case_index` picks that case's states (else the observed ones are used).
struct CasePrediction {
  Eigen::MatrixXd x, y;
};
CasePrediction predict_case(const problems::IdentificationCase& c,
                            const problems::TrafficParameterValues& values,
                            const Eigen::VectorXd* initial_state = nullptr);
/// The initial state of case `case_index` inside theta (fit_initial_state), else observed.
Eigen::VectorXd initial_state_of(const std::vector<problems::IdentificationCase>& cases,
                                 const problems::IdentificationSetup& setup,
                                 const Eigen::VectorXd& theta, std::size_t case_index);

}  // namespace mast::fitting
