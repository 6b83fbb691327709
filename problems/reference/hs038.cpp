// Hock-Schittkowski 38 (Colville): min 100 (x2 - x1^2)^2 + (1 - x1)^2 + 90 (x4 - x3^2)^2
// + (1 - x3)^2 + 10.1 ((x2 - 1)^2 + (x4 - 1)^2) + 19.8 (x2 - 1)(x4 - 1),  -10 <= x <= 10;
// x0 = (-3, -1, -3, -1), f* = 0 at (1, 1, 1, 1). Two coupled Rosenbrock valleys, bounds only.
#include "mast/problems/reference/reference_problem.hpp"
#include "mast/solvers/nlp/autodiff.hpp"

namespace mast::problems::reference {

namespace {

struct Hs038Cost {
  template <class T>
  T operator()(const std::vector<solvers::Vec<T>>& b) const {
    const auto& x = b[0];
    const T v1 = x[1] - x[0] * x[0], o1 = 1.0 - x[0];
    const T v2 = x[3] - x[2] * x[2], o2 = 1.0 - x[2];
    const T d2 = x[1] - 1.0, d4 = x[3] - 1.0;
    return 100.0 * v1 * v1 + o1 * o1 + 90.0 * v2 * v2 + o2 * o2 + 10.1 * (d2 * d2 + d4 * d4) +
           19.8 * d2 * d4;
  }
};

}  // namespace

ReferenceProblem hs038(Bounds /*bounds: already finite*/) {
  ReferenceProblem r;
  r.name = "hs038";
  r.problem.add_variables(
      solvers::variables("x", Eigen::Vector4d(-3.0, -1.0, -3.0, -1.0), -10.0, 10.0));
  r.problem.add_cost(solvers::autodiff_cost("hs038_objective", {{"x", 4}}, Hs038Cost{}));
  r.optimal_f = 0.0;
  r.optimal_x = Eigen::Vector4d::Ones();
  r.solvers = {"ipopt",        "nlopt-slsqp", "nlopt-mma",    "nlopt-ccsaq", "nlopt-cobyla",
               "nlopt-bobyqa", "nlopt-isres", "nlopt-direct", "nlopt-crs2", "nlopt-lbfgs"};
  r.notes = "Hock & Schittkowski (1981) problem 38. Bounds are finite as published.";
  return r;
}

}  // namespace mast::problems::reference
