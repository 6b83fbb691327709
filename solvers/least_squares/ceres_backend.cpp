#include "mast/solvers/least_squares/ceres_backend.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace mast::solvers::detail {
namespace {

// One mast residual block seen by Ceres: parameters in z, Jacobians row-major in z. mast's
// robust losses act on each residual, Ceres's on the squared norm of a whole block, so the loss
// is applied here: each residual r becomes sign(r) sqrt(rho(r^2)), whose squares sum to the
// robust cost, with the exact Jacobian of that map (rho'(r^2) |r| / sqrt(rho(r^2)) dr/dx).
class CeresResiduals final : public ceres::CostFunction {
 public:
  CeresResiduals(const ResidualBlock& block, RobustLoss loss, std::vector<Eigen::VectorXd> scales,
                 Eigen::VectorXd offset, std::string* error, std::mutex* error_mutex)
      : block_(block), loss_(loss), scales_(std::move(scales)), offset_(std::move(offset)), error_(error),
        error_mutex_(error_mutex) {
    set_num_residuals(block.rows());
    for (const Eigen::VectorXd& s : scales_) mutable_parameter_block_sizes()->push_back(static_cast<int>(s.size()));
  }

  bool Evaluate(double const* const* z, double* residuals, double** jacobians) const override {
    const std::size_t nb = scales_.size();
    std::vector<Eigen::VectorXd> x(nb);
    std::vector<BlockView> views;
    views.reserve(nb);
    for (std::size_t k = 0; k < nb; ++k) {
      x[k] = scales_[k].cwiseProduct(Eigen::Map<const Eigen::VectorXd>(z[k], scales_[k].size()));
      views.emplace_back(x[k].data(), x[k].size());
    }
    std::vector<Eigen::MatrixXd> J;
    if (jacobians != nullptr)
      for (std::size_t k = 0; k < nb; ++k) J.push_back(Eigen::MatrixXd::Zero(block_.rows(), scales_[k].size()));
    Eigen::Map<Eigen::VectorXd> r(residuals, block_.rows());
    try {
      block_.evaluate(Blocks(views), r, jacobians != nullptr ? &J : nullptr);
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> lock(*error_mutex_);
      if (error_->empty()) *error_ = "residual block '" + block_.name() + "': " + e.what();
      return false;
    }
    if (offset_.size() != 0) r += offset_;
    if (loss_.kind != RobustLoss::Kind::squared) {
      double rho[3] = {0, 0, 0};
      for (Eigen::Index i = 0; i < r.size(); ++i) {
        const double a = std::abs(r(i)), s = a * a;
        loss_.evaluate(s, rho);
        const double root = std::sqrt(rho[0]);
        const double slope = s > 0 ? rho[1] * a / root : 1.0;  // d sqrt(rho(r^2)) / d|r|, 1 at r = 0
        r(i) = std::copysign(root, r(i));
        if (jacobians != nullptr)
          for (Eigen::MatrixXd& Jk : J) Jk.row(i) *= slope;
      }
    }
    if (jacobians != nullptr)
      for (std::size_t k = 0; k < nb; ++k)
        if (jacobians[k] != nullptr) {
          using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
          Eigen::Map<RowMajor>(jacobians[k], block_.rows(), scales_[k].size()) = J[k] * scales_[k].asDiagonal();
        }
    return true;
  }

 private:
  const ResidualBlock& block_;
  RobustLoss loss_;
  std::vector<Eigen::VectorXd> scales_;
  Eigen::VectorXd offset_;
  std::string* error_;
  std::mutex* error_mutex_;
};

Status status_of(const ceres::Solver::Summary& s) {
  switch (s.termination_type) {
    case ceres::CONVERGENCE:
    case ceres::USER_SUCCESS: return Status::solved;
    case ceres::NO_CONVERGENCE:
      return s.message.find("time") != std::string::npos ? Status::max_time : Status::max_iterations;
    case ceres::USER_FAILURE: return Status::interrupted;
    case ceres::FAILURE: break;
  }
  return Status::failed;
}

}  // namespace

