#pragma once
// The one-axis time-optimal transfer (thesis (3.18)) solved numerically: the double integrator's
// minimum-time NLP by collocation, solved by an NLP back-end. An independent check of the
// closed form in solvers/closed_form.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "mast/problems/time_optimal/min_time_problem.hpp"
#include "mast/solvers/nlp/solver.hpp"

namespace mast::problems {

struct CollocationTransfer {
  solvers::Result result;
  double duration = 0;     // s
  double switch_time = 0;  // s, first sign change of the input (linear between points);
                           // equal to duration when the input never changes sign
  int u_first = 0;         // sign of the input at the start: +1, -1 (0 if it is zero)
  Eigen::VectorXd t, x, v, u;  // at the collocation points
  int starts = 0;              // local solves tried
  int successful_starts = 0;   // of which succeeded; the shortest success is returned
};

/// From (x0, v0) to (xf, vf) with |u| <= accel_max (m/s^2). One local solve per entry of
/// guess_scales, each from a cubic guess over a duration (the scale times a rough estimate that
/// does not use the closed form); the shortest successful solve is returned, or the first one
/// when none succeeds. Throws std::invalid_argument for accel_max <= 0, non-finite states or a
/// bad grid; a failed solve is reported in result.status.
CollocationTransfer min_time_by_collocation(double x0, double v0, double xf, double vf,
                                            double accel_max, const CollocationGrid& grid,
                                            const std::string& solver = "ipopt",
                                            const solvers::SolverOptions& options = {},
                                            const std::vector<double>& guess_scales = {0.25, 1.0, 4.0});

}  // namespace mast::problems
