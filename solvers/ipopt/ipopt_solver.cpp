#include "mast/solvers/ipopt/ipopt_solver.hpp"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#include <chrono>
#include <cmath>
#include <exception>
#include <mutex>
#include <sstream>
#include <string>

namespace mast::solvers {

namespace {

using Ipopt::Index;
using Ipopt::Number;

// Ipopt reads |bound| >= 1e19 as infinite (nlp_lower/upper_bound_inf).
constexpr double kIpoptInf = 1e20;

double to_ipopt(double bound) {
  return std::isinf(bound) ? (bound > 0 ? kIpoptInf : -kIpoptInf) : bound;
}

enum class StopReason { None, CallbackError, Evaluations, Time };

// Adapts a Problem to Ipopt's TNLP. Exceptions from the problem never cross into Ipopt: each
// callback catches, records the message and returns false, and the next intermediate_callback
// stops the solve.
class ProblemTnlp final : public Ipopt::TNLP {
 public:
  ProblemTnlp(const Problem& problem, const SolverOptions& options)
      : problem_(problem),
        options_(options),
        structure_(problem.jacobian_structure()),
        exact_hessian_(problem.has_cost_hessian()),
        start_(std::chrono::steady_clock::now()) {}

  bool exact_hessian() const { return exact_hessian_; }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = problem_.num_variables();
    m = problem_.num_constraints();
    nnz_jac_g = static_cast<Index>(structure_.size());
    // The cost's own Hessian model (dense lower triangle) when it offers one, else Ipopt's
    // limited-memory approximation.
    nnz_h_lag = exact_hessian_ ? n * (n + 1) / 2 : 0;
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    return guarded([&] {
      const Eigen::VectorXd xl = problem_.variable_lower(), xu = problem_.variable_upper();
      const Eigen::VectorXd gl = problem_.constraint_lower(), gu = problem_.constraint_upper();
      for (Index i = 0; i < n; ++i) {
        x_l[i] = to_ipopt(xl[i]);
        x_u[i] = to_ipopt(xu[i]);
      }
      for (Index j = 0; j < m; ++j) {
        g_l[j] = to_ipopt(gl[j]);
        g_u[j] = to_ipopt(gu[j]);
      }
    });
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number*, Number*, Index,
                          bool init_lambda, Number*) override {
    if (!init_x || init_z || init_lambda) return false;  // no multiplier warm start offered
    return guarded([&] { Eigen::Map<Eigen::VectorXd>(x, n) = problem_.initial_point(); });
  }

  bool eval_f(Index n, const Number* x, bool, Number& obj_value) override {
    ++evaluations_;
    return guarded([&] { obj_value = problem_.cost(Eigen::Map<const Eigen::VectorXd>(x, n)); });
  }

  bool eval_grad_f(Index n, const Number* x, bool, Number* grad_f) override {
    return guarded([&] {
      Eigen::Map<Eigen::VectorXd> grad(grad_f, n);
      problem_.cost_gradient(Eigen::Map<const Eigen::VectorXd>(x, n), grad);
    });
  }

  bool eval_g(Index n, const Number* x, bool, Index m, Number* g) override {
    return guarded([&] {
      Eigen::Map<Eigen::VectorXd> gv(g, m);
      problem_.constraints(Eigen::Map<const Eigen::VectorXd>(x, n), gv);
    });
  }

  bool eval_jac_g(Index n, const Number* x, bool, Index, Index nele_jac, Index* i_row, Index* j_col,
                  Number* values) override {
    return guarded([&] {
      if (values == nullptr) {
        for (Index e = 0; e < nele_jac; ++e) {
          i_row[e] = structure_[static_cast<std::size_t>(e)].row;
          j_col[e] = structure_[static_cast<std::size_t>(e)].col;
        }
      } else {
        Eigen::Map<Eigen::VectorXd> v(values, nele_jac);
        problem_.jacobian_values(Eigen::Map<const Eigen::VectorXd>(x, n), v);
      }
    });
  }

