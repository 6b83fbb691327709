// Hock-Schittkowski 76: min x1^2 + 0.5 x2^2 + x3^2 + 0.5 x4^2 - x1 x3 + x3 x4 - x1 - 3 x2 + x3 - x4
// s.t. x1 + 2x2 + x3 + x4 <= 5, 3x1 + x2 + 2x3 - x4 <= 4, x2 + 4x3 >= 1.5, x >= 0;
// x0 = (0.5, 0.5, 0.5, 0.5), f* = -4.681818181... (= -103/22) at (3/11, 23/11, 0, 6/11).
#include "mast/problems/reference/reference_problem.hpp"
#include "mast/solvers/nlp/autodiff.hpp"

namespace mast::problems::reference {

namespace {

struct Hs076Cost {
  template <class T>
  T operator()(const std::vector<solvers::Vec<T>>& b) const {
    const auto& x = b[0];
    return x[0] * x[0] + 0.5 * x[1] * x[1] + x[2] * x[2] + 0.5 * x[3] * x[3] - x[0] * x[2] +
           x[2] * x[3] - x[0] - 3.0 * x[1] + x[2] - x[3];
  }
};

struct Hs076Linear {
  template <class T>
  void operator()(const std::vector<solvers::Vec<T>>& b, solvers::Vec<T>& g) const {
    const auto& x = b[0];
    g[0] = x[0] + 2.0 * x[1] + x[2] + x[3];
    g[1] = 3.0 * x[0] + x[1] + 2.0 * x[2] - x[3];
    g[2] = x[1] + 4.0 * x[2];
  }
};

}  // namespace

ReferenceProblem hs076(Bounds bounds) {
  ReferenceProblem r;
  r.name = "hs076";
  // x >= 0 and row 0 already confine x to [0, 5]^4; the box changes nothing.
  const double upper = bounds == Bounds::search_box ? 5.0 : solvers::kInf;
  r.problem.add_variables(solvers::variables("x", Eigen::Vector4d::Constant(0.5), 0.0, upper));
  r.problem.add_cost(solvers::autodiff_cost("hs076_objective", {{"x", 4}}, Hs076Cost{}));
  // Row 2 does not involve x1 or x4: declared structurally, not left to the values.
  std::vector<solvers::Nonzero> pattern = solvers::dense_pattern(2, 4);
  pattern.push_back({2, 1});
  pattern.push_back({2, 2});
  r.problem.add_constraint(solvers::autodiff_constraint(
      "hs076_linear", {{"x", 4}}, Eigen::Vector3d(-solvers::kInf, -solvers::kInf, 1.5),
      Eigen::Vector3d(5.0, 4.0, solvers::kInf), Hs076Linear{}, {pattern}));
  r.optimal_f = -103.0 / 22.0;
  r.optimal_x = Eigen::Vector4d(3.0 / 11.0, 23.0 / 11.0, 0.0, 6.0 / 11.0);
  r.solvers = {"ipopt", "nlopt-slsqp", "nlopt-mma", "nlopt-ccsaq", "nlopt-cobyla"};
  if (bounds == Bounds::search_box) r.solvers.push_back("nlopt-isres");
  r.notes = "Hock & Schittkowski (1981) problem 76. SearchBox: x <= 5, implied by row 0.";
  return r;
}

}  // namespace mast::problems::reference
