// Hock-Schittkowski 21: min 0.01 x1^2 + x2^2 - 100  s.t.  10 x1 - x2 - 10 >= 0,
// 2 <= x1 <= 50, -50 <= x2 <= 50;  f* = -99.96 at (2, 0), where the bound x1 >= 2 is active.
#include "mast/problems/reference/reference_problem.hpp"
#include "mast/solvers/nlp/autodiff.hpp"

namespace mast::problems::reference {

namespace {

struct Hs021Cost {
  template <class T>
  T operator()(const std::vector<solvers::Vec<T>>& b) const {
    const auto& x = b[0];
    return 0.01 * x[0] * x[0] + x[1] * x[1] - 100.0;
  }
};

struct Hs021Linear {
  template <class T>
  void operator()(const std::vector<solvers::Vec<T>>& b, solvers::Vec<T>& g) const {
    const auto& x = b[0];
    g[0] = 10.0 * x[0] - x[1];
  }
};

}  // namespace

ReferenceProblem hs021(Bounds /*bounds: already finite*/) {
  ReferenceProblem r;
  r.name = "hs021";
  // The published start (-1, -1) violates the problem's own bound x1 >= 2; start at its
  // projection onto the bounds, which also satisfies the constraint.
  r.problem.add_variables(
      {"x", Eigen::Vector2d(2.0, -50.0), Eigen::Vector2d(50.0, 50.0), Eigen::Vector2d(2.0, -1.0)});
  r.problem.add_cost(solvers::autodiff_cost("hs021_objective", {{"x", 2}}, Hs021Cost{}));
  r.problem.add_constraint(
      solvers::autodiff_constraint("hs021_linear", {{"x", 2}}, Eigen::VectorXd::Constant(1, 10.0),
                               Eigen::VectorXd::Constant(1, solvers::kInf), Hs021Linear{}));
  r.optimal_f = -99.96;
  r.optimal_x = Eigen::Vector2d(2.0, 0.0);
  r.solvers = {"ipopt", "nlopt-slsqp", "nlopt-mma", "nlopt-ccsaq", "nlopt-cobyla", "nlopt-isres"};
  r.notes =
      "Hock & Schittkowski (1981) problem 21; x0 = (2, -1), the projection of the "
      "published (-1, -1) onto the bounds. Bounds are finite as published.";
  return r;
}

}  // namespace mast::problems::reference