  bool eval_h(Index n, const Number* x, bool, Number obj_factor, Index, const Number*, bool,
              Index nele_hess, Index* i_row, Index* j_col, Number* values) override {
    if (!exact_hessian_) return false;
    return guarded([&] {
      Index e = 0;
      if (values == nullptr) {
        for (Index i = 0; i < n; ++i)
          for (Index j = 0; j <= i; ++j, ++e) i_row[e] = i, j_col[e] = j;
      } else {
        Eigen::MatrixXd h(n, n);
        problem_.cost_hessian(Eigen::Map<const Eigen::VectorXd>(x, n), h);
        for (Index i = 0; i < n; ++i)
          for (Index j = 0; j <= i; ++j, ++e) values[e] = obj_factor * h(i, j);
      }
      (void)nele_hess;
    });
  }

  bool intermediate_callback(Ipopt::AlgorithmMode, Index iter, Number, Number, Number, Number,
                             Number, Number, Number, Number, Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    iterations_ = iter;
    if (stop_ != StopReason::None) return false;
    if (evaluations_ >= options_.max_evaluations) stop_ = StopReason::Evaluations;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    if (elapsed >= options_.max_time_s) stop_ = StopReason::Time;
    return stop_ == StopReason::None;
  }

  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number*,
                         const Number*, Index, const Number*, const Number*, Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    x_ = Eigen::Map<const Eigen::VectorXd>(x, n);
  }

  const Eigen::VectorXd& x() const { return x_; }
  int evaluations() const { return evaluations_; }
  int iterations() const { return iterations_; }
  StopReason stop() const { return stop_; }
  const std::string& error() const { return error_; }

 private:
  template <class F>
  bool guarded(F&& f) {
    try {
      f();
      return true;
    } catch (const std::exception& e) {
      record(e.what());
    } catch (...) {
      record("unknown exception");
    }
    return false;
  }

  void record(const std::string& what) {
    if (error_.empty()) error_ = what;  // the first error is the cause; later ones are echoes
    stop_ = StopReason::CallbackError;
  }

  const Problem& problem_;
  const SolverOptions& options_;
  const std::vector<Nonzero> structure_;
  const bool exact_hessian_;
  const std::chrono::steady_clock::time_point start_;
  Eigen::VectorXd x_;
  int evaluations_ = 0;
  int iterations_ = 0;
  StopReason stop_ = StopReason::None;
  std::string error_;
};

struct Mapped {
  Status status;
  const char* message;
};

Mapped map_status(Ipopt::ApplicationReturnStatus code) {
  using A = Ipopt::ApplicationReturnStatus;
  switch (code) {
    case A::Solve_Succeeded:
      return {Status::solved, "optimal solution found"};
    case A::Solved_To_Acceptable_Level:
      return {Status::acceptable, "solved to acceptable level"};
    case A::Infeasible_Problem_Detected:
      return {Status::infeasible, "converged to a point of local infeasibility"};
    case A::Search_Direction_Becomes_Too_Small:
      return {Status::numerical_error, "search direction became too small"};
    case A::Diverging_Iterates:
      return {Status::diverging, "iterates diverging"};
    case A::User_Requested_Stop:
      return {Status::interrupted, "stopped by the user callback"};
    case A::Feasible_Point_Found:
      return {Status::acceptable, "feasible point found"};
    case A::Maximum_Iterations_Exceeded:
      return {Status::max_iterations, "maximum number of iterations exceeded"};
    case A::Restoration_Failed:
      return {Status::numerical_error, "restoration phase failed"};
    case A::Error_In_Step_Computation:
      return {Status::numerical_error, "error in step computation"};
    case A::Maximum_CpuTime_Exceeded:
      return {Status::max_time, "maximum CPU time exceeded"};
    case A::Not_Enough_Degrees_Of_Freedom:
      return {Status::invalid_problem, "not enough degrees of freedom"};
    case A::Invalid_Problem_Definition:
      return {Status::invalid_problem, "invalid problem definition"};
    case A::Invalid_Option:
      return {Status::invalid_problem, "invalid option"};
    case A::Invalid_Number_Detected:
      return {Status::numerical_error, "invalid number (NaN or Inf) in a problem function"};
    case A::Unrecoverable_Exception:
      return {Status::failed, "unrecoverable exception"};
    case A::NonIpopt_Exception_Thrown:
      return {Status::failed, "non-Ipopt exception thrown"};
    case A::Insufficient_Memory:
      return {Status::failed, "insufficient memory"};
    case A::Internal_Error:
      return {Status::failed, "internal error"};
  }
  return {Status::failed, "unknown Ipopt return status"};
}

