// Hock-Schittkowski 40: min -x1 x2 x3 x4  s.t.  x1^3 + x2^2 = 1, x1^2 x4 - x3 = 0, x4^2 - x2 = 0;
// x0 = (0.8, 0.8, 0.8, 0.8), f* = -0.25 at (2^(-1/3), 2^(-1/2), 2^(-11/12), 2^(-1/4)).
#include <cmath>

#include "mast/problems/reference/reference_problem.hpp"
#include "mast/solvers/nlp/autodiff.hpp"

namespace mast::problems::reference {

namespace {

struct Hs040Cost {
  template <class T>
  T operator()(const std::vector<solvers::Vec<T>>& b) const {
    const auto& x = b[0];
    return -x[0] * x[1] * x[2] * x[3];
  }
};

struct Hs040Equalities {
  template <class T>
  void operator()(const std::vector<solvers::Vec<T>>& b, solvers::Vec<T>& g) const {
    const auto& x = b[0];
    g[0] = x[0] * x[0] * x[0] + x[1] * x[1];
    g[1] = x[0] * x[0] * x[3] - x[2];
    g[2] = x[3] * x[3] - x[1];
  }
};

}  // namespace

ReferenceProblem hs040(Bounds bounds) {
  ReferenceProblem r;
  r.name = "hs040";
  const double box = bounds == Bounds::search_box ? 2.0 : solvers::kInf;
  r.problem.add_variables(solvers::variables("x", Eigen::Vector4d::Constant(0.8), -box, box));
  r.problem.add_cost(solvers::autodiff_cost("hs040_objective", {{"x", 4}}, Hs040Cost{}));
  // Declared structurally: row 0 needs x1, x2; row 1 x1, x3, x4; row 2 x2, x4.
  r.problem.add_constraint(
      solvers::autodiff_constraint("hs040_equalities", {{"x", 4}}, Eigen::Vector3d(1.0, 0.0, 0.0),
                               Eigen::Vector3d(1.0, 0.0, 0.0), Hs040Equalities{},
                               {{{0, 0}, {0, 1}, {1, 0}, {1, 2}, {1, 3}, {2, 1}, {2, 3}}}));
  r.optimal_f = -0.25;
  r.optimal_x = Eigen::Vector4d(std::pow(2.0, -1.0 / 3.0), std::pow(2.0, -0.5),
                                std::pow(2.0, -11.0 / 12.0), std::pow(2.0, -0.25));
  // Not nlopt-isres even in the search box: with three equalities it ends infeasible
  // (violation ~0.2 after 10^6 evaluations), which solve() reports as Status::infeasible.
  r.solvers = {"ipopt", "nlopt-slsqp", "nlopt-cobyla"};
  r.notes = "Hock & Schittkowski (1981) problem 40. SearchBox: [-2, 2]^4.";
  return r;
}

}  // namespace mast::problems::reference
