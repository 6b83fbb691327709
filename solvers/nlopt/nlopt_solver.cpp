#include "mast/solvers/nlopt/nlopt_solver.hpp"

#include <nlopt.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace mast::solvers {

namespace {

nlopt_algorithm algorithm_of(NloptMethod method) {
  switch (method) {
    case NloptMethod::slsqp:
      return NLOPT_LD_SLSQP;
    case NloptMethod::mma:
      return NLOPT_LD_MMA;
    case NloptMethod::ccsaq:
      return NLOPT_LD_CCSAQ;
    case NloptMethod::cobyla:
      return NLOPT_LN_COBYLA;
    case NloptMethod::bobyqa:
      return NLOPT_LN_BOBYQA;
    case NloptMethod::isres:
      return NLOPT_GN_ISRES;
    case NloptMethod::direct_l:
      return NLOPT_GN_DIRECT_L;
    case NloptMethod::crs2:
      return NLOPT_GN_CRS2_LM;
    case NloptMethod::lbfgs:
      return NLOPT_LD_LBFGS;
  }
  return NLOPT_LD_SLSQP;
}

// One constraint function handed to NLopt: c = sign * (g[row] - bound), <= 0 or == 0.
struct Side {
  int row;
  double sign;
  double bound;
};

// Evaluates the problem for NLopt's callbacks, caching g and the dense Jacobian at the last x
// because NLopt asks for the inequality and equality sets separately at the same point.
class Evaluator {
 public:
  explicit Evaluator(const Problem& problem)
      : problem_(problem),
        n_(problem.num_variables()),
        m_(problem.num_constraints()),
        structure_(problem.jacobian_structure()),
        values_(static_cast<Eigen::Index>(structure_.size())),
        g_(m_) {}

  void set_opt(nlopt_opt opt) { opt_ = opt; }
  int n() const { return n_; }
  int evaluations() const { return evaluations_; }
  const std::string& error() const { return error_; }

  double objective(const double* x, double* grad) {
    ++evaluations_;
    try {
      const Eigen::Map<const Eigen::VectorXd> xv(x, n_);
      if (grad != nullptr) {
        Eigen::Map<Eigen::VectorXd> gv(grad, n_);
        problem_.cost_gradient(xv, gv);
      }
      return problem_.cost(xv);
    } catch (const std::exception& e) {
      stop(e.what());
    } catch (...) {
      stop("unknown exception");
    }
    return std::numeric_limits<double>::quiet_NaN();
  }

  void constraints(const std::vector<Side>& sides, double* result, const double* x, double* grad) {
    try {
      update(x, grad != nullptr);
      const auto count = static_cast<Eigen::Index>(sides.size());
      for (Eigen::Index i = 0; i < count; ++i) {
        const Side& s = sides[static_cast<std::size_t>(i)];
        result[i] = s.sign * (g_[s.row] - s.bound);
      }
      if (grad != nullptr) {  // NLopt wants d result_i / d x_j at grad[i * n + j]
        Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> dc(
            grad, count, n_);
        for (Eigen::Index i = 0; i < count; ++i) {
          const Side& s = sides[static_cast<std::size_t>(i)];
          dc.row(i) = s.sign * jac_.row(s.row);
        }
      }
      return;
    } catch (const std::exception& e) {
      stop(e.what());
    } catch (...) {
      stop("unknown exception");
    }
    std::fill(result, result + sides.size(), std::numeric_limits<double>::quiet_NaN());
  }

 private:
  void update(const double* x, bool need_jacobian) {
    const bool same = x_.size() == n_ &&
                      std::memcmp(x_.data(), x, sizeof(double) * static_cast<std::size_t>(n_)) == 0;
    if (!same) {
      x_ = Eigen::Map<const Eigen::VectorXd>(x, n_);
      have_g_ = have_jac_ = false;
    }
    if (!have_g_) {
      problem_.constraints(x_, g_);
      have_g_ = true;
    }
    if (need_jacobian && !have_jac_) {
      problem_.jacobian_values(x_, values_);
      jac_.setZero(m_, n_);
      for (std::size_t e = 0; e < structure_.size(); ++e)
        jac_(structure_[e].row, structure_[e].col) = values_[static_cast<Eigen::Index>(e)];
      have_jac_ = true;
    }
  }