std::string ipopt_error(const char* what, const std::string& detail) {
  return std::string(what) + ": " + detail;
}

}  // namespace

IpoptSolver::IpoptSolver(SolverOptions options)
    : Solver("ipopt",
             Capabilities{.uses_derivatives = true,
                          .needs_finite_bounds = false,
                          .inequality_constraints = true,
                          .equality_constraints = true,
                          .global = false},
             options) {}

Result IpoptSolver::do_solve(const Problem& problem) const {
  const SolverOptions& o = options();
  Result result;
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  auto opts = app->Options();
  bool ok = opts->SetNumericValue("tol", o.tolerance) &&
            opts->SetNumericValue("constr_viol_tol", o.constraint_tolerance) &&
            opts->SetIntegerValue("max_iter", o.max_iterations) &&
            opts->SetIntegerValue("print_level", o.print_level) &&
            opts->SetStringValue("hessian_approximation",
                                 problem.has_cost_hessian() ? "exact" : "limited-memory");
  if (o.print_level == 0) ok = ok && opts->SetStringValue("sb", "yes");  // no banner
  if (std::isfinite(o.max_time_s)) ok = ok && opts->SetNumericValue("max_cpu_time", o.max_time_s);
  if (!ok) {
    result.status = Status::invalid_problem;
    result.message =
        "Ipopt rejected an option (tolerance, constraint_tolerance, max_iterations, "
        "print_level or max_time_s out of range)";
    return result;
  }

  // An empty stream instead of Initialize(): an ipopt.opt in the working directory must not
  // silently change a run.
  std::istringstream no_options_file;
  Ipopt::ApplicationReturnStatus code = app->Initialize(no_options_file);
  if (code != Ipopt::Solve_Succeeded) {
    const Mapped m = map_status(code);
    result.status = Status::failed;
    result.solver_code = static_cast<int>(code);
    result.solver_message = ipopt_error("initialisation failed", m.message);
    return result;
  }

  Ipopt::SmartPtr<ProblemTnlp> tnlp = new ProblemTnlp(problem, o);
  // Ipopt 3.11's linear solver (sequential MUMPS) keeps global state: solves in parallel
  // threads (mast sweep --threads) take turns.
  static std::mutex one_solve_at_a_time;
  std::lock_guard lock(one_solve_at_a_time);
  code = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(Ipopt::GetRawPtr(tnlp)));
  const Mapped m = map_status(code);
  result.status = m.status;
  result.solver_code = static_cast<int>(code);
  result.solver_message = m.message;
  result.x = tnlp->x();
  result.evaluations = tnlp->evaluations();
  result.iterations = tnlp->iterations();
  if (Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app->Statistics(); Ipopt::IsValid(stats))
    result.iterations = stats->IterationCount();

  switch (tnlp->stop()) {
    case StopReason::CallbackError:
      result.status = Status::failed;
      result.message = "a problem callback threw: " + tnlp->error();
      break;
    case StopReason::Evaluations:
      result.status = Status::max_evaluations;
      result.message = "stopped after " + std::to_string(tnlp->evaluations()) +
                       " objective evaluations (max_evaluations)";
      break;
    case StopReason::Time:
      result.status = Status::max_time;
      result.message = "stopped at the wall-clock limit max_time_s";
      break;
    case StopReason::None:
      break;
  }
  return result;
}

}  // namespace mast::solvers
