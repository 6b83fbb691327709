#include "mast/problems/reference/reference_problem.hpp"

namespace mast::problems::reference {

std::vector<ReferenceProblem> all_reference_problems(Bounds bounds) {
  std::vector<ReferenceProblem> all;
  all.push_back(rosenbrock(bounds));
  all.push_back(hs005(bounds));
  all.push_back(hs006(bounds));
  all.push_back(hs021(bounds));
  all.push_back(hs035(bounds));
  all.push_back(hs038(bounds));
  all.push_back(hs040(bounds));
  all.push_back(hs071(bounds));
  all.push_back(hs076(bounds));
  return all;
}

}  // namespace mast::problems::reference
