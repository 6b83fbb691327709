#include <array>
#include <stdexcept>

#include "mast/solvers/ipopt/ipopt_solver.hpp"
#include "mast/solvers/nlopt/nlopt_solver.hpp"
#include "mast/solvers/nlp/solver.hpp"
#include "mast/common/text.hpp"

namespace mast::solvers {

namespace {

constexpr std::array kNloptMethods = {NloptMethod::slsqp,   NloptMethod::mma,    NloptMethod::ccsaq,
                                      NloptMethod::cobyla,  NloptMethod::bobyqa, NloptMethod::isres,
                                      NloptMethod::direct_l, NloptMethod::crs2,   NloptMethod::lbfgs};

}  // namespace

std::vector<std::string> solver_names() {
  std::vector<std::string> names{"ipopt"};
  for (const NloptMethod m : kNloptMethods) names.emplace_back(nlopt_method_name(m));
  return names;
}

std::unique_ptr<Solver> make_solver(std::string_view name, SolverOptions options) {
  if (name == "ipopt") return std::make_unique<IpoptSolver>(options);
  for (const NloptMethod m : kNloptMethods)
    if (name == nlopt_method_name(m)) return std::make_unique<NloptSolver>(m, options);
  throw std::invalid_argument("unknown solver '" + std::string(name) +
                              "'; known solvers: " + common::join(solver_names()));
}

}  // namespace mast::solvers
