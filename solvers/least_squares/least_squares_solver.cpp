#include "mast/solvers/least_squares/least_squares_solver.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "mast/common/text.hpp"
#include "mast/solvers/least_squares/ceres_backend.hpp"

namespace mast::solvers {
namespace {

constexpr const char* kCeresNames[] = {"ceres", "ceres-lm", "ceres-dogleg"};

// Counts the evaluations of the first residual block (each back-end evaluates all blocks
// together), with and without Jacobians.
struct Counts {
  std::atomic<int> residuals{0}, jacobians{0};
};

class CountingResiduals final : public ResidualBlock {
 public:
  CountingResiduals(std::shared_ptr<const ResidualBlock> inner, std::shared_ptr<Counts> counts, bool counted)
      : ResidualBlock(inner->name(), inner->touched(), inner->rows()),
        inner_(std::move(inner)),
        counts_(std::move(counts)),
        counted_(counted) {}
  void evaluate(Blocks x, Eigen::Ref<Eigen::VectorXd> r, std::vector<Eigen::MatrixXd>* jacobians) const override {
    if (counted_) {
      ++counts_->residuals;
      if (jacobians != nullptr) ++counts_->jacobians;
    }
    inner_->evaluate(x, r, jacobians);
  }

 private:
  std::shared_ptr<const ResidualBlock> inner_;
  std::shared_ptr<Counts> counts_;
  bool counted_;
};

LeastSquaresProblem counted(const LeastSquaresProblem& p, const std::shared_ptr<Counts>& counts) {
  LeastSquaresProblem out;
  for (const ParameterBlock& b : p.parameter_blocks()) out.add_parameters(b);
  bool first = true;
  for (const auto& r : p.residual_blocks()) {
    out.add_residuals(std::make_shared<CountingResiduals>(r.block, counts, first), r.loss);
    first = false;
  }
  out.set_residual_offset(p.residual_offset());
  return out;
}

LeastSquaresResult nlp_solve(const LeastSquaresProblem& p, const Eigen::VectorXd& scale,
                             const LeastSquaresOptions& o) {
  SolverOptions so = o.nlp;
  so.max_iterations = o.max_iterations;
  so.max_time_s = o.max_time_s;
  const Problem nlp = p.to_nlp(scale);
  const Result r = make_solver(o.solver, so)->solve(nlp);
  LeastSquaresResult out;
  out.status = r.status;
  out.solver_code = r.solver_code;
  out.solver_message = r.solver_message;
  out.message = r.message;
  out.iterations = r.iterations;
  if (r.x.size() == scale.size()) out.x = scale.cwiseProduct(r.x);
  return out;
}

}  // namespace

std::vector<std::string> least_squares_solver_names() {
  std::vector<std::string> names(std::begin(kCeresNames), std::end(kCeresNames));
  for (const std::string& n : solver_names()) names.push_back(n);
  return names;
}

void check_least_squares_solver(std::string_view name) {
  const std::vector<std::string> names = least_squares_solver_names();
  if (std::find(names.begin(), names.end(), name) == names.end())
    throw std::invalid_argument("unknown least-squares solver '" + std::string(name) + "' (known: " +
                                common::join(names) + ")");
}

LeastSquaresResult solve_least_squares(const LeastSquaresProblem& problem, const LeastSquaresOptions& o) {
  check_least_squares_solver(o.solver);
  const auto start = std::chrono::steady_clock::now();
  LeastSquaresResult out;
  try {
    problem.validate();
  } catch (const std::invalid_argument& e) {
    out.status = Status::invalid_problem;
    out.message = e.what();
    out.solver = o.solver;
    return out;
  }
  auto counts = std::make_shared<Counts>();
  const LeastSquaresProblem p = counted(problem, counts);
  try {
    const Eigen::VectorXd scale = p.scale();
    const bool ceres = std::find(std::begin(kCeresNames), std::end(kCeresNames), o.solver) != std::end(kCeresNames);
    out = ceres ? detail::ceres_solve(p, scale, o, o.solver == "ceres-dogleg") : nlp_solve(p, scale, o);
  } catch (const std::exception& e) {  // a residual block threw outside the back-end's guard
    out = {};
    out.status = Status::failed;
    out.message = e.what();
  }
  out.solver = o.solver;
  out.residual_evaluations = counts->residuals;
  out.jacobian_evaluations = counts->jacobians;
  if (out.x.size() == problem.num_parameters()) {
    out.x = out.x.cwiseMax(problem.lower()).cwiseMin(problem.upper());  // round-off of the scaling
    try {
      out.cost = problem.cost(out.x);
    } catch (const std::exception& e) {
      out.status = Status::failed;
      out.message = std::string("the residuals failed at the final point: ") + e.what();
    }
    if (!std::isfinite(out.cost) && out.success()) {
      out.status = Status::numerical_error;
      out.message = "the cost is not finite at the final point";
    }
  }
  out.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace mast::solvers