namespace {

// Stops a phase when a bounded entry has stayed on its bound for two accepted iterations: the
// phase after it holds the entry there (see ceres_solve).
class BoundWatch final : public ceres::IterationCallback {
 public:
  struct Entry {
    const double* z;  // the entry's current value (Ceres updates it every iteration)
    double lower, upper;
    int index;        // into the flat parameters
    int hits = 0;
  };
  explicit BoundWatch(std::vector<Entry> entries) : entries_(std::move(entries)) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    if (!s.step_is_successful || s.iteration == 0) return ceres::SOLVER_CONTINUE;
    for (Entry& e : entries_) {
      const bool on = on_bound(*e.z, e.lower) || on_bound(*e.z, e.upper);
      e.hits = on ? e.hits + 1 : 0;
      if (e.hits >= 2) caught_.push_back(e.index);
    }
    return caught_.empty() ? ceres::SOLVER_CONTINUE : ceres::SOLVER_TERMINATE_SUCCESSFULLY;
  }
  const std::vector<int>& caught() const { return caught_; }
  static bool on_bound(double z, double bound) {
    return std::isfinite(bound) && std::abs(z - bound) <= 1e-12 * (1 + std::abs(bound));
  }

 private:
  std::vector<Entry> entries_;
  std::vector<int> caught_;
};

}  // namespace

