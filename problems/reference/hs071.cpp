// Hock-Schittkowski 71: min x1 x4 (x1 + x2 + x3) + x3  s.t.  x1 x2 x3 x4 >= 25,
// x1^2 + x2^2 + x3^2 + x4^2 = 40, 1 <= x <= 5;  x0 = (1, 5, 5, 1),
// f* = 17.0140173 at (1, 4.7429994, 3.8211503, 1.3794082).
#include "mast/problems/reference/reference_problem.hpp"
#include "mast/solvers/nlp/autodiff.hpp"

namespace mast::problems::reference {

namespace {

struct Hs071Cost {
  template <class T>
  T operator()(const std::vector<solvers::Vec<T>>& b) const {
    const auto& x = b[0];
    return x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2];
  }
};

struct Hs071Product {
  template <class T>
  void operator()(const std::vector<solvers::Vec<T>>& b, solvers::Vec<T>& g) const {
    const auto& x = b[0];
    g[0] = x[0] * x[1] * x[2] * x[3];
  }
};

struct Hs071Sphere {
  template <class T>
  void operator()(const std::vector<solvers::Vec<T>>& b, solvers::Vec<T>& g) const {
    g[0] = b[0].squaredNorm();
  }
};

}  // namespace

ReferenceProblem hs071(Bounds /*bounds: already finite*/) {
  ReferenceProblem r;
  r.name = "hs071";
  r.problem.add_variables(solvers::variables("x", Eigen::Vector4d(1.0, 5.0, 5.0, 1.0), 1.0, 5.0));
  r.problem.add_cost(solvers::autodiff_cost("hs071_objective", {{"x", 4}}, Hs071Cost{}));
  r.problem.add_constraint(
      solvers::autodiff_constraint("hs071_product", {{"x", 4}}, Eigen::VectorXd::Constant(1, 25.0),
                               Eigen::VectorXd::Constant(1, solvers::kInf), Hs071Product{}));
  r.problem.add_constraint(
      solvers::autodiff_constraint("hs071_sphere", {{"x", 4}}, Eigen::VectorXd::Constant(1, 40.0),
                               Eigen::VectorXd::Constant(1, 40.0), Hs071Sphere{}));
  r.optimal_f = 17.0140173;
  r.optimal_x = Eigen::Vector4d(1.0, 4.7429994, 3.8211503, 1.3794082);
  // Not nlopt-isres: its stochastic ranking holds the equality only loosely and, depending on
  // the seed, stalls away from f* (seed 1: f = 17.164 after 10^6 evaluations).
  r.solvers = {"ipopt", "nlopt-slsqp", "nlopt-cobyla"};
  r.notes =
      "Hock & Schittkowski (1981) problem 71. Bounds are finite as published. "
      "x* is published to 7 digits.";
  return r;
}

}  // namespace mast::problems::reference
