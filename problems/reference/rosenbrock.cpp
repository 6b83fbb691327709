// Rosenbrock's banana valley: f = 100 (x2 - x1^2)^2 + (1 - x1)^2, unconstrained,
// x0 = (-1.2, 1), f* = 0 at (1, 1). A curved valley that punishes poor step control.
#include "mast/problems/reference/reference_problem.hpp"
#include "mast/solvers/nlp/autodiff.hpp"

namespace mast::problems::reference {

namespace {

struct RosenbrockCost {
  template <class T>
  T operator()(const std::vector<solvers::Vec<T>>& b) const {
    const auto& x = b[0];
    const T valley = x[1] - x[0] * x[0];
    const T offset = 1.0 - x[0];
    return 100.0 * valley * valley + offset * offset;
  }
};

}  // namespace

ReferenceProblem rosenbrock(Bounds bounds) {
  ReferenceProblem r;
  r.name = "rosenbrock";
  const double box = bounds == Bounds::search_box ? 5.0 : solvers::kInf;
  r.problem.add_variables(solvers::variables("x", Eigen::Vector2d(-1.2, 1.0), -box, box));
  r.problem.add_cost(solvers::autodiff_cost("rosenbrock", {{"x", 2}}, RosenbrockCost{}));
  r.optimal_f = 0.0;
  r.optimal_x = Eigen::Vector2d(1.0, 1.0);
  r.solvers = {"ipopt", "nlopt-slsqp", "nlopt-mma", "nlopt-ccsaq", "nlopt-cobyla", "nlopt-bobyqa", "nlopt-lbfgs"};
  if (bounds == Bounds::search_box)
    r.solvers.insert(r.solvers.end(), {"nlopt-isres", "nlopt-direct", "nlopt-crs2"});
  r.notes = "H. H. Rosenbrock, Comput. J. 3 (1960) 175-184. SearchBox: [-5, 5]^2.";
  return r;
}

}  // namespace mast::problems::reference
