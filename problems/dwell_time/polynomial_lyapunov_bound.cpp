#include "mast/problems/dwell_time/polynomial_lyapunov_bound.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>

#include "mast/problems/dwell_time/dwell_time_bisection.hpp"
#include "mast/problems/dwell_time/mode_family.hpp"
#include "mast/problems/dwell_time/morse_bound.hpp"
#include "mast/problems/dwell_time/power_vector.hpp"
#include "mast/solvers/sdp/lmi_problem.hpp"

namespace mast::problems {
namespace {

using solvers::LmiExpression;
using solvers::ScalarVariable;

// "P1", "L12", ...: names of LMI variables and blocks (one-based mode numbers).
std::string label(const char* prefix, std::size_t i, std::size_t j = 0) {
  std::string s = prefix;
  s += std::to_string(i + 1);
  if (j > 0) s += std::to_string(j);
  return s;
}

double extreme_eig(const Eigen::MatrixXd& m, bool largest) {
  const Eigen::VectorXd ev =
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(0.5 * (m + m.transpose()), Eigen::EigenvaluesOnly).eigenvalues();
  return largest ? ev(ev.size() - 1) : ev(0);
}

// The lifted data of one family at one degree, computed once for the whole bisection.
struct Lifted {
  PowerVector power;
  std::vector<Eigen::MatrixXd> original;  // A_i in x
  Eigen::MatrixXd lifted_coordinates;     // U# (empty: x itself)
  std::vector<Eigen::MatrixXd> extended;  // A_i# of U A_i U^{-1}
  std::vector<Eigen::MatrixXd> slacks;    // slack_basis(power)
};

Lifted lifted(const std::vector<Eigen::MatrixXd>& modes, int half_degree, const Eigen::MatrixXd& coordinates) {
  const int n = static_cast<int>(modes[0].rows());
  Lifted l{PowerVector(n, half_degree), modes, {}, {}, {}};
  Eigen::MatrixXd inverse;
  if (coordinates.size()) {
    if (coordinates.rows() != n || coordinates.cols() != n)
      throw std::invalid_argument("polynomial Lyapunov bound: coordinates are " + std::to_string(coordinates.rows()) +
                                  "x" + std::to_string(coordinates.cols()) + ", need " + std::to_string(n) + "x" +
                                  std::to_string(n));
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(coordinates);
    if (!lu.isInvertible()) throw std::invalid_argument("polynomial Lyapunov bound: coordinates are singular");
    inverse = lu.inverse();
    l.lifted_coordinates = lift(l.power, coordinates);
  }
  for (const auto& a : modes)
    l.extended.push_back(extended_matrix(l.power, coordinates.size() ? Eigen::MatrixXd(coordinates * a * inverse) : a));
  l.slacks = slack_basis(l.power);
  return l;
}

// expression += sum_k y_k (s L_k), and the y_k as new variables.
std::vector<ScalarVariable> add_slack(solvers::LmiProblem& lmi, LmiExpression& e, const std::vector<Eigen::MatrixXd>& basis,
                                      const std::string& name, double s) {
  std::vector<ScalarVariable> y;
  for (std::size_t k = 0; k < basis.size(); ++k) {
    y.push_back(lmi.add_scalar(name + "[" + std::to_string(k) + "]"));  // zero-based, as basis order
    e.scalar(y.back(), Eigen::MatrixXd(s * basis[k]));
  }
  return y;
}

Eigen::MatrixXd slack_value(const solvers::LmiProblem& lmi, const std::vector<ScalarVariable>& y,
                            const std::vector<Eigen::MatrixXd>& basis, const Eigen::VectorXd& sol, int d) {
  Eigen::MatrixXd l = Eigen::MatrixXd::Zero(d, d);
  for (std::size_t k = 0; k < y.size(); ++k) l += lmi.value(y[k], sol) * basis[k];
  return l;
}

PolynomialLyapunovTest test_lifted(const std::vector<Eigen::MatrixXd>& modes, const Lifted& l, double dwell_time,
                                   const PolynomialLyapunovOptions& o) {
  const int d = l.power.size();
  const std::size_t m = modes.size();
  solvers::LmiProblem lmi;
  const ScalarVariable t = lmi.add_scalar("t");
  lmi.add_objective(t, -1);
  std::vector<solvers::SymmetricVariable> p;
  for (std::size_t i = 0; i < m; ++i) {
    p.push_back(lmi.add_symmetric(d, label("P", i)));
    LmiExpression lower(d), upper(d);
    lower.matrix(p[i]);
    lmi.add_lmi(label("P", i) + " >= t I", lower.scalar(t, -1));
    upper.identity(1).matrix(p[i], -1);
    lmi.add_lmi(label("P", i) + " <= I", upper);
  }
  // -(A#'P + P A# + L) - t I ⪰ 0 with L = sum y_k L_k.
  std::vector<std::vector<ScalarVariable>> flow;
  for (std::size_t i = 0; i < m; ++i) {
    LmiExpression e(d);
    e.lyapunov(p[i], l.extended[i], -1);
    flow.push_back(add_slack(lmi, e, l.slacks, label("L", i), -1));
    lmi.add_lmi(label("flow in mode ", i), e.scalar(t, -1));
  }
  // -(E'P_j E - P_i + L) - t I ⪰ 0.
  std::vector<std::vector<ScalarVariable>> jump;
  for (std::size_t i = 0; i < m; ++i) {
    const Eigen::MatrixXd e = (l.extended[i] * dwell_time).exp();
    for (std::size_t j = 0; j < m; ++j) {
      if (i == j) continue;
      LmiExpression x(d);
      x.matrix(p[i], 1).congruence(p[j], e, -1);
      jump.push_back(add_slack(lmi, x, l.slacks, label("L", i, j + 1), -1));
      lmi.add_lmi(label("switch ", i) + label(" -> ", j), x.scalar(t, -1));
    }
  }
  const auto r = solvers::solve_lmi(lmi, o.lmi);
  PolynomialLyapunovTest out;
  out.status = r.status;
  out.message = r.solver_message;
  out.iterations = r.iterations;
  if (!r.success()) return out;
  out.margin = lmi.value(t, r.y);
  // Back to x: v(x) = (U x)^{[N]}' P (U x)^{[N]} = x^{[N]}' U#' P U# x^{[N]}.
  const Eigen::MatrixXd back = l.lifted_coordinates.size() ? l.lifted_coordinates : Eigen::MatrixXd::Identity(d, d);
  const auto to_x = [&](const Eigen::MatrixXd& m) { return Eigen::MatrixXd(back.transpose() * m * back); };
  for (const auto& pi : p) out.p.push_back(to_x(lmi.value(pi, r.y)));
  for (const auto& y : flow) out.flow_slack.push_back(to_x(slack_value(lmi, y, l.slacks, r.y, d)));
  for (const auto& y : jump) out.jump_slack.push_back(to_x(slack_value(lmi, y, l.slacks, r.y, d)));
  out.check = check_polynomial_certificate(l.original, l.power.half_degree(), dwell_time, out.p, out.flow_slack,
                                           out.jump_slack);
  out.certified = out.margin > o.margin_tolerance && out.check.passed();
  return out;
}

void require_options(const PolynomialLyapunovOptions& o) {
  if (!(o.relative_tolerance > 0) || o.max_doublings < 0 || o.max_bisections < 0 || !(o.upper_bound >= 0) ||
      !std::isfinite(o.upper_bound) || !(o.lower_bound >= 0) || !std::isfinite(o.lower_bound) || !(o.time_limit_s >= 0))
    throw std::invalid_argument("polynomial Lyapunov bound: need relative_tolerance > 0, finite upper_bound and "
                                "lower_bound >= 0, time_limit_s >= 0 and max_doublings, max_bisections >= 0");
}

}  // namespace

PolynomialCertificateCheck check_polynomial_certificate(const std::vector<Eigen::MatrixXd>& modes, int half_degree,
                                                        double dwell_time, const std::vector<Eigen::MatrixXd>& p,
                                                        const std::vector<Eigen::MatrixXd>& flow_slack,
                                                        const std::vector<Eigen::MatrixXd>& jump_slack) {
  const std::size_t m = modes.size();
  if (p.size() != m || flow_slack.size() != m || jump_slack.size() != m * (m - 1))
    throw std::invalid_argument("polynomial certificate: need one P and one flow slack per mode and one jump slack "
                                "per ordered pair of modes");
  const PowerVector power(static_cast<int>(modes[0].rows()), half_degree);
  PolynomialCertificateCheck c;
  c.min_eig_p = std::numeric_limits<double>::infinity();
  c.max_eig_flow = c.max_eig_jump = -std::numeric_limits<double>::infinity();
  const auto defect = [&](const Eigen::MatrixXd& l) {
    for (double v : represented_coefficients<double>(power, l, power.weights()))
      c.max_slack_defect = std::max(c.max_slack_defect, std::abs(v));
  };
  std::size_t next = 0;
  for (std::size_t i = 0; i < m; ++i) {
    c.min_eig_p = std::min(c.min_eig_p, extreme_eig(p[i], false));
    const Eigen::MatrixXd a = extended_matrix(power, modes[i]);
    c.max_eig_flow = std::max(c.max_eig_flow, extreme_eig(a.transpose() * p[i] + p[i] * a + flow_slack[i], true));
    defect(flow_slack[i]);
    const Eigen::MatrixXd e = lift(power, Eigen::MatrixXd((modes[i] * dwell_time).exp()));
    for (std::size_t j = 0; j < m; ++j) {
      if (i == j) continue;
      const Eigen::MatrixXd& l = jump_slack[next++];
      c.max_eig_jump = std::max(c.max_eig_jump, extreme_eig(e.transpose() * p[j] * e - p[i] + l, true));
      defect(l);
    }
  }
  return c;
}

PolynomialLyapunovTest polynomial_lyapunov_test(const std::vector<Eigen::MatrixXd>& modes, int half_degree,
                                                double dwell_time, const PolynomialLyapunovOptions& o) {
  mode_family(modes);  // validates: sizes, Hurwitz
  if (!(dwell_time >= 0) || !std::isfinite(dwell_time)) {
    std::ostringstream m;
    m << "polynomial Lyapunov bound: dwell time " << dwell_time << " s must be finite and >= 0";
    throw std::invalid_argument(m.str());
  }
  return test_lifted(modes, lifted(modes, half_degree, o.coordinates), dwell_time, o);
}

// Feasibility is monotone in T for the same reason as for the LMI (geromel_colaneri.cpp): the
// flow condition carries a certificate at T to every T' > T.
PolynomialLyapunovBound polynomial_lyapunov_bound(const std::vector<Eigen::MatrixXd>& modes, int half_degree,
                                                  const PolynomialLyapunovOptions& o,
                                                  const std::vector<std::string>& names) {
  const ModeFamily family = mode_family(modes, names);
  if (modes.size() < 2)
    throw std::invalid_argument("polynomial Lyapunov bound: a dwell time needs two or more modes, got " +
                                std::to_string(modes.size()));
  require_options(o);
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  const Lifted l = lifted(modes, half_degree, o.coordinates);
  PolynomialLyapunovBound out;
  out.half_degree = half_degree;
  out.monomials = l.power.size();
  const int d = l.power.size();
  const int m = static_cast<int>(modes.size());
  out.unknowns = 1 + m * d * (d + 1) / 2 + m * m * static_cast<int>(l.slacks.size());
  const std::function<PolynomialLyapunovTest(double)> test = [&](double tau) {
    auto r = test_lifted(modes, l, tau, o);
    ++out.solves;
    out.total_iterations += r.iterations;
    if (o.on_step) {
      std::ostringstream s;
      s << "degree " << 2 * half_degree << ": T = " << tau << " s " << (r.certified ? "certified" : "not certified");
      o.on_step(s.str());
    }
    return r;
  };
  const auto b = bisection_settings(o, "polynomial Lyapunov bound of degree " + std::to_string(2 * half_degree),
                                    slowest_time_constant(modes));
  auto r = bisect_dwell_time<PolynomialLyapunovTest>(b, test, message_and_margin<PolynomialLyapunovTest>);
  out.dwell_time = r.certified;
  out.uncertified_below = r.uncertified_below;
  out.cut_short = r.cut_short;
  out.certificate = std::move(r.at);
  out.wall_time_s = elapsed();
  return out;
}

}  // namespace mast::problems
