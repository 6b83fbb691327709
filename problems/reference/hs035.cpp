// Hock-Schittkowski 35 (Beale): min 9 - 8x1 - 6x2 - 4x3 + 2x1^2 + 2x2^2 + x3^2 + 2x1x2 + 2x1x3
// s.t. 3 - x1 - x2 - 2x3 >= 0, x >= 0;  x0 = (0.5, 0.5, 0.5), f* = 1/9 at (4/3, 7/9, 4/9).
#include "mast/problems/reference/reference_problem.hpp"
#include "mast/solvers/nlp/autodiff.hpp"

namespace mast::problems::reference {

namespace {

struct Hs035Cost {
  template <class T>
  T operator()(const std::vector<solvers::Vec<T>>& b) const {
    const auto& x = b[0];
    return 9.0 - 8.0 * x[0] - 6.0 * x[1] - 4.0 * x[2] + 2.0 * x[0] * x[0] + 2.0 * x[1] * x[1] +
           x[2] * x[2] + 2.0 * x[0] * x[1] + 2.0 * x[0] * x[2];
  }
};

struct Hs035Budget {
  template <class T>
  void operator()(const std::vector<solvers::Vec<T>>& b, solvers::Vec<T>& g) const {
    const auto& x = b[0];
    g[0] = 3.0 - x[0] - x[1] - 2.0 * x[2];
  }
};

}  // namespace

ReferenceProblem hs035(Bounds bounds) {
  ReferenceProblem r;
  r.name = "hs035";
  // x >= 0 and the constraint already confine x to [0, 3]^3; the box changes nothing.
  const double upper = bounds == Bounds::search_box ? 3.0 : solvers::kInf;
  r.problem.add_variables(solvers::variables("x", Eigen::Vector3d::Constant(0.5), 0.0, upper));
  r.problem.add_cost(solvers::autodiff_cost("hs035_objective", {{"x", 3}}, Hs035Cost{}));
  r.problem.add_constraint(
      solvers::autodiff_constraint("hs035_budget", {{"x", 3}}, Eigen::VectorXd::Zero(1),
                               Eigen::VectorXd::Constant(1, solvers::kInf), Hs035Budget{}));
  r.optimal_f = 1.0 / 9.0;
  r.optimal_x = Eigen::Vector3d(4.0 / 3.0, 7.0 / 9.0, 4.0 / 9.0);
  r.solvers = {"ipopt", "nlopt-slsqp", "nlopt-mma", "nlopt-ccsaq", "nlopt-cobyla"};
  if (bounds == Bounds::search_box) r.solvers.push_back("nlopt-isres");
  r.notes = "Hock & Schittkowski (1981) problem 35. SearchBox: x <= 3, implied by the constraint.";
  return r;
}

}  // namespace mast::problems::reference
