#pragma once
// Beyond the thesis: a planar follower with a Euclidean input bound ||u_i|| <= beta against a
// leader bounded per axis, |u_0x|, |u_0y| <= beta_0 (the box Q). docs/euclidean_min_max.md has
// the derivation; in short (Pontryagin's first direct method, matched inputs z'' = u_i - u_0):
// the follower cancels the leader's current input and keeps the residual w = u_i - u_0 in the
// geometric difference
//     W = D(beta) - Q = {w : w + q in D(beta) for all q in Q}
//       = intersection of the four discs of radius beta centred at (+-beta_0, +-beta_0),
// non-empty with interior iff beta > sqrt(2) beta_0. T_E, the minimum time of z'' = w, w in W,
// from (z0, zdot0) to the origin, is a time the follower can GUARANTEE (u_i = u_0 + w*(t)); it
// is an upper value of the game. Whether the leader can always force T_E is not claimed.
//
// T_E is computed by collocation (DoubleIntegrator<2>) with four constraints per point,
// ||w - c_j||^2 <= beta^2, from several initial guesses; the box follower set [-beta, beta]^2
// gives the box W of half-width beta - beta_0, whose time is the thesis's per-axis min-max
// time (per_axis_min_max_time), which checks the method.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "mast/problems/time_optimal/collocation_defects.hpp"
#include "mast/solvers/nlp/problem.hpp"
#include "mast/solvers/nlp/result.hpp"
#include "mast/solvers/nlp/solver.hpp"

namespace mast::problems {

/// The follower's input set: the disc ||u|| <= beta, or the box |u_x|, |u_y| <= beta.
enum class FollowerInputSet { disc, box };

/// The thesis's per-axis min-max capture time of a planar link, in s: max over the axes of
/// solvers::worst_case_capture with follower bound beta and leader bound beta_0 per axis
/// (m/s^2); for beta_0 = 0 the plain time-optimal transfer with bound beta. Throws
/// std::invalid_argument unless beta > beta_0 >= 0 are finite and the states finite.
double per_axis_min_max_time(const Eigen::Vector2d& z0, const Eigen::Vector2d& zdot0,
                             double accel_bound_follower, double accel_bound_leader);

/// Rows ||w_p - c_j||^2 <= beta^2 for every point p and corner c_j = (+-beta_0, +-beta_0) of
/// the "inputs" block (w_x, w_y per point): w_p + q lies in D(beta) for every leader input q.
/// Exact Jacobian: 2 (w_p - c_j), two nonzeros per row.
class DiscDifferenceConstraint final : public solvers::ConstraintBlock {
 public:
  DiscDifferenceConstraint(std::string inputs, int points, double accel_bound_follower,
                           double accel_bound_leader);
  int expected_size(int) const override { return 2 * points_; }
  void evaluate(solvers::Blocks x, Eigen::Ref<Eigen::VectorXd> g) const override;
  std::vector<solvers::Nonzero> sparsity(int k) const override;
  void jacobian(solvers::Blocks x, int k, Eigen::Ref<Eigen::VectorXd> values) const override;

 private:
  int points_;
  Eigen::Matrix<double, 2, 4> corners_;  // m/s^2
};

/// Throws std::invalid_argument naming the quantity, its value and the limit: states finite,
/// beta_0 finite and >= 0, beta finite and > sqrt(2) beta_0 (Disc) or > beta_0 (Box), grid with
/// at least 3 nodes.
void validate_euclidean_min_max(const Eigen::Vector2d& z0, const Eigen::Vector2d& zdot0,
                                double accel_bound_follower, double accel_bound_leader,
                                FollowerInputSet set, const CollocationGrid& grid);

/// The NLP (blocks "duration", "states", "inputs" of min_time_problem<DoubleIntegrator<2>>, plus
/// "residual_in_difference" for the Disc set): minimise T s.t. z(0) = (z0, zdot0), z(T) = 0,
/// w in W at every point. W's bounding box, |w_x|, |w_y| <= sqrt(beta^2 - beta_0^2) - beta_0
/// (Disc) or beta - beta_0 (Box), is given as variable bounds. Initial guess: the cubic through
/// both ends over duration_guess (s), its acceleration pulled into W.
solvers::Problem euclidean_min_max_problem(const Eigen::Vector2d& z0, const Eigen::Vector2d& zdot0,
                                       double accel_bound_follower, double accel_bound_leader,
                                       FollowerInputSet set, const CollocationGrid& grid,
                                       double duration_guess);

struct EuclideanMinMax {
  solvers::Result result;           // of the returned solve
  double duration = 0;          // T_E, s
  Eigen::VectorXd t;            // s, at the collocation points
  Eigen::MatrixX2d z, zdot, w;  // m, m/s, m/s^2 per point (rows) and axis (columns)
  int starts = 0;
  int successful_starts = 0;  // the shortest success is returned, else the first start
};

/// T_E by collocation, keeping the shortest successful local solve. Disc set: the first start
/// is a feasible point from the closed form (each axis bang-bang with bound beta/sqrt(2) -
/// beta_0, a box inside W, duration T_box(beta/sqrt(2))), then one start per entry of
/// guess_scales from the cubic guess over that scale times a rough duration that does not use
/// the answer. Box set: the cubic starts only. Validates like validate_euclidean_min_max; a
/// failed solve is reported in result.status.
EuclideanMinMax euclidean_min_max_time(const Eigen::Vector2d& z0, const Eigen::Vector2d& zdot0,
                                       double accel_bound_follower, double accel_bound_leader,
                                       const CollocationGrid& grid,
                                       FollowerInputSet set = FollowerInputSet::disc,
                                       const std::string& solver = "ipopt",
                                       const solvers::SolverOptions& options = {},
                                       const std::vector<double>& guess_scales = {1.0});

}  // namespace mast::problems
