// Hock-Schittkowski 5 (McCormick): min sin(x1 + x2) + (x1 - x2)^2 - 1.5 x1 + 2.5 x2 + 1,
// -1.5 <= x1 <= 4, -3 <= x2 <= 3;  x0 = (0, 0),
// f* = -sqrt(3)/2 - pi/3 at (1/2 - pi/3, -1/2 - pi/3). Bounds only, and a periodic term.
#include <cmath>
#include <numbers>

#include "mast/problems/reference/reference_problem.hpp"
#include "mast/solvers/nlp/autodiff.hpp"

namespace mast::problems::reference {

namespace {

struct Hs005Cost {
  template <class T>
  T operator()(const std::vector<solvers::Vec<T>>& b) const {
    using std::sin;  // AutoDiffScalar's sin is found by argument-dependent lookup
    const auto& x = b[0];
    const T d = x[0] - x[1];
    return sin(x[0] + x[1]) + d * d - 1.5 * x[0] + 2.5 * x[1] + 1.0;
  }
};

}  // namespace

ReferenceProblem hs005(Bounds /*bounds: already finite*/) {
  using std::numbers::pi;
  ReferenceProblem r;
  r.name = "hs005";
  r.problem.add_variables(
      {"x", Eigen::Vector2d(-1.5, -3.0), Eigen::Vector2d(4.0, 3.0), Eigen::Vector2d(0.0, 0.0)});
  r.problem.add_cost(solvers::autodiff_cost("hs005_objective", {{"x", 2}}, Hs005Cost{}));
  r.optimal_f = -std::sqrt(3.0) / 2.0 - pi / 3.0;
  r.optimal_x = Eigen::Vector2d(0.5 - pi / 3.0, -0.5 - pi / 3.0);
  r.solvers = {"ipopt",        "nlopt-slsqp", "nlopt-mma",    "nlopt-ccsaq", "nlopt-cobyla",
               "nlopt-bobyqa", "nlopt-isres", "nlopt-direct", "nlopt-crs2"};
  r.notes = "Hock & Schittkowski (1981) problem 5. Bounds are finite as published.";
  return r;
}

}  // namespace mast::problems::reference