// Ceres projects its trust-region steps onto the bounds, which converges slowly (and stops on
// its function tolerance short of the optimum) when the optimum has entries on a bound: the
// step of the free entries keeps being computed with the bound entry's coupling. So the solve
// runs in phases (an active-set method): a phase ends when an entry has stayed on a bound for
// two accepted iterations, and the next phase holds it there; when a phase converges, each held
// entry whose Gauss-Newton step points back inside and would lower the cost by more than the
// function tolerance is released for another phase.
LeastSquaresResult ceres_solve(const LeastSquaresProblem& p, const Eigen::VectorXd& scale,
                               const LeastSquaresOptions& o, bool dogleg) {
  const auto& blocks = p.parameter_blocks();
  const Eigen::VectorXd lo = p.lower(), hi = p.upper();
  const Eigen::Index n = lo.size();
  Eigen::VectorXd x = p.initial_point();
  std::vector<bool> held(static_cast<std::size_t>(n), false);
  std::vector<int> offset(blocks.size());
  for (std::size_t b = 0; b < blocks.size(); ++b) offset[b] = p.parameter_offset(blocks[b].name);
  auto index_of = [&](const std::string& name) {
    for (std::size_t b = 0; b < blocks.size(); ++b)
      if (blocks[b].name == name) return b;
    return blocks.size();  // unreachable after validate()
  };

  LeastSquaresResult out;
  const int max_phases = 2 * static_cast<int>(n) + 2;
  for (int phase = 0; phase < max_phases; ++phase) {
    std::vector<Eigen::VectorXd> z(blocks.size()), block_scale(blocks.size());
    for (std::size_t b = 0; b < blocks.size(); ++b) {
      const auto nb = blocks[b].initial.size();
      block_scale[b] = scale.segment(offset[b], nb);
      z[b] = x.segment(offset[b], nb).cwiseQuotient(block_scale[b]);
    }
    ceres::Problem::Options po;  // owns the cost functions and the manifolds
    ceres::Problem problem(po);
    std::string error;
    std::mutex error_mutex;
    Eigen::Index row = 0;
    std::vector<bool> used(blocks.size(), false);
    for (const auto& res : p.residual_blocks()) {
      std::vector<Eigen::VectorXd> scales;
      std::vector<double*> params;
      for (const std::string& t : res.block->touched()) {
        const std::size_t b = index_of(t);
        scales.push_back(block_scale[b]);
        params.push_back(z[b].data());
        used[b] = true;
      }
      const Eigen::VectorXd off =
          p.residual_offset().size() != 0 ? Eigen::VectorXd(p.residual_offset().segment(row, res.block->rows()))
                                          : Eigen::VectorXd();
      problem.AddResidualBlock(
          new CeresResiduals(*res.block, res.loss, std::move(scales), off, &error, &error_mutex), nullptr, params);
      row += res.block->rows();
    }
    std::vector<BoundWatch::Entry> watched;
    for (std::size_t b = 0; b < blocks.size(); ++b) {
      if (!used[b]) continue;
      const auto nb = static_cast<int>(z[b].size());
      std::vector<int> fixed;
      for (int j = 0; j < nb; ++j) {
        const int i = offset[b] + j;
        const double l = lo(i), u = hi(i), sj = block_scale[b](j);
        if (l == u || held[static_cast<std::size_t>(i)]) {
          fixed.push_back(j);
          continue;
        }
        if (std::isfinite(l)) problem.SetParameterLowerBound(z[b].data(), j, l / sj);
        if (std::isfinite(u)) problem.SetParameterUpperBound(z[b].data(), j, u / sj);
        if (std::isfinite(l) || std::isfinite(u)) watched.push_back({z[b].data() + j, l / sj, u / sj, i});
      }
      if (static_cast<int>(fixed.size()) == nb) {
        problem.SetParameterBlockConstant(z[b].data());
      } else if (!fixed.empty()) {
        problem.SetManifold(z[b].data(), new ceres::SubsetManifold(nb, fixed));
      }
    }
    BoundWatch watch(std::move(watched));

    ceres::Solver::Options so;
    so.minimizer_type = ceres::TRUST_REGION;
    so.trust_region_strategy_type = dogleg ? ceres::DOGLEG : ceres::LEVENBERG_MARQUARDT;
    so.linear_solver_type = ceres::DENSE_QR;
    so.max_num_iterations = std::max(1, o.max_iterations - out.iterations);
    so.max_solver_time_in_seconds = std::isfinite(o.max_time_s) ? std::max(1e-3, o.max_time_s - out.wall_time_s) : 1e9;
    so.function_tolerance = o.function_tolerance;
    so.gradient_tolerance = o.gradient_tolerance;
    so.parameter_tolerance = o.parameter_tolerance;
    so.num_threads = 1;  // concurrency comes from fits side by side, not from inside one
    so.logging_type = ceres::SILENT;
    so.minimizer_progress_to_stdout = false;
    so.update_state_every_iteration = true;
    so.callbacks.push_back(&watch);
    std::string why;
    if (!so.IsValid(&why)) {
      out.status = Status::invalid_problem;
      out.message = "Ceres options: " + why;
      return out;
    }
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem, &summary);

    out.status = status_of(summary);
    out.solver_code = static_cast<int>(summary.termination_type);
    out.solver_message = summary.message;
    out.message = error;
    out.iterations += summary.num_successful_steps + summary.num_unsuccessful_steps;
    out.wall_time_s += summary.total_time_in_seconds;  // the phases' time, for the time limit
    for (std::size_t b = 0; b < blocks.size(); ++b)
      x.segment(offset[b], z[b].size()) = block_scale[b].cwiseProduct(z[b]);
    if (!error.empty() && out.status == Status::solved) out.status = Status::failed;
    if (!out.success()) break;
    if (!watch.caught().empty()) {  // an entry settled on a bound: hold it there
      for (int i : watch.caught()) held[static_cast<std::size_t>(i)] = true;
      continue;
    }
    // Converged with the held entries fixed: release those the data pull back inside.
    bool released = false;
    if (std::find(held.begin(), held.end(), true) != held.end()) {
      Eigen::VectorXd r;
      Eigen::MatrixXd J;
      p.evaluate(x, r, &J);
      const Eigen::VectorXd w = p.loss_weights(r);
      const double cost = p.cost_of_residuals(r);
      for (Eigen::Index i = 0; i < n; ++i) {
        if (!held[static_cast<std::size_t>(i)]) continue;
        const double g = J.col(i).dot(w.cwiseProduct(r)), h = J.col(i).cwiseAbs2().dot(w);
        const bool inward = (BoundWatch::on_bound(x(i), lo(i)) && g < 0) || (BoundWatch::on_bound(x(i), hi(i)) && g > 0);
        if (inward && h > 0 && g * g / (2 * h) > o.function_tolerance * cost) {
          held[static_cast<std::size_t>(i)] = false;
          released = true;
        }
      }
    }
    if (!released) break;
  }
  out.x = x;
  out.wall_time_s = 0;  // measured by solve_least_squares
  return out;
}

}  // namespace mast::solvers::detail
