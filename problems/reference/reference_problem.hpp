#pragma once
// Test problems with known optima, run on every back-end that can take them (Drake's and
// Ceres's practice: a shared library of problems with certified answers). Statements and optima
// are from W. Hock and K. Schittkowski, "Test Examples for Nonlinear Programming Codes", Lecture
// Notes in Economics and Mathematical Systems 187, Springer, 1981.
#include <string>
#include <vector>

#include "mast/solvers/nlp/problem.hpp"

namespace mast::problems::reference {

/// AsPublished keeps the published bounds; SearchBox adds finite bounds (documented per problem,
/// always containing the optimum and the initial point) so that global methods can take it.
enum class Bounds { as_published, search_box };

struct ReferenceProblem {
  std::string name;      ///< e.g. "hs071"
  solvers::Problem problem;  ///< variable block "x", published initial point
  double optimal_f = 0.0;
  Eigen::VectorXd optimal_x;
  std::vector<std::string> solvers;  ///< factory names expected to reach the optimum from x0
  std::string notes;                 ///< source, and any deviation from the published statement
};

ReferenceProblem rosenbrock(Bounds bounds = Bounds::as_published);
ReferenceProblem hs005(Bounds bounds = Bounds::as_published);
ReferenceProblem hs006(Bounds bounds = Bounds::as_published);
ReferenceProblem hs021(Bounds bounds = Bounds::as_published);
ReferenceProblem hs035(Bounds bounds = Bounds::as_published);
ReferenceProblem hs038(Bounds bounds = Bounds::as_published);
ReferenceProblem hs040(Bounds bounds = Bounds::as_published);
ReferenceProblem hs071(Bounds bounds = Bounds::as_published);
ReferenceProblem hs076(Bounds bounds = Bounds::as_published);

std::vector<ReferenceProblem> all_reference_problems(Bounds bounds = Bounds::as_published);

}  // namespace mast::problems::reference
