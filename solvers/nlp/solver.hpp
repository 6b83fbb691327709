#pragma once
// The solver interface: a public non-virtual solve() that validates the problem, checks that the
// method can take it, runs the back-end and measures the result; back-ends implement do_solve().
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "mast/solvers/nlp/problem.hpp"
#include "mast/solvers/nlp/result.hpp"

namespace mast::solvers {

struct SolverOptions {
  double tolerance = 1e-8;             ///< Ipopt `tol`; NLopt local methods' relative x step
  double constraint_tolerance = 1e-6;  ///< absolute; also the feasibility test of every result
  int max_iterations = 3000;           ///< Ipopt `max_iter`; NLopt has no iterations
  int max_evaluations = 100000;        ///< objective evaluations, every back-end
  double max_time_s = kInf;            ///< wall-clock limit, every back-end
  double stop_value = -kInf;           ///< NLopt: stop once the objective is <= this (Ipopt ignores it)
  int vector_storage = 0;              ///< NLopt L-BFGS: stored updates (0: NLopt's heuristic, up
                                       ///< to hundreds for large problems, each O(n) per iteration)
  int print_level = 0;                 ///< 0 is silent; Ipopt `print_level` otherwise
  std::uint64_t seed = 1;              ///< seed of stochastic methods (nlopt_srand)
};

/// What a method can take; solve() turns a mismatch into Status::invalid_problem.
struct Capabilities {
  bool uses_derivatives = true;
  bool needs_finite_bounds = false;
  bool inequality_constraints = true;
  bool equality_constraints = true;
  bool global = false;  ///< stops on its budget; reaching it is its normal end
};

class Solver {
 public:
  virtual ~Solver() = default;
  Solver(const Solver&) = delete;
  Solver& operator=(const Solver&) = delete;

  /// Never throws for a bad problem or a failing back-end: the status says what happened.
  Result solve(const Problem& problem) const;
  /// Why this method cannot take the (valid) problem, naming the block; empty if it can.
  std::string incompatibility(const Problem& problem) const;

  const std::string& name() const { return name_; }
  const SolverOptions& options() const { return options_; }
  const Capabilities& capabilities() const { return capabilities_; }

 protected:
  Solver(std::string name, Capabilities capabilities, SolverOptions options);

 private:
  /// Called with a validated, compatible problem. Fills status, solver_code, solver_message,
  /// x, iterations, evaluations (and message if it has something to add); solve() does the rest.
  virtual Result do_solve(const Problem& problem) const = 0;

  std::string name_;
  Capabilities capabilities_;
  SolverOptions options_;
};

/// Names accepted by make_solver().
std::vector<std::string> solver_names();
/// Throws std::invalid_argument listing the known names if `name` is not one of them.
std::unique_ptr<Solver> make_solver(std::string_view name, SolverOptions options = {});

}  // namespace mast::solvers
