#pragma once
// Calibrates the Intelligent Driver Model to observed followers (the longitudinal baseline) with
// the least-squares problem of problems/traffic/idm_calibration.hpp, solved by any back-end of
// solvers/least_squares/ (Ceres's Levenberg-Marquardt by default, Ipopt Gauss-Newton, or an NLopt
// method, derivative-free or global), and reports the estimate the way every mast fit does: the
// Gauss-Newton uncertainty of solvers/least_squares/uncertainty.hpp with its flags (at_bound,
// null_direction, relative_stderr). The standard errors assume independent, equal-variance
// residuals; real car-following residuals are strongly autocorrelated (a simulated trajectory
// drifts), so on real data they are optimistic.
//
// Error measures (every fit and baseline reports all of them):
//   rms_position        sqrt(mean (y_sim - y_obs)^2) over rows after the first, m
//   rms_gap             sqrt(mean (s_sim - s_obs)^2) over those rows with a leader, m
//   relative_gap_error  sqrt(sum (s_sim - s_obs)^2 / sum s_obs^2) over the same rows: Treiber's
//                       relative gap error (calibTraj; Treiber and Kesting 2013), for which 11-29 %
//                       is the published range of calibrated IDMs.
// With a leader, s_sim - s_obs = -(y_sim - y_obs): gap and position errors differ only in the
// rows they cover and in the normalisation.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "mast/problems/traffic/idm_calibration.hpp"
#include "mast/solvers/least_squares/least_squares_solver.hpp"
#include "mast/solvers/least_squares/uncertainty.hpp"

namespace mast::fitting {

struct TrajectoryErrors {
  std::string name;            // case name, or "all" for the pooled errors
  int rows = 0;                // rows compared (every row after the first)
  int gap_rows = 0;            // of those, rows with a leader
  double rms_position = 0;     // m
  double rms_gap = 0;          // m (NaN without gap rows)
  double relative_gap_error = 0;  // dimensionless (NaN without gap rows)
};

/// Errors of a predicted follower position (one value per row of the case).
TrajectoryErrors trajectory_errors(const problems::FollowerCase& c, const Eigen::VectorXd& y_predicted);
/// Pooled over cases: sums of squares over all rows of all cases.
TrajectoryErrors pooled_errors(const std::vector<problems::FollowerCase>& cases,
                               const std::vector<Eigen::VectorXd>& y_predicted);

struct FollowerPrediction {
  Eigen::VectorXd y, v;  // predicted centre position (m) and speed (m/s) at every t
  TrajectoryErrors errors;
};

/// The constant-velocity baseline: y(t) = y(t0) + vy(t0) (t - t0), v = vy(t0).
FollowerPrediction constant_velocity_prediction(const problems::FollowerCase& c);
/// The IDM with given parameters, simulated as in the calibration.
FollowerPrediction idm_prediction(const problems::FollowerCase& c, const problems::IdmParameters& p,
                                  const problems::IdmSimulationOptions& simulation = {});

struct IdmFitOptions {
  std::string solver = "ceres";   // or any solvers::least_squares_solver_names() entry, e.g.
                                  // "ipopt" or "nlopt-bobyqa"; replaces solver_options.solver
  std::array<bool, problems::kIdmParameters> free{true, true, true, true, true};
  problems::IdmParameters start;  // start of free parameters, value of fixed ones
  problems::IdmBounds bounds;
  problems::IdmObjective objective = problems::IdmObjective::position;
  problems::IdmSimulationOptions simulation;
  /// Number of starts: the first from `start`, the others drawn uniformly inside the bounds
  /// (free parameters only) from `seed`; the best successful solve wins. Useful for
  /// derivative-free and global methods and for local methods on multimodal fits.
  int starts = 1;
  std::uint64_t seed = 1;  // also passed to stochastic NLopt methods
  solvers::LeastSquaresOptions solver_options;
  solvers::UncertaintyOptions uncertainty;
};

struct IdmEstimate {
  problems::IdmParameters parameters;
  Eigen::VectorXd values;       // all 5, in IdmParameter order
  Eigen::VectorXd stderrs;      // 5; 0 for fixed parameters, NaN at a bound, +inf along a null
                                // direction (uncertainty.hpp)
  Eigen::MatrixXd correlation;  // 5 x 5; identity on fixed rows and columns
  solvers::Uncertainty uncertainty;  // with the flag of every parameter
  bool identifiable = false;    // no free parameter is flagged null_direction or relative_stderr
  /// Free parameters on a bound (uncertainty.flags == at_bound): their standard errors are not
  /// meaningful (the optimum is not stationary there).
  std::array<bool, problems::kIdmParameters> at_bound{};
  std::vector<int> free;        // indices of the estimated parameters
  TrajectoryErrors errors;      // pooled over the cases
  std::vector<TrajectoryErrors> per_case;
  double cost = 0;              // (1/2) sum r^2 of the fitted objective at the estimate
  int residuals = 0;
  solvers::LeastSquaresResult solve;  // of the best start
  int total_evaluations = 0;    // residual evaluations over all starts
  int starts_run = 0;
  int starts_succeeded = 0;
  bool success() const { return solve.success(); }
};

/// Throws std::invalid_argument for bad cases or options (see problems::idm_problem; also an
/// unknown solver name, starts < 1); a failed solve is reported in .solve, with the standard
/// errors left at 0 and the errors evaluated at the start.
IdmEstimate calibrate_idm(const std::vector<problems::FollowerCase>& cases,
                          const IdmFitOptions& options = {});

}  // namespace mast::fitting
