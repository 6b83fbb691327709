#include "mast/problems/time_optimal/min_time_problem.hpp"

#include <cmath>

namespace mast::problems {

MinTimeSpec box_transfer_spec(const Eigen::VectorXd& x0, const Eigen::VectorXd& xf, double half_width, double T,
                              const CollocationGrid& grid) {
  MinTimeSpec spec;
  spec.initial_state = x0;
  spec.final_state = xf;
  const Eigen::Index inputs = x0.size() / 2;  // double integrators: one input per axis
  spec.input_lower = Eigen::VectorXd::Constant(inputs, -half_width);
  spec.input_upper = Eigen::VectorXd::Constant(inputs, half_width);
  spec.duration_guess = T;
  spec.duration_max = 100.0 * T + 10.0;
  spec.grid = grid;
  return spec;
}

PointStateConstraint::PointStateConstraint(std::string name, std::string states, int point,
                                           Eigen::VectorXd target)
    : solvers::ConstraintBlock(std::move(name), {std::move(states)},
                           Eigen::VectorXd::Zero(target.size()), Eigen::VectorXd::Zero(target.size())),
      point_(point),
      target_(std::move(target)) {}

void PointStateConstraint::evaluate(solvers::Blocks x, Eigen::Ref<Eigen::VectorXd> g) const {
  const auto n = target_.size();
  g = x[0].segment(point_ * n, n) - target_;
}

std::vector<solvers::Nonzero> PointStateConstraint::sparsity(int) const {
  std::vector<solvers::Nonzero> nz;
  const int n = static_cast<int>(target_.size());
  for (int i = 0; i < n; ++i) nz.push_back({i, point_ * n + i});
  return nz;
}

void PointStateConstraint::jacobian(solvers::Blocks, int, Eigen::Ref<Eigen::VectorXd> values) const {
  values.setOnes();
}

void validate_min_time_spec(const MinTimeSpec& spec, int nx, int nu) {
  const auto need = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("minimum-time problem: " + what);
  };
  need(spec.initial_state.size() == nx, "initial_state has " + std::to_string(spec.initial_state.size()) +
                                            " entries, the model has " + std::to_string(nx) + " states");
  need(spec.final_state.size() == nx, "final_state has " + std::to_string(spec.final_state.size()) +
                                          " entries, the model has " + std::to_string(nx) + " states");
  need(spec.input_lower.size() == nu && spec.input_upper.size() == nu,
       "input bounds need " + std::to_string(nu) + " entries");
  need(spec.initial_state.allFinite() && spec.final_state.allFinite(), "states must be finite");
  need((spec.input_lower.array() < spec.input_upper.array()).all(),
       "every input_lower must be < input_upper");
  need(spec.grid.nodes >= 3, "grid.nodes = " + std::to_string(spec.grid.nodes) + " must be >= 3");
  need(spec.duration_min > 0 && spec.duration_min < spec.duration_max,
       "need 0 < duration_min < duration_max");
  need(std::isfinite(spec.duration_guess) && spec.duration_guess >= spec.duration_min &&
           spec.duration_guess <= spec.duration_max,
       "duration_guess must lie in [duration_min, duration_max]");
}

}  // namespace mast::problems
