#include <array>
#include <stdexcept>

#include "mast/solvers/ipopt/ipopt_solver.hpp"
#include "mast/solvers/nlopt/nlopt_solver.hpp"
#include "mast/solvers/nlp/solver.hpp"

namespace mast::nlp {

namespace {

constexpr std::array kNloptMethods = {NloptMethod::Slsqp,   NloptMethod::Mma,    NloptMethod::Ccsaq,
                                      NloptMethod::Cobyla,  NloptMethod::Bobyqa, NloptMethod::Isres,
                                      NloptMethod::DirectL, NloptMethod::Crs2};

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
  std::string known;
  for (const std::string& n : solver_names()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown solver '" + std::string(name) +
                              "'; known solvers: " + known);
}

}  // namespace mast::nlp