  void stop(const std::string& what) {
    if (error_.empty()) error_ = what;  // the first error is the cause
    nlopt_force_stop(opt_);
  }

  const Problem& problem_;
  int n_, m_;
  std::vector<Nonzero> structure_;
  Eigen::VectorXd values_, g_, x_;
  Eigen::MatrixXd jac_;
  bool have_g_ = false, have_jac_ = false;
  int evaluations_ = 0;
  std::string error_;
  nlopt_opt opt_ = nullptr;
};

struct ConstraintSet {
  Evaluator* evaluator;
  std::vector<Side> sides;
};

double objective_callback(unsigned, const double* x, double* grad, void* data) {
  return static_cast<Evaluator*>(data)->objective(x, grad);
}

void constraint_callback(unsigned, double* result, unsigned, const double* x, double* grad,
                         void* data) {
  auto* set = static_cast<ConstraintSet*>(data);
  set->evaluator->constraints(set->sides, result, x, grad);
}

struct Mapped {
  Status status;
  std::string message;
};

Mapped map_result(nlopt_result code, bool global) {
  const std::string name = nlopt_result_to_string(code) ? nlopt_result_to_string(code) : "?";
  switch (code) {
    case NLOPT_SUCCESS:
    case NLOPT_STOPVAL_REACHED:
    case NLOPT_FTOL_REACHED:
    case NLOPT_XTOL_REACHED:
      return {Status::solved, name};
    case NLOPT_MAXEVAL_REACHED:
      return {global ? Status::acceptable : Status::max_evaluations,
              name + (global ? " (the evaluation budget is how a global method stops)" : "")};
    case NLOPT_MAXTIME_REACHED:
      return {global ? Status::acceptable : Status::max_time,
              name + (global ? " (the time budget is how a global method stops)" : "")};
    case NLOPT_ROUNDOFF_LIMITED:
      return {Status::acceptable, name + " (round-off limited further progress)"};
    case NLOPT_FORCED_STOP:
      return {Status::interrupted, name};
    case NLOPT_INVALID_ARGS:
      return {Status::invalid_problem, name};
    case NLOPT_OUT_OF_MEMORY:
    case NLOPT_FAILURE:
    default:
      return {Status::failed, name};
  }
}

struct OptDeleter {
  void operator()(nlopt_opt opt) const { nlopt_destroy(opt); }
};

}  // namespace

std::string_view nlopt_method_name(NloptMethod method) {
  switch (method) {
    case NloptMethod::slsqp:
      return "nlopt-slsqp";
    case NloptMethod::mma:
      return "nlopt-mma";
    case NloptMethod::ccsaq:
      return "nlopt-ccsaq";
    case NloptMethod::cobyla:
      return "nlopt-cobyla";
    case NloptMethod::bobyqa:
      return "nlopt-bobyqa";
    case NloptMethod::isres:
      return "nlopt-isres";
    case NloptMethod::direct_l:
      return "nlopt-direct";
    case NloptMethod::crs2:
      return "nlopt-crs2";
    case NloptMethod::lbfgs:
      return "nlopt-lbfgs";
  }
  return "nlopt-?";
}

Capabilities nlopt_capabilities(NloptMethod method) {
  switch (method) {
    case NloptMethod::slsqp:
      return {true, false, true, true, false};
    case NloptMethod::mma:
    case NloptMethod::ccsaq:
      return {true, false, true, false, false};
    case NloptMethod::cobyla:
      return {false, false, true, true, false};
    case NloptMethod::bobyqa:
      return {false, false, false, false, false};
    case NloptMethod::lbfgs:
      return {true, false, false, false, false};
    case NloptMethod::isres:
      return {false, true, true, true, true};
    case NloptMethod::direct_l:
    case NloptMethod::crs2:
      return {false, true, false, false, true};
  }
  return {};
}

NloptSolver::NloptSolver(NloptMethod method, SolverOptions options)
    : Solver(std::string(nlopt_method_name(method)), nlopt_capabilities(method), options),
      method_(method) {}

