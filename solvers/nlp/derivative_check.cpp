#include "mast/solvers/nlp/derivative_check.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <type_traits>

namespace mast::solvers {

namespace {

struct Touched {
  std::vector<int> offsets;
  std::vector<int> sizes;
  std::vector<std::string> names;
};

Touched resolve(const Problem& problem, const std::vector<std::string>& names) {
  Touched t;
  for (const std::string& name : names) {
    t.offsets.push_back(problem.variable_offset(name));
    const auto& vars = problem.variable_blocks();
    const auto it = std::find_if(vars.begin(), vars.end(),
                                 [&](const VariableBlock& v) { return v.name == name; });
    t.sizes.push_back(static_cast<int>(it->initial.size()));
    t.names.push_back(name);
  }
  return t;
}

std::vector<BlockView> views(const Touched& t, const Eigen::VectorXd& x) {
  std::vector<BlockView> v;
  for (std::size_t k = 0; k < t.offsets.size(); ++k)
    v.emplace_back(x.data() + t.offsets[k], t.sizes[k]);
  return v;
}

class Checker {
 public:
  Checker(const DerivativeCheckOptions& o, DerivativeReport& report) : o_(o), report_(report) {}

  double step(double xj) const { return o_.step * std::max(1.0, std::abs(xj)); }

  /// Central difference along variable i of f, which maps a full point to a number or vector.
  template <class F>
  auto central_difference(const Eigen::VectorXd& x, int i, F&& f) const {
    Eigen::VectorXd xp = x, xm = x;
    const double h = step(x[i]);
    xp[i] += h;
    xm[i] -= h;
    const auto fp = f(xp), fm = f(xm);
    return std::remove_cv_t<decltype(fp)>((fp - fm) / (xp[i] - xm[i]));
  }

  void compare(const std::string& function, bool is_cost, const std::string& block,
               const Eigen::MatrixXd& analytic, const Eigen::MatrixXd& declared,
               const Eigen::MatrixXd& numeric) {
    for (Eigen::Index r = 0; r < numeric.rows(); ++r) {
      for (Eigen::Index c = 0; c < numeric.cols(); ++c) {
        ++report_.entries_checked;
        const double a = analytic(r, c), nv = numeric(r, c);
        const bool missing = declared(r, c) == 0.0;
        const double allowed =
            o_.absolute_tolerance + o_.relative_tolerance * std::max(std::abs(a), std::abs(nv));
        // NaN on either side is a mismatch: !(x <= allowed) is true for NaN.
        if (!(std::abs(a - nv) <= allowed))
          report_.mismatches.push_back(
              {function, is_cost, block, static_cast<int>(r), static_cast<int>(c), a, nv, missing});
      }
    }
  }

 private:
  const DerivativeCheckOptions& o_;
  DerivativeReport& report_;
};

}  // namespace

std::string DerivativeMismatch::to_string() const {
  std::ostringstream os;
  os << (is_cost ? "cost term '" : "constraint block '") << function << "', variable block '"
     << variable_block << "', row " << row << ", col " << col << ": analytic " << analytic
     << ", numeric " << numeric;
  if (missing_from_sparsity) os << " (entry missing from the declared sparsity)";
  return os.str();
}

std::string DerivativeReport::to_string() const {
  std::ostringstream os;
  os << mismatches.size() << " mismatches in " << entries_checked << " entries";
  for (const DerivativeMismatch& m : mismatches) os << "\n  " << m.to_string();
  return os.str();
}

DerivativeReport check_derivatives(const Problem& problem, Eigen::Ref<const Eigen::VectorXd> x_in,
                                   const DerivativeCheckOptions& options) {
  problem.validate();
  if (x_in.size() != problem.num_variables())
    throw std::invalid_argument("check_derivatives: x has " + std::to_string(x_in.size()) +
                                " entries; the problem has " +
                                std::to_string(problem.num_variables()) + " variables");
  const Eigen::VectorXd x = x_in;
  DerivativeReport report;
  Checker checker(options, report);

  for (const auto& con : problem.constraint_blocks()) {
    const Touched t = resolve(problem, con->touched());
    const auto at_x = views(t, x);
    for (std::size_t k = 0; k < t.offsets.size(); ++k) {
      const int cols = t.sizes[k];
      const std::vector<Nonzero> pattern = con->sparsity(static_cast<int>(k));
      Eigen::VectorXd values(static_cast<Eigen::Index>(pattern.size()));
      con->jacobian(at_x, static_cast<int>(k), values);
      Eigen::MatrixXd analytic = Eigen::MatrixXd::Zero(con->rows(), cols);
      Eigen::MatrixXd declared = Eigen::MatrixXd::Zero(con->rows(), cols);
      for (std::size_t e = 0; e < pattern.size(); ++e) {
        analytic(pattern[e].row, pattern[e].col) = values[static_cast<Eigen::Index>(e)];
        declared(pattern[e].row, pattern[e].col) = 1.0;
      }
      Eigen::MatrixXd numeric(con->rows(), cols);
      const auto g = [&](const Eigen::VectorXd& p) {
        Eigen::VectorXd out(con->rows());
        con->evaluate(views(t, p), out);
        return out;
      };
      for (int j = 0; j < cols; ++j) numeric.col(j) = checker.central_difference(x, t.offsets[k] + j, g);
      checker.compare(con->name(), false, t.names[k], analytic, declared, numeric);
    }
  }

  for (const auto& term : problem.cost_terms()) {
    const Touched t = resolve(problem, term->touched());
    const auto at_x = views(t, x);
    for (std::size_t k = 0; k < t.offsets.size(); ++k) {
      const int cols = t.sizes[k];
      Eigen::VectorXd grad(cols);
      term->gradient(at_x, static_cast<int>(k), grad);
      Eigen::MatrixXd numeric(1, cols);
      const auto f = [&](const Eigen::VectorXd& p) { return term->evaluate(views(t, p)); };
      for (int j = 0; j < cols; ++j) numeric(0, j) = checker.central_difference(x, t.offsets[k] + j, f);
      checker.compare(term->name(), true, t.names[k], grad.transpose(),
                      Eigen::MatrixXd::Ones(1, cols), numeric);
    }
  }
  return report;
}

}  // namespace mast::solvers
