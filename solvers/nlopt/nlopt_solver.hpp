#pragma once
// NLopt back-end. NLopt headers stay in the .cpp.
//
// Constraint rows lower <= g <= upper become: an equality g - lower = 0 when lower == upper,
// otherwise one inequality per finite side (lower - g <= 0, g - upper <= 0). Methods that take
// no equalities (MMA, CCSAQ) or no constraints at all (BOBYQA, DIRECT-L, CRS2) are not silently
// wrapped in an augmented Lagrangian: solve() reports InvalidProblem naming the block, so the
// user picks a method that handles the problem as posed.
#include <string_view>

#include "mast/solvers/nlp/solver.hpp"

namespace mast::solvers {

enum class NloptMethod {
  slsqp,    ///< LD_SLSQP: local, gradients, inequalities and equalities
  mma,      ///< LD_MMA: local, gradients, inequalities only
  ccsaq,    ///< LD_CCSAQ: local, gradients, inequalities only
  cobyla,   ///< LN_COBYLA: local, derivative-free, inequalities and equalities
  bobyqa,   ///< LN_BOBYQA: local, derivative-free, variable bounds only
  isres,    ///< GN_ISRES: global, stochastic, finite bounds, inequalities and equalities
  direct_l,  ///< GN_DIRECT_L: global, deterministic, finite bounds only
  crs2,     ///< GN_CRS2_LM: global, stochastic, finite bounds only
  lbfgs,    ///< LD_LBFGS: local, gradients, variable bounds only; for many variables
};

/// The factory name, e.g. "nlopt-slsqp".
std::string_view nlopt_method_name(NloptMethod method);
Capabilities nlopt_capabilities(NloptMethod method);

class NloptSolver final : public Solver {
 public:
  NloptSolver(NloptMethod method, SolverOptions options = {});
  NloptMethod method() const { return method_; }

 private:
  Result do_solve(const Problem& problem) const override;
  NloptMethod method_;
};

}  // namespace mast::solvers
