#include "mast/solvers/sdp/lmi_problem.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <tuple>

namespace mast::solvers {
namespace {

int tri_index(int a, int b) { return b * (b + 1) / 2 + a; }  // a <= b

std::string shape(const Eigen::MatrixXd& m) {
  return std::to_string(m.rows()) + " x " + std::to_string(m.cols());
}

void require_symmetric(const Eigen::MatrixXd& m, const std::string& what) {
  if (m.rows() != m.cols()) throw std::invalid_argument(what + " must be square, got " + shape(m));
  if (!m.allFinite()) throw std::invalid_argument(what + " has a value that is not finite");
  const double asym = (m - m.transpose()).cwiseAbs().maxCoeff();
  if (asym > 1e-12 * (1 + m.cwiseAbs().maxCoeff())) {
    std::ostringstream s;
    s << what << " is not symmetric: max |M - M'| = " << asym;
    throw std::invalid_argument(s.str());
  }
}

}  // namespace

LmiExpression::LmiExpression(int size) : size_(size) {
  if (size < 1) throw std::invalid_argument("LMI expression: size must be >= 1, got " + std::to_string(size));
  constant_ = Eigen::MatrixXd::Zero(size, size);
}

LmiExpression& LmiExpression::constant(const Eigen::MatrixXd& f0) {
  if (f0.rows() != size_ || f0.cols() != size_)
    throw std::invalid_argument("LMI expression: constant is " + shape(f0) + ", the expression is " +
                                std::to_string(size_) + " x " + std::to_string(size_));
  require_symmetric(f0, "LMI expression: constant");
  constant_ += 0.5 * (f0 + f0.transpose());  // exactly symmetric: CSDP rejects anything else
  return *this;
}

LmiExpression& LmiExpression::identity(double s) {
  constant_.diagonal().array() += s;
  return *this;
}

LmiExpression& LmiExpression::scalar(ScalarVariable t, double s) {
  return scalar(t, Eigen::MatrixXd(s * Eigen::MatrixXd::Identity(size_, size_)));
}

LmiExpression& LmiExpression::scalar(ScalarVariable t, const Eigen::MatrixXd& s) {
  Term term;
  term.variable = t.id;
  term.s = s;
  terms_.push_back(std::move(term));
  return *this;
}

LmiExpression& LmiExpression::matrix(SymmetricVariable p, double s) {
  const Eigen::MatrixXd i = Eigen::MatrixXd::Identity(size_, size_);
  return product(p, i, i, 0.5 * s);
}

LmiExpression& LmiExpression::lyapunov(SymmetricVariable p, const Eigen::MatrixXd& a, double s) {
  return product(p, Eigen::MatrixXd::Identity(a.rows(), a.cols()), a, s);
}

LmiExpression& LmiExpression::congruence(SymmetricVariable p, const Eigen::MatrixXd& m, double s) {
  return product(p, m, m, 0.5 * s);
}

LmiExpression& LmiExpression::product(SymmetricVariable p, const Eigen::MatrixXd& l,
                                      const Eigen::MatrixXd& r, double s) {
  Term term;
  term.symmetric = true;
  term.variable = p.id;
  term.l = l;
  term.r = r;
  term.scale = s;
  terms_.push_back(std::move(term));
  return *this;
}

ScalarVariable LmiProblem::add_scalar(const std::string& name) {
  variables_.push_back({name, 0, num_y()});
  objective_.push_back(0);
  return {static_cast<int>(variables_.size()) - 1};
}

SymmetricVariable LmiProblem::add_symmetric(int n, const std::string& name) {
  if (n < 1) throw std::invalid_argument(name + ": a symmetric variable needs size >= 1, got " + std::to_string(n));
  variables_.push_back({name, n, num_y()});
  objective_.resize(objective_.size() + n * (n + 1) / 2, 0.0);
  return {static_cast<int>(variables_.size()) - 1};
}

const LmiProblem::Variable& LmiProblem::variable(int id, bool symmetric, const std::string& where) const {
  if (id < 0 || id >= static_cast<int>(variables_.size()))
    throw std::invalid_argument(where + ": variable handle " + std::to_string(id) + " is not of this problem");
  const Variable& v = variables_[id];
  if ((v.size > 0) != symmetric)
    throw std::invalid_argument(where + ": " + v.name + " is " + (v.size > 0 ? "a matrix" : "a scalar") +
                                " variable, used as " + (symmetric ? "a matrix" : "a scalar"));
  return v;
}

void LmiProblem::add_objective(ScalarVariable t, double weight) {
  objective_[variable(t.id, false, "objective").offset] += weight;
}

void LmiProblem::add_objective_trace(SymmetricVariable p, double weight) {
  const Variable& v = variable(p.id, true, "objective");
  for (int a = 0; a < v.size; ++a) objective_[v.offset + tri_index(a, a)] += weight;
}

void LmiProblem::add_lmi(const std::string& name, const LmiExpression& e) {
  const int n = e.size();
  Block block;
  block.name = name;
  block.size = n;
  block.constant = e.constant_;
  if (!block.constant.allFinite()) throw std::invalid_argument("LMI " + name + ": the constant is not finite");
  std::vector<Entry> raw;
  const auto add_upper = [&](int y, const Eigen::MatrixXd& g) {
    for (int c = 0; c < n; ++c)
      for (int r = 0; r <= c; ++r)
        if (g(r, c) != 0) raw.push_back({y, r, c, g(r, c)});
  };
  for (const auto& term : e.terms_) {
    const std::string where = "LMI " + name;
    const Variable& v = variable(term.variable, term.symmetric, where);
    if (!std::isfinite(term.scale)) throw std::invalid_argument(where + ": a scale of " + v.name + " is not finite");
    if (!term.symmetric) {
      if (term.s.rows() != n) throw std::invalid_argument(where + ": the matrix multiplying " + v.name + " is " +
                                                          shape(term.s) + ", the block is " + std::to_string(n) + " x " + std::to_string(n));
      require_symmetric(term.s, where + ": the matrix multiplying " + v.name);
      add_upper(v.offset, 0.5 * (term.s + term.s.transpose()));
      continue;
    }
    const Eigen::MatrixXd& l = term.l;
    const Eigen::MatrixXd& r = term.r;
    if (l.rows() != v.size || r.rows() != v.size || l.cols() != n || r.cols() != n)
      throw std::invalid_argument(where + ": a term in " + v.name + " (" + std::to_string(v.size) + " x " +
                                  std::to_string(v.size) + ") has factors " + shape(l) + " and " + shape(r) +
                                  "; both must be " + std::to_string(v.size) + " x " + std::to_string(n));
    if (!l.allFinite() || !r.allFinite())
      throw std::invalid_argument(where + ": a factor of the term in " + v.name + " is not finite");
    // P = sum_{a<=b} p_ab E_ab with E_ab = e_a e_b' + e_b e_a' (a < b) or e_a e_a'; the coefficient
    // of p_ab in L'PR + R'PL is l_a r_b' + r_b l_a' (+ l_b r_a' + r_a l_b' if a < b), l_a = row a of L.
    for (int b = 0; b < v.size; ++b) {
      for (int a = 0; a <= b; ++a) {
        const Eigen::VectorXd la = l.row(a).transpose(), rb = r.row(b).transpose();
        Eigen::MatrixXd g = la * rb.transpose();
        if (a != b) g += l.row(b).transpose() * r.row(a);
        add_upper(v.offset + tri_index(a, b), term.scale * (g + g.transpose()));
      }
    }
  }
  // Merge repeated (y, row, col) and drop exact cancellations.
  std::sort(raw.begin(), raw.end(), [](const Entry& x, const Entry& z) {
    return std::tie(x.y, x.row, x.col) < std::tie(z.y, z.row, z.col);
  });
  for (const auto& en : raw) {
    if (!block.entries.empty() && block.entries.back().y == en.y && block.entries.back().row == en.row &&
        block.entries.back().col == en.col)
      block.entries.back().value += en.value;
    else
      block.entries.push_back(en);
  }
  std::erase_if(block.entries, [](const Entry& en) { return en.value == 0; });
  blocks_.push_back(std::move(block));
}

double LmiProblem::value(ScalarVariable t, const Eigen::VectorXd& y) const {
  return y(variable(t.id, false, "value").offset);
}

Eigen::MatrixXd LmiProblem::value(SymmetricVariable p, const Eigen::VectorXd& y) const {
  const Variable& v = variable(p.id, true, "value");
  if (y.size() != num_y())
    throw std::invalid_argument("value of " + v.name + ": y has length " + std::to_string(y.size()) +
                                ", the problem has " + std::to_string(num_y()));
  Eigen::MatrixXd m(v.size, v.size);
  for (int b = 0; b < v.size; ++b)
    for (int a = 0; a <= b; ++a) m(a, b) = m(b, a) = y(v.offset + tri_index(a, b));
  return m;
}

Eigen::MatrixXd LmiProblem::evaluate(int block, const Eigen::VectorXd& y) const {
  const Block& b = blocks_.at(block);
  Eigen::MatrixXd f = b.constant;
  for (const auto& en : b.entries) {
    f(en.row, en.col) += y(en.y) * en.value;
    if (en.row != en.col) f(en.col, en.row) += y(en.y) * en.value;
  }
  return f;
}

std::string LmiProblem::y_name(int k) const {
  for (const auto& v : variables_) {
    if (v.size == 0 && k == v.offset) return v.name;
    if (v.size > 0 && k >= v.offset && k < v.offset + v.size * (v.size + 1) / 2) {
      int b = 0;
      while (tri_index(0, b + 1) <= k - v.offset) ++b;
      const int a = k - v.offset - tri_index(0, b);
      return v.name + "(" + std::to_string(a + 1) + "," + std::to_string(b + 1) + ")";
    }
  }
  return "y[" + std::to_string(k) + "]";
}

void LmiProblem::require_well_posed() const {
  if (num_y() == 0) throw std::invalid_argument("LMI problem: no variables");
  if (blocks_.empty()) throw std::invalid_argument("LMI problem: no LMI blocks");
  std::vector<bool> used(num_y(), false);
  for (const auto& b : blocks_)
    for (const auto& en : b.entries) used[en.y] = true;
  for (int k = 0; k < num_y(); ++k)
    if (!used[k])
      throw std::invalid_argument("LMI problem: " + y_name(k) +
                                  " appears in no LMI block (its value would be undetermined)");
  for (int k = 0; k < num_y(); ++k)
    if (!std::isfinite(objective_[k]))
      throw std::invalid_argument("LMI problem: the objective weight of " + y_name(k) + " is not finite");
}

}  // namespace mast::solvers
