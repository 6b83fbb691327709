#pragma once
// Identification of the lane-less model's parameters from trajectories (thesis 8.4, where they
// were "chosen manually by trial and error").
//
// A case is a window of observed traffic: the modelled vehicles start from their observed
// states (or from fitted initial states), the others are replayed from the data, and the
// influence graphs are those observed along the trajectory: one edge set per step of length
// `step`, held over the step (as the simulation holds its graph between updates). The weights
// of those edges are recomputed at every step from the simulated positions as
// max(d, min_distance)^-p, normalised (Y: sum 1, X: 1/2 per side); p = 1 is the thesis's rule
// (8.4 item 1) and p is a parameter. The window is integrated with RK4 from the same templated
// right-hand side as the simulation (dynamics/traffic/lane_less_model.hpp), so with the graphs
// of a simulate_lane_less run it reproduces that run (tested), and with Eigen's AutoDiffScalar
// it gives the exact derivatives of every simulated position with respect to the parameters
// (forward mode).
//
// Residuals: for every step k = 1..K (and k = 0 when initial states are fitted) and every
// modelled vehicle, (x_sim - x_obs) / sigma_x and (y_sim - y_obs) / sigma_y.
#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "mast/dynamics/traffic/influence_graphs.hpp"
#include "mast/dynamics/traffic/lane_less_model.hpp"
#include "mast/dynamics/traffic/lane_less_simulation.hpp"
#include "mast/dynamics/traffic/traffic_scene.hpp"
#include "mast/solvers/nlp/autodiff.hpp"
#include "mast/solvers/least_squares/least_squares_problem.hpp"

namespace mast::problems {

namespace traffic = mast::dynamics::traffic;

/// The identifiable parameters, in this order everywhere.
enum class TrafficParameter { k_x, b_x, k_y, b_y, g_y, k_tilde, m, weight_exponent, v_y0 };
inline constexpr int kTrafficParameters = 9;
inline constexpr std::array<const char*, kTrafficParameters> kTrafficParameterNames = {
    "k_x", "b_x", "k_y", "b_y", "g_y", "k_tilde", "m", "weight_exponent", "v_y0"};
/// Units, for reports.
inline constexpr std::array<const char*, kTrafficParameters> kTrafficParameterUnits = {
    "1/s^2", "1/s", "1/s^2", "1/s", "m", "s", "1/s", "1", "m/s"};
/// Parses a name of kTrafficParameterNames; throws std::invalid_argument listing them.
TrafficParameter traffic_parameter(const std::string& name);

/// All nine values; the gains' v_y0 is the pseudo-leader's speed.
struct TrafficParameterValues {
  traffic::LaneLessGains<double> gains;
  double weight_exponent = 1;
  Eigen::VectorXd as_vector() const;  // kTrafficParameters entries in enum order
  /// The nine values; gains.vx_smoothing (not a parameter) is left at its default, 0.
  static TrafficParameterValues from_vector(const Eigen::VectorXd& v);
};

struct IdentificationCase {
  std::string name;
  traffic::TrafficScene scene;      // at t = 0: footprints, modelled flags, observed states
  std::vector<traffic::UnmodelledTrack> tracks;  // replayed vehicles, t relative to the window
  std::vector<traffic::InfluenceGraphs> graphs;  // edge set of step k = 0..K-1
  double step = 0.1;                // s
  int substeps = 1;                 // RK4 steps per graph step
  double leader_y0 = 0;             // m, a_0^y at t = 0
  double min_distance = 0.1;        // m
  std::vector<int> modelled;        // ids in state order (modelled_ids(scene))
  Eigen::MatrixXd observed_x, observed_y;  // (K + 1) x modelled: sample k at t = k step
  double sigma_x = 1, sigma_y = 1;  // m, residual scales

