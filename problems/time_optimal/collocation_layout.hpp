#pragma once
// The variables of a collocation NLP by type: the names of one phase's three blocks
// (duration, states, inputs), the solution read back as a trajectory with one row per point,
// a trajectory written as the initial guess, and the one initial guess every
// double-integrator transfer starts from: the cubic through both end states.
//
// Block layout (min_time_problem and the follower's multi-phase problem): "duration" holds T;
// "states" holds the state of point 0, then point 1, ... (state_size entries each); "inputs"
// the same with input_size entries per point.
#include <Eigen/Core>
#include <string>

#include "mast/problems/time_optimal/collocation_defects.hpp"
#include "mast/solvers/nlp/problem.hpp"

namespace mast::problems {

/// The name of block `what` of phase k of a multi-phase problem: "what_k".
std::string phase_block(const std::string& what, int k);

struct CollocationBlocks {
  std::string duration = "duration", states = "states", inputs = "inputs";
  /// The blocks of phase k of a multi-phase problem: "duration_k", "states_k", "inputs_k".
  static CollocationBlocks phase(int k);
};

struct CollocationTrajectory {
  double duration = 0;     // s
  Eigen::MatrixXd states;  // one row per point: the model's state
  Eigen::MatrixXd inputs;  // one row per point: the model's input
};

/// The trajectory of one phase in the solution x of `problem`; throws std::invalid_argument
/// when a block is missing or its size is not a multiple of state_size or input_size.
CollocationTrajectory read_trajectory(const solvers::Problem& problem, const Eigen::VectorXd& x,
                                      const CollocationBlocks& blocks, int state_size, int input_size);

/// Writes the trajectory's states, inputs and duration as the phase's initial guess.
void set_initial_trajectory(solvers::Problem& problem, const CollocationTrajectory& guess,
                            const CollocationBlocks& blocks = {});

/// The cubic through position p0, velocity v0 at time 0 and pf, vf at time T (one entry per
/// axis), at the fraction s = t / T of the way: the Hermite basis in s. Its acceleration is what
/// a double integrator needs to follow it; callers clamp it into their input set.
struct CubicPoint {
  Eigen::VectorXd position, velocity, acceleration;
};
CubicPoint cubic_between(const Eigen::VectorXd& p0, const Eigen::VectorXd& v0, const Eigen::VectorXd& pf,
                         const Eigen::VectorXd& vf, double T, double s);

/// The cubic sampled at the grid's points over duration T, as a double-integrator trajectory:
/// states [positions, velocities], inputs the acceleration (not clamped).
CollocationTrajectory cubic_guess(const CollocationGrid& grid, double T, const Eigen::VectorXd& p0,
                                  const Eigen::VectorXd& v0, const Eigen::VectorXd& pf, const Eigen::VectorXd& vf);

}  // namespace mast::problems