Result NloptSolver::do_solve(const Problem& problem) const {
  const SolverOptions& o = options();
  const bool global = capabilities().global;
  Result result;
  const int n = problem.num_variables();
  std::unique_ptr<nlopt_opt_s, OptDeleter> opt(
      nlopt_create(algorithm_of(method_), static_cast<unsigned>(n)));
  if (!opt) {
    result.status = Status::failed;
    result.message = "nlopt_create failed";
    return result;
  }

  Evaluator evaluator(problem);
  evaluator.set_opt(opt.get());

  const Eigen::VectorXd lower = problem.variable_lower(), upper = problem.variable_upper();
  const Eigen::VectorXd gl = problem.constraint_lower(), gu = problem.constraint_upper();
  ConstraintSet inequalities{&evaluator, {}}, equalities{&evaluator, {}};
  for (int r = 0; r < problem.num_constraints(); ++r) {
    if (gl[r] == gu[r]) {
      equalities.sides.push_back({r, 1.0, gl[r]});
      continue;
    }
    if (std::isfinite(gl[r])) inequalities.sides.push_back({r, -1.0, gl[r]});
    if (std::isfinite(gu[r])) inequalities.sides.push_back({r, 1.0, gu[r]});
  }

  auto check = [&](nlopt_result code, const char* what) {
    if (code < 0)
      throw std::runtime_error(std::string("NLopt rejected ") + what + ": " +
                               nlopt_result_to_string(code));
  };
  check(nlopt_set_lower_bounds(opt.get(), lower.data()), "the lower bounds");
  check(nlopt_set_upper_bounds(opt.get(), upper.data()), "the upper bounds");
  check(nlopt_set_min_objective(opt.get(), objective_callback, &evaluator), "the objective");
  if (!inequalities.sides.empty()) {
    const std::vector<double> tol(inequalities.sides.size(), o.constraint_tolerance);
    check(nlopt_add_inequality_mconstraint(opt.get(), static_cast<unsigned>(tol.size()),
                                           constraint_callback, &inequalities, tol.data()),
          "the inequality constraints");
  }
  if (!equalities.sides.empty()) {
    const std::vector<double> tol(equalities.sides.size(), o.constraint_tolerance);
    check(nlopt_add_equality_mconstraint(opt.get(), static_cast<unsigned>(tol.size()),
                                         constraint_callback, &equalities, tol.data()),
          "the equality constraints");
  }
  // Local methods stop on the relative step size only. A relative objective-change test is a
  // weak criterion: BOBYQA met ftol_rel = 1e-6 on hs038 at f = 7.8 (f* = 0) after a small step.
  // A global method stops on its budget; relative tolerances would end it early.
  if (!global) check(nlopt_set_xtol_rel(opt.get(), o.tolerance), "tolerance");
  check(nlopt_set_maxeval(opt.get(), o.max_evaluations), "max_evaluations");
  if (std::isfinite(o.max_time_s)) check(nlopt_set_maxtime(opt.get(), o.max_time_s), "max_time_s");
  if (o.stop_value > -kInf) check(nlopt_set_stopval(opt.get(), o.stop_value), "stop_value");
  if (o.vector_storage > 0)
    check(nlopt_set_vector_storage(opt.get(), static_cast<unsigned>(o.vector_storage)), "vector_storage");
  nlopt_srand(static_cast<unsigned long>(o.seed));  // global NLopt state: set right before use

  Eigen::VectorXd x = problem.initial_point();
  double f = 0.0;
  const nlopt_result code = nlopt_optimize(opt.get(), x.data(), &f);

  Mapped m = map_result(code, global);
  result.status = m.status;
  result.solver_code = static_cast<int>(code);
  result.solver_message = std::move(m.message);
  if (const char* err = nlopt_get_errmsg(opt.get()); err != nullptr && *err != '\0')
    result.solver_message += std::string(": ") + err;
  if (!evaluator.error().empty()) {
    result.status = Status::failed;
    result.message = "a problem callback threw: " + evaluator.error();
  }
  result.x = std::move(x);
  result.evaluations = evaluator.evaluations();
  result.iterations = evaluator.evaluations();  // NLopt has no iteration notion
  return result;
}

}  // namespace mast::solvers