  int steps() const { return static_cast<int>(graphs.size()); }
};

/// Throws std::invalid_argument naming the case and the quantity for: no modelled vehicle,
/// a graph count different from the observed samples minus one, step or sigmas not positive,
/// a graph whose size differs from the scene, a non-finite observation.
void validate(const IdentificationCase& c);

/// Simulated (x, y) of the modelled vehicles at every step (K + 1 rows), templated on the
/// scalar. `state0` holds (x, y, vx, vy) per modelled vehicle in `modelled` order.
template <class Scalar>
struct SimulatedPositions {
  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> x, y;
};

template <class Scalar>
SimulatedPositions<Scalar> simulate_identification_case(
    const IdentificationCase& c, const traffic::LaneLessGains<Scalar>& gains,
    const Scalar& weight_exponent, const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& state0);

/// The observed initial state (x, y, vx, vy per modelled vehicle) from the scene.
Eigen::VectorXd observed_initial_state(const IdentificationCase& c);

/// What is estimated: a subset of the parameters (the rest fixed at `fixed`), and optionally
/// the initial states (then started from the observed ones).
struct IdentificationSetup {
  std::vector<TrafficParameter> free;
  TrafficParameterValues fixed;      // values of the parameters that are not free; start of the free
  bool fit_initial_state = false;
  std::array<double, kTrafficParameters> lower{0.01, 0.0, 0.01, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  std::array<double, kTrafficParameters> upper{20, 20, 20, 20, 50, 5, 5, 4, 60};
};

/// Layout of the estimated vector theta: free parameters first, then 4 states per modelled
/// vehicle of every case when fit_initial_state.
int theta_size(const std::vector<IdentificationCase>& cases, const IdentificationSetup& s);
Eigen::VectorXd theta_start(const std::vector<IdentificationCase>& cases,
                            const IdentificationSetup& s);

/// Forward-mode scalar with derivative vectors on the stack, for up to kBoundedDerivatives
/// unknowns (solvers::AutoDiff beyond).
inline constexpr int kBoundedDerivatives = 48;
template <int Max>
using BoundedAutoDiffOf = Eigen::AutoDiffScalar<Eigen::Matrix<double, Eigen::Dynamic, 1, 0, Max, 1>>;
using BoundedAutoDiff = BoundedAutoDiffOf<kBoundedDerivatives>;
/// For the common case of a few gains and no initial states: copies of 8 doubles, not 48.
inline constexpr int kSmallDerivatives = 8;
using SmallAutoDiff = BoundedAutoDiffOf<kSmallDerivatives>;

/// Residuals of all cases stacked, for theta (any scalar).
template <class Scalar>
Eigen::Matrix<Scalar, Eigen::Dynamic, 1> identification_residuals(
    const std::vector<IdentificationCase>& cases, const IdentificationSetup& s,
    const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& theta);

/// Residuals (into *residuals when given) and their exact Jacobian at theta.
Eigen::MatrixXd identification_jacobian(const std::vector<IdentificationCase>& cases,
                                        const IdentificationSetup& s, const Eigen::VectorXd& theta,
                                        Eigen::VectorXd* residuals = nullptr);

/// The least-squares problem: one parameter block "theta" (theta_size entries: the free
/// parameters within their bounds, then the initial states, unbounded), one residual block
/// "position_errors" (identification_residuals, Jacobian by identification_jacobian). Each entry
/// is scaled by its residual-Jacobian column norm at the start; a column that is numerically
/// zero (a parameter without influence here, e.g. the weight exponent when every list has one
/// edge) keeps scale 1, since 1/|col| would blow its steps up.
struct LaneLessIdentificationProblem {
  solvers::LeastSquaresProblem problem;
  static constexpr const char* kBlock = "theta";
};
LaneLessIdentificationProblem lane_less_identification_problem(
    const std::vector<IdentificationCase>& cases, const IdentificationSetup& s);
/// The same started at `theta0` (multi-start), clamped into the bounds.
LaneLessIdentificationProblem lane_less_identification_problem(
    const std::vector<IdentificationCase>& cases, const IdentificationSetup& s,
    const Eigen::VectorXd& theta0);

/// Edge sets observed along a trajectory: for sample scenes at t = k step (k = 0..K-1), the
/// cones and Algorithm 7.2.1 on the observed positions, with the pseudo-leader at
/// leader_y0 + v_y0 t. Errors carry the sample time.
std::vector<traffic::InfluenceGraphs> observed_graphs(
    const std::vector<traffic::TrafficScene>& scenes, double step,
    const traffic::ConeOptions& cones, traffic::FreeVehicles free_vehicles, double leader_y0,
    double v_y0, double min_distance);

}  // namespace mast::problems
