#include "mast/problems/dwell_time/geromel_colaneri_penalty.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>

#include "mast/problems/dwell_time/dwell_time_bisection.hpp"
#include "mast/problems/dwell_time/lyapunov_equation.hpp"
#include "mast/problems/dwell_time/mode_family.hpp"
#include "mast/problems/dwell_time/morse_bound.hpp"
#include "mast/solvers/nlp/blocks.hpp"
#include "mast/solvers/nlp/problem.hpp"
#include "mast/solvers/nlp/solver.hpp"

namespace mast::problems {
namespace {

// ||[C]_-||_F^2 and [C]_- of a symmetric C.
struct NegativePart {
  double squared_norm = 0;
  Eigen::MatrixXd part;
};

NegativePart negative_part(const Eigen::MatrixXd& c) {
  const Eigen::MatrixXd sym = 0.5 * (c + c.transpose());
  // Most blocks are positive definite once the minimiser gets close: a Cholesky factorisation,
  // several times cheaper than the eigendecomposition, shows that their negative part is zero.
  if (Eigen::LLT<Eigen::MatrixXd>(sym).info() == Eigen::Success) return {};
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(sym);
  const Eigen::VectorXd lambda = eig.eigenvalues().cwiseMin(0.0);
  NegativePart out;
  out.squared_norm = lambda.squaredNorm();
  if (out.squared_norm > 0) out.part = eig.eigenvectors() * lambda.asDiagonal() * eig.eigenvectors().transpose();
  return out;
}

// f and its gradient over x = (vec P_1, ..., vec P_m), P_i full n x n (symmetrised on use). NLopt
// asks for f and the gradient at the same x: both are computed together and cached.
class Penalty final : public solvers::CostTerm {
 public:
  Penalty(const std::vector<Eigen::MatrixXd>& modes, const std::vector<Eigen::MatrixXd>& jumps, double margin)
      : CostTerm("lmi_penalty", {"p"}), modes_(modes), jumps_(jumps), margin_(margin) {}

  double evaluate(solvers::Blocks x) const override {
    update(x[0]);
    return f_;
  }
  void gradient(solvers::Blocks x, int, Eigen::Ref<Eigen::VectorXd> grad) const override {
    update(x[0]);
    grad = gradient_;
  }

 private:
  void update(const Eigen::VectorXd& x) const {
    if (x.size() == at_.size() && x == at_) return;
    at_ = x;
    const Eigen::Index n = modes_[0].rows();
    const std::size_t m = modes_.size();
    std::vector<Eigen::MatrixXd> p(m), g(m, Eigen::MatrixXd::Zero(n, n));
    for (std::size_t i = 0; i < m; ++i) {
      const Eigen::Map<const Eigen::MatrixXd> raw(x.data() + static_cast<Eigen::Index>(i) * n * n, n, n);
      p[i] = 0.5 * (raw + raw.transpose());
    }
    const Eigen::MatrixXd id = Eigen::MatrixXd::Identity(n, n);
    f_ = 0;
    // d f = 2 <[C]_-, dC> for each block C.
    for (std::size_t i = 0; i < m; ++i) {
      const auto pos = negative_part(p[i] - id);
      if (pos.squared_norm > 0) f_ += pos.squared_norm, g[i] += 2 * pos.part;
      const auto& a = modes_[i];
      const auto flow = negative_part(-(a.transpose() * p[i] + p[i] * a) - margin_ * id);
      if (flow.squared_norm > 0) f_ += flow.squared_norm, g[i] -= 2 * (a * flow.part + flow.part * a.transpose());
      for (std::size_t j = 0; j < m; ++j) {
        if (i == j) continue;
        const auto& e = jumps_[i];
        const auto jump = negative_part(p[i] - e.transpose() * p[j] * e - margin_ * id);
        if (jump.squared_norm > 0) {
          f_ += jump.squared_norm;
          g[i] += 2 * jump.part;
          g[j] -= 2 * e * jump.part * e.transpose();
        }
      }
    }
    gradient_.resize(x.size());
    for (std::size_t i = 0; i < m; ++i)
      Eigen::Map<Eigen::MatrixXd>(gradient_.data() + static_cast<Eigen::Index>(i) * n * n, n, n) = g[i];
  }

