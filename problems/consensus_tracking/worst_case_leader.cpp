#include "mast/problems/consensus_tracking/worst_case_leader.hpp"

#include <functional>
#include <memory>
#include <random>
#include <stdexcept>

#include "mast/problems/consensus_tracking/exact_tree_simulation.hpp"
#include "mast/solvers/nlp/function_cost.hpp"
#include "mast/solvers/nlp/problem.hpp"
#include "mast/solvers/nlp/solver.hpp"

namespace mast::problems {
namespace {

using Input = dynamics::PiecewiseConstantInput;
using Parameterisation = std::function<Input(const Eigen::VectorXd&)>;

// Evaluates candidate inputs and remembers the best one seen by any solve.
struct Search {
  const PursuitTree* tree;
  const std::vector<AxisState>* states;
  int target = -1;  // index into run.links, -1 for the consensus time
  long evaluations = 0;
  double best_time = -1;
  Input best_input;
  Parameterisation to_input;

  double time_of(const Eigen::VectorXd& x) {
    ++evaluations;
    Input input = to_input(x);
    const ExactTreeRun run = simulate_tree_exact(*tree, *states, input);
    // The law captures every link in finite time; a run that reaches the simulator's horizon
    // counts as that horizon (the search then reports it, it is not hidden).
    double t = ExactTreeOptions{}.horizon_s;
    if (target < 0 ? run.all_captured : run.links[target].capture_time >= 0)
      t = target < 0 ? run.consensus_time : run.links[target].capture_time;
    if (t > best_time) {
      best_time = t;
      best_input = std::move(input);
    }
    return t;
  }
};

// Alternating +-beta0 segments of the given lengths, then the next sign for ever.
Input bang_bang(const Eigen::VectorXd& lengths, double first, double beta0) {
  Input in{{}, {first * beta0}};
  double t = 0, sign = first;
  for (int k = 0; k < lengths.size(); ++k) {
    t += lengths(k);
    sign = -sign;
    if (lengths(k) <= 0 && k > 0) {  // a zero-length segment: undo the previous switch
      if (!in.switch_times.empty() && in.switch_times.back() == t) {
        in.switch_times.pop_back();
        in.values.pop_back();
        continue;
      }
    }
    if (t <= 0) {  // the first segment has zero length: start with the other sign
      in.values.back() = sign * beta0;
      continue;
    }
    if (!in.switch_times.empty() && t <= in.switch_times.back()) continue;
    in.switch_times.push_back(t);
    in.values.push_back(sign * beta0);
  }
  return in;
}

Input on_grid(const Eigen::VectorXd& u, double horizon) {
  Input in;
  const int n = static_cast<int>(u.size());
  for (int k = 1; k < n; ++k) in.switch_times.push_back(horizon * k / n);
  in.values.assign(u.data(), u.data() + n);
  return in;
}

// The grid values whose intervals' midpoints see the given input.
Eigen::VectorXd grid_values(const Input& in, int pieces, double horizon) {
  Eigen::VectorXd u(pieces);
  for (int k = 0; k < pieces; ++k) u(k) = in.at(horizon * (k + 0.5) / pieces);
  return u;
}

}  // namespace

WorstCaseLeaderResult worst_case_leader(const PursuitTree& tree,
                                        const std::vector<AxisState>& states,
                                        const WorstCaseLeaderSpec& spec) {
  validate_pursuit_tree(tree);
  if (spec.pieces < 1 || spec.switches < 0)
    throw std::invalid_argument("worst_case_leader: pieces = " + std::to_string(spec.pieces) +
                                " must be >= 1 and switches = " + std::to_string(spec.switches) +
                                " >= 0");
  const double beta0 = tree.accel_bound[tree.leader];
  if (!(beta0 > 0))
    throw std::invalid_argument("worst_case_leader: the leader's bound beta_0 = " +
                                std::to_string(beta0) + " m/s^2 leaves no input to search");
  auto search = std::make_shared<Search>();
  search->tree = &tree;
  search->states = &states;
  if (spec.target_follower >= 0) {
    const auto order = top_down_order(tree);
    for (std::size_t k = 1; k < order.size(); ++k)
      if (order[k] == spec.target_follower) search->target = static_cast<int>(k) - 1;
    if (search->target < 0)
      throw std::invalid_argument("worst_case_leader: agent " +
                                  std::to_string(spec.target_follower) +
                                  " is not a follower of the tree");
  }
  const auto still = simulate_tree_exact(tree, states, Input::constant(0));
  const double t_still = search->target < 0 ? still.consensus_time
                                            : still.links[search->target].capture_time;
  double horizon = 2 * std::max(t_still, 1e-3);

  WorstCaseLeaderResult result;
  std::mt19937_64 rng(spec.seed);
  std::uniform_real_distribution<double> uniform(-beta0, beta0);
  solvers::SolverOptions global, local;
  global.max_evaluations = spec.global_evaluations;
  global.seed = spec.seed;
  local.max_evaluations = spec.local_evaluations;
  local.tolerance = 1e-10;
  const auto solve = [&](const std::string& method, const solvers::SolverOptions& options,
                         const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                         const Eigen::VectorXd& start) {
    solvers::Problem problem;
    problem.add_variables({"leader_input", lower, upper, start});
    // Minimised: minus the capture time (derivative-free methods only).
    problem.add_cost(std::make_shared<solvers::FunctionCost>(
        "negative_capture_time", "leader_input",
        [search](const Eigen::VectorXd& u) { return -search->time_of(u); }));
    result.solves.push_back(solvers::make_solver(method, options)->solve(problem));
  };
  for (int doubling = 0; doubling <= spec.max_horizon_doublings; ++doubling) {
    // 1. Bang-bang with free switch times, each first sign.
    if (spec.switches > 0) {
      const Eigen::VectorXd lo = Eigen::VectorXd::Zero(spec.switches);
      const Eigen::VectorXd hi = Eigen::VectorXd::Constant(spec.switches, horizon);
      for (double first : {1.0, -1.0}) {
        search->to_input = [first, beta0](const Eigen::VectorXd& x) { return bang_bang(x, first, beta0); };
        solve(spec.global_method, global, lo, hi, Eigen::VectorXd::Constant(spec.switches, horizon / (2 * spec.switches)));
        // Polish from the best bang-bang point of this sign: the last solve's x.
        solve(spec.local_method, local, lo, hi, result.solves.back().x);
      }
    }
    // 2. Piecewise constant on the grid.
    const Eigen::VectorXd lo = Eigen::VectorXd::Constant(spec.pieces, -beta0);
    const Eigen::VectorXd hi = Eigen::VectorXd::Constant(spec.pieces, beta0);
    search->to_input = [horizon](const Eigen::VectorXd& x) { return on_grid(x, horizon); };
    solve(spec.global_method, global, lo, hi, Eigen::VectorXd::Zero(spec.pieces));
    solve(spec.local_method, local, lo, hi, grid_values(search->best_input, spec.pieces, horizon));
    for (int r = 0; r < spec.random_starts; ++r) {
      Eigen::VectorXd start(spec.pieces);
      for (int j = 0; j < spec.pieces; ++j) start(j) = uniform(rng);
      solve(spec.local_method, local, lo, hi, start);
    }
    result.horizon_s = horizon;
    if (search->best_time < 0.9 * horizon) break;
    horizon *= 2;
  }
  result.worst_time = search->best_time;
  result.input = search->best_input;
  result.evaluations = search->evaluations;
  return result;
}

}  // namespace mast::problems
