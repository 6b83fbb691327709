#pragma once
// Ipopt back-end (interior point, limited-memory Hessian). Ipopt headers stay in the .cpp.
#include "mast/solvers/nlp/solver.hpp"

namespace mast::solvers {

class IpoptSolver final : public Solver {
 public:
  explicit IpoptSolver(SolverOptions options = {});

 private:
  Result do_solve(const Problem& problem) const override;
};

}  // namespace mast::solvers
