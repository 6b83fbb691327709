// Hock-Schittkowski 6: min (1 - x1)^2  s.t.  10 (x2 - x1^2) = 0;  x0 = (-1.2, 1),
// f* = 0 at (1, 1). Rosenbrock's valley turned into an equality constraint.
#include "mast/problems/reference/reference_problem.hpp"
#include "mast/solvers/nlp/autodiff.hpp"

namespace mast::problems::reference {

namespace {

struct Hs006Cost {
  template <class T>
  T operator()(const std::vector<solvers::Vec<T>>& b) const {
    const T d = 1.0 - b[0][0];
    return d * d;
  }
};

struct Hs006Valley {
  template <class T>
  void operator()(const std::vector<solvers::Vec<T>>& b, solvers::Vec<T>& g) const {
    const auto& x = b[0];
    g[0] = 10.0 * (x[1] - x[0] * x[0]);
  }
};

}  // namespace

ReferenceProblem hs006(Bounds bounds) {
  ReferenceProblem r;
  r.name = "hs006";
  const double box = bounds == Bounds::search_box ? 10.0 : solvers::kInf;
  r.problem.add_variables(solvers::variables("x", Eigen::Vector2d(-1.2, 1.0), -box, box));
  r.problem.add_cost(solvers::autodiff_cost("hs006_objective", {{"x", 2}}, Hs006Cost{}));
  r.problem.add_constraint(solvers::autodiff_constraint("hs006_valley", {{"x", 2}},
                                                    Eigen::VectorXd::Zero(1),
                                                    Eigen::VectorXd::Zero(1), Hs006Valley{}));
  r.optimal_f = 0.0;
  r.optimal_x = Eigen::Vector2d(1.0, 1.0);
  r.solvers = {"ipopt", "nlopt-slsqp", "nlopt-cobyla"};
  if (bounds == Bounds::search_box) r.solvers.push_back("nlopt-isres");
  r.notes = "Hock & Schittkowski (1981) problem 6. SearchBox: [-10, 10]^2.";
  return r;
}

}  // namespace mast::problems::reference