  const std::vector<Eigen::MatrixXd>& modes_;
  const std::vector<Eigen::MatrixXd>& jumps_;
  double margin_;
  mutable Eigen::VectorXd at_, gradient_;
  mutable double f_ = 0;
};

std::vector<Eigen::MatrixXd> lyapunov_start(const std::vector<Eigen::MatrixXd>& modes) {
  std::vector<Eigen::MatrixXd> out;
  for (const auto& a : modes) {
    Eigen::MatrixXd p = solve_lyapunov_equation(a, Eigen::MatrixXd::Identity(a.rows(), a.cols()));
    const double low = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(p, Eigen::EigenvaluesOnly).eigenvalues()(0);
    out.push_back(p / low);  // P ⪰ I, flow margin as large as the scaling allows
  }
  return out;
}

}  // namespace

PenaltyLmiTest geromel_colaneri_penalty_test(const std::vector<Eigen::MatrixXd>& modes, double dwell_time,
                                             const PenaltyLmiOptions& o, const std::vector<Eigen::MatrixXd>& start) {
  mode_family(modes);  // validates
  const Eigen::Index n = modes[0].rows();
  const std::size_t m = modes.size();
  std::vector<Eigen::MatrixXd> jumps;
  for (const auto& a : modes) jumps.push_back((a * dwell_time).exp());
  const std::vector<Eigen::MatrixXd> initial = start.size() == m ? start : lyapunov_start(modes);
  Eigen::VectorXd x0(static_cast<Eigen::Index>(m) * n * n);
  for (std::size_t i = 0; i < m; ++i)
    Eigen::Map<Eigen::MatrixXd>(x0.data() + static_cast<Eigen::Index>(i) * n * n, n, n) = initial[i];
  solvers::Problem problem;
  problem.add_variables(solvers::variables("p", x0));
  problem.add_cost(std::make_shared<Penalty>(modes, jumps, o.margin));
  solvers::SolverOptions so;
  so.max_evaluations = o.max_evaluations;
  so.stop_value = 0;  // f = 0 exactly: every block has the margin
  so.vector_storage = 20;  // NLopt's heuristic keeps hundreds at this size: most of the time
  so.tolerance = 1e-9;  // relative step: ends a T whose minimum is above zero
  const auto r = solvers::make_solver("nlopt-lbfgs", so)->solve(problem);
  PenaltyLmiTest out;
  out.evaluations = r.evaluations;
  out.message = r.solver_message.empty() ? r.message : r.solver_message;
  if (r.x.size() != x0.size()) return out;
  out.penalty = r.f;
  for (std::size_t i = 0; i < m; ++i) {
    const Eigen::Map<const Eigen::MatrixXd> raw(r.x.data() + static_cast<Eigen::Index>(i) * n * n, n, n);
    out.p.push_back(0.5 * (raw + raw.transpose()));
  }
  out.check = check_lmi_certificate(modes, out.p, dwell_time);
  out.certified = out.check.passed();
  return out;
}

PenaltyLmiBound geromel_colaneri_penalty_bound(const std::vector<Eigen::MatrixXd>& modes, const PenaltyLmiOptions& o,
                                               const std::vector<std::string>& names) {
  mode_family(modes, names);
  if (modes.size() < 2)
    throw std::invalid_argument("Geromel-Colaneri (penalty): a dwell time needs two or more modes, got " +
                                std::to_string(modes.size()));
  if (!(o.relative_tolerance > 0) || !(o.margin > 0) || o.max_evaluations < 1 || !(o.time_limit_s >= 0))
    throw std::invalid_argument("Geromel-Colaneri (penalty): need relative_tolerance > 0, margin > 0, "
                                "max_evaluations >= 1 and time_limit_s >= 0");
  PenaltyLmiBound out;
  std::vector<Eigen::MatrixXd> warm;  // the last certified P_i: the next T starts from them
  const std::function<PenaltyLmiTest(double)> test = [&](double tau) {
    auto r = geromel_colaneri_penalty_test(modes, tau, o, warm);
    ++out.bound.solves;
    out.evaluations += r.evaluations;
    out.bound.total_iterations += r.evaluations;
    if (r.certified) warm = r.p;
    if (o.on_step) {
      std::ostringstream s;
      s << "T = " << tau << " s " << (r.certified ? "certified" : "not certified") << " (" << r.evaluations
        << " evaluations)";
      o.on_step(s.str());
    }
    return r;
  };
  const auto bisection = bisection_settings(o, "Geromel-Colaneri (penalty)", slowest_time_constant(modes));
  auto r = bisect_dwell_time<PenaltyLmiTest>(bisection, test, [](const PenaltyLmiTest& t) {
    std::ostringstream m;
    m << "penalty " << t.penalty << ", " << t.message;
    return m.str();
  });
  out.cut_short = r.cut_short;
  const PenaltyLmiTest& at_hi = r.at;
  const double hi = r.certified, lo = r.uncertified_below;
  auto& b = out.bound;
  b.dwell_time = hi;
  b.uncertified_below = lo;
  b.certificate.certified = true;
  b.certificate.p = at_hi.p;
  b.certificate.check = at_hi.check;
  b.certificate.margin = std::min({at_hi.check.min_eig_p, -at_hi.check.max_eig_lyapunov, -at_hi.check.max_eig_jump});
  b.certificate.status = solvers::Status::solved;
  b.certificate.message = "L-BFGS on the LMI penalty: " + at_hi.message;
  b.certificate.iterations = at_hi.evaluations;
  return out;
}

}  // namespace mast::problems
