#pragma once
// Minimum-time transfer of any dynamics/ model between two states with bounded inputs, as an NLP
// by direct collocation with a free final time:
//   minimise T  s.t.  x(0) = x0, x(T) = xf, defects = 0, u_lower <= u <= u_upper, 0 < T <= T_max.
#include <Eigen/Core>
#include <memory>
#include <stdexcept>
#include <string>

#include "mast/problems/time_optimal/collocation_defects.hpp"
#include "mast/problems/time_optimal/collocation_layout.hpp"
#include "mast/solvers/nlp/problem.hpp"

namespace mast::problems {

struct MinTimeSpec {
  Eigen::VectorXd initial_state;
  Eigen::VectorXd final_state;
  Eigen::VectorXd input_lower;
  Eigen::VectorXd input_upper;
  double duration_guess = 1.0;  // s, initial guess only
  double duration_min = 1e-6;   // s, keeps the step h = T/(nodes-1) positive
  double duration_max = 1e3;    // s
  CollocationGrid grid;
};

/// Rows x_p - target = 0 for one collocation point p of the "states" block.
class PointStateConstraint : public solvers::ConstraintBlock {
 public:
  PointStateConstraint(std::string name, std::string states, int point, Eigen::VectorXd target);
  void evaluate(solvers::Blocks x, Eigen::Ref<Eigen::VectorXd> g) const override;
  std::vector<solvers::Nonzero> sparsity(int k) const override;
  void jacobian(solvers::Blocks x, int k, Eigen::Ref<Eigen::VectorXd> values) const override;

 private:
  int point_;
  Eigen::VectorXd target_;
};

/// The objective T, read from the one-entry "duration" block.
class DurationCost : public solvers::CostTerm {
 public:
  explicit DurationCost(std::string duration) : solvers::CostTerm("minimum_time", {std::move(duration)}) {}
  int expected_size(int) const override { return 1; }
  double evaluate(solvers::Blocks x) const override { return x[0](0); }
  void gradient(solvers::Blocks, int, Eigen::Ref<Eigen::VectorXd> grad) const override {
    grad.setOnes();
  }
};

/// A double-integrator transfer from x0 to xf with inputs in the box [-half_width, half_width] on
/// every input, around a guessed duration T (s): the upper bound 100 T + 10 s never binds at the
/// answer, it only keeps the solver's steps finite.
MinTimeSpec box_transfer_spec(const Eigen::VectorXd& x0, const Eigen::VectorXd& xf, double half_width, double T,
                              const CollocationGrid& grid);

/// Checks sizes and bounds of a spec; throws std::invalid_argument naming the field.
void validate_min_time_spec(const MinTimeSpec& spec, int state_size, int input_size);

/// The NLP, with the blocks of CollocationBlocks{} (read the solution with read_trajectory); the
/// initial guess interpolates the states linearly with zero input (clamped to the input
/// bounds), knowing nothing of the answer.
template <class Model>
solvers::Problem min_time_problem(const MinTimeSpec& spec) {
  constexpr int nx = Model::state_size, nu = Model::input_size;
  validate_min_time_spec(spec, nx, nu);
  const int points = spec.grid.points();
  Eigen::VectorXd states(points * nx), inputs(points * nu);
  const Eigen::VectorXd u0 = Eigen::VectorXd::Zero(nu).cwiseMax(spec.input_lower).cwiseMin(spec.input_upper);
  for (int p = 0; p < points; ++p) {
    const double s = spec.grid.fraction(p);
    states.segment(p * nx, nx) = (1 - s) * spec.initial_state + s * spec.final_state;
    inputs.segment(p * nu, nu) = u0;
  }
  const CollocationBlocks b;
  solvers::Problem problem;
  solvers::VariableBlock duration{b.duration, Eigen::VectorXd::Constant(1, spec.duration_min),
                              Eigen::VectorXd::Constant(1, spec.duration_max),
                              Eigen::VectorXd::Constant(1, spec.duration_guess)};
  problem.add_variables(std::move(duration));
  problem.add_variables({b.states, Eigen::VectorXd::Constant(points * nx, -solvers::kInf),
                         Eigen::VectorXd::Constant(points * nx, solvers::kInf), states});
  problem.add_variables({b.inputs, spec.input_lower.replicate(points, 1),
                         spec.input_upper.replicate(points, 1), inputs});
  problem.add_constraint(
      std::make_shared<PointStateConstraint>("initial_state", b.states, 0, spec.initial_state));
  problem.add_constraint(std::make_shared<PointStateConstraint>("final_state", b.states, points - 1,
                                                                spec.final_state));
  problem.add_constraint(
      std::make_shared<CollocationDefects<Model>>(spec.grid, b.duration, b.states, b.inputs));
  problem.add_cost(std::make_shared<DurationCost>(b.duration));
  return problem;
}

}  // namespace mast::problems
