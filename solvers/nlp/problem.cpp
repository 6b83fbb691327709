#include "mast/solvers/nlp/problem.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <set>
#include <sstream>
#include <stdexcept>
#include <unordered_map>
#include <utility>
#include "mast/common/text.hpp"
#include "mast/common/assert.hpp"

namespace mast::solvers {

struct Problem::Layout {
  int n = 0;
  int m = 0;
  std::vector<int> var_offset;                     // per variable block
  std::vector<int> con_offset;                     // first row of each constraint block
  std::vector<std::vector<int>> con_blocks;        // variable-block index of each touched block
  std::vector<std::vector<int>> con_value_offset;  // where each Jacobian block's values start
  std::vector<std::vector<int>> con_nnz;
  std::vector<std::vector<int>> cost_blocks;
  std::vector<Nonzero> structure;
  Eigen::VectorXd xl, xu, x0, gl, gu;
  std::unordered_map<std::string, int> var_index;
  std::unordered_map<std::string, int> con_index;
};

namespace {

[[noreturn]] void fail(const std::string& message) { throw std::invalid_argument(message); }

// Returns the variable-block index of every touched name; names the owner in every error.
std::vector<int> resolve_touched(const std::string& owner, const std::vector<std::string>& touched,
                                 const std::unordered_map<std::string, int>& var_index) {
  if (touched.empty()) fail(owner + " touches no variable block");
  std::vector<int> indices;
  std::set<std::string> seen;
  for (const std::string& t : touched) {
    const auto it = var_index.find(t);
    if (it == var_index.end()) fail(owner + " touches unknown variable block '" + t + "'");
    if (!seen.insert(t).second) fail(owner + " lists variable block '" + t + "' twice");
    indices.push_back(it->second);
  }
  return indices;
}

void check_bounds(const std::string& owner, const Eigen::VectorXd& lower,
                  const Eigen::VectorXd& upper) {
  for (Eigen::Index i = 0; i < lower.size(); ++i) {
    if (std::isnan(lower[i]) || std::isnan(upper[i]))
      fail(owner + ": bound at index " + std::to_string(i) + " is NaN");
    if (lower[i] > upper[i])
      fail(owner + ": lower bound " + common::shortest(lower[i]) + " > upper bound " + common::shortest(upper[i]) +
           " at index " + std::to_string(i));
    if (lower[i] == upper[i] && std::isinf(lower[i]))
      fail(owner + ": lower == upper == " + common::shortest(lower[i]) + " at index " + std::to_string(i) +
           " cannot be met");
  }
}

std::shared_ptr<const Problem::Layout> build_layout(
    const std::vector<VariableBlock>& variables,
    const std::vector<std::shared_ptr<const ConstraintBlock>>& constraints,
    const std::vector<std::shared_ptr<const CostTerm>>& costs) {
  auto L = std::make_shared<Problem::Layout>();
  if (variables.empty()) fail("problem has no variable blocks");

  std::unordered_map<std::string, std::string> kind_of;  // names are unique across all kinds
  auto claim = [&](const std::string& name, const std::string& kind) {
    if (name.empty()) fail("a " + kind + " has an empty name");
    const auto [it, inserted] = kind_of.emplace(name, kind);
    if (!inserted)
      fail("duplicate block name '" + name + "' (" + it->second + " and " + kind + ")");
  };

  for (std::size_t b = 0; b < variables.size(); ++b) {
    const VariableBlock& v = variables[b];
    claim(v.name, "variable block");
    const std::string owner = "variable block '" + v.name + "'";
    if (v.lower.size() != v.upper.size() || v.lower.size() != v.initial.size())
      fail(owner + ": lower, upper and initial have " + std::to_string(v.lower.size()) + ", " +
           std::to_string(v.upper.size()) + " and " + std::to_string(v.initial.size()) +
           " entries; they must be equal");
    check_bounds(owner, v.lower, v.upper);
    for (Eigen::Index i = 0; i < v.initial.size(); ++i) {
      if (!std::isfinite(v.initial[i]))
        fail(owner + ": initial value at index " + std::to_string(i) + " is not finite");
      if (v.initial[i] < v.lower[i] || v.initial[i] > v.upper[i])
        fail(owner + ": initial value " + common::shortest(v.initial[i]) + " at index " + std::to_string(i) +
             " is outside [" + common::shortest(v.lower[i]) + ", " + common::shortest(v.upper[i]) + "]");
    }
    L->var_index.emplace(v.name, static_cast<int>(b));
    L->var_offset.push_back(L->n);
    L->n += static_cast<int>(v.initial.size());
  }
  if (L->n == 0) fail("problem has no variables: every variable block is empty");

  auto check_sizes = [&](const std::string& owner, const std::vector<int>& blocks,
                         auto&& expected_size) {
    for (std::size_t k = 0; k < blocks.size(); ++k) {
      const int expected = expected_size(static_cast<int>(k));
      const VariableBlock& v = variables[static_cast<std::size_t>(blocks[k])];
      if (expected >= 0 && expected != v.initial.size())
        fail(owner + " expects variable block '" + v.name + "' to have " +
             std::to_string(expected) + " entries; it has " + std::to_string(v.initial.size()));
    }
  };

  for (std::size_t c = 0; c < constraints.size(); ++c) {
    if (!constraints[c]) fail("constraint block #" + std::to_string(c) + " is null");
    const ConstraintBlock& con = *constraints[c];
    claim(con.name(), "constraint block");
    const std::string owner = "constraint block '" + con.name() + "'";
    if (con.lower().size() != con.upper().size())
      fail(owner + ": lower has " + std::to_string(con.lower().size()) + " rows, upper " +
           std::to_string(con.upper().size()));
    check_bounds(owner, con.lower(), con.upper());
    std::vector<int> blocks = resolve_touched(owner, con.touched(), L->var_index);
    check_sizes(owner, blocks, [&](int k) { return con.expected_size(k); });

    std::vector<int> value_offset, nnz;
    for (std::size_t k = 0; k < blocks.size(); ++k) {
      const VariableBlock& v = variables[static_cast<std::size_t>(blocks[k])];
      const int cols = static_cast<int>(v.initial.size());
      const std::vector<Nonzero> pattern = con.sparsity(static_cast<int>(k));
      std::set<std::pair<int, int>> seen;
      for (const Nonzero& e : pattern) {
        // Appended piecewise: `"(" + std::to_string(...)` trips a GCC 12 -Wrestrict false positive.
        std::string entry = std::to_string(e.row);
        entry.insert(entry.begin(), '(');
        entry += ", " + std::to_string(e.col) + ")";
        if (e.row < 0 || e.row >= con.rows() || e.col < 0 || e.col >= cols)
          fail(owner + ": sparsity entry " + entry + " for variable block '" + v.name +
               "' is outside its " + std::to_string(con.rows()) + " x " + std::to_string(cols) +
               " Jacobian block");
        if (!seen.insert({e.row, e.col}).second)
          fail(owner + ": sparsity entry " + entry + " for variable block '" + v.name +
               "' is listed twice");
        L->structure.push_back(
            {L->m + e.row, L->var_offset[static_cast<std::size_t>(blocks[k])] + e.col});
      }
      value_offset.push_back(static_cast<int>(L->structure.size() - pattern.size()));
      nnz.push_back(static_cast<int>(pattern.size()));
    }
    L->con_index.emplace(con.name(), static_cast<int>(c));
    L->con_offset.push_back(L->m);
    L->con_blocks.push_back(std::move(blocks));
    L->con_value_offset.push_back(std::move(value_offset));
    L->con_nnz.push_back(std::move(nnz));
    L->m += con.rows();
  }

  for (std::size_t t = 0; t < costs.size(); ++t) {
    if (!costs[t]) fail("cost term #" + std::to_string(t) + " is null");
    const CostTerm& term = *costs[t];
    claim(term.name(), "cost term");
    const std::string owner = "cost term '" + term.name() + "'";
    std::vector<int> blocks = resolve_touched(owner, term.touched(), L->var_index);
    check_sizes(owner, blocks, [&](int k) { return term.expected_size(k); });
    L->cost_blocks.push_back(std::move(blocks));
  }

  L->xl.resize(L->n);
  L->xu.resize(L->n);
  L->x0.resize(L->n);
  for (std::size_t b = 0; b < variables.size(); ++b) {
    const auto size = variables[b].initial.size();
    L->xl.segment(L->var_offset[b], size) = variables[b].lower;
    L->xu.segment(L->var_offset[b], size) = variables[b].upper;
    L->x0.segment(L->var_offset[b], size) = variables[b].initial;
  }
  L->gl.resize(L->m);
  L->gu.resize(L->m);
  for (std::size_t c = 0; c < constraints.size(); ++c) {
    L->gl.segment(L->con_offset[c], constraints[c]->rows()) = constraints[c]->lower();
    L->gu.segment(L->con_offset[c], constraints[c]->rows()) = constraints[c]->upper();
  }
  return L;
}

std::vector<BlockView> views_of(const Problem::Layout& L, const std::vector<VariableBlock>& vars,
                                const std::vector<int>& blocks, const double* x) {
  std::vector<BlockView> views;
  views.reserve(blocks.size());
  for (const int b : blocks)
    views.emplace_back(x + L.var_offset[static_cast<std::size_t>(b)],
                       vars[static_cast<std::size_t>(b)].initial.size());
  return views;
}

void check_size(const char* what, Eigen::Index got, int expected) {
  if (got != expected)
    throw std::invalid_argument(std::string(what) + " has " + std::to_string(got) +
                                " entries; the problem needs " + std::to_string(expected));
}

// Violation of lo <= v <= hi; NaN is infinitely violated.
double violation(double v, double lo, double hi) {
  if (std::isnan(v)) return kInf;
  return std::max({0.0, lo - v, v - hi});
}

}  // namespace

Problem::Problem(const Problem& other) : data_(other.data_) {
  std::lock_guard lock(other.layout_mutex_);
  layout_ = other.layout_;  // immutable and derived from identical data
}

Problem::Problem(Problem&& other) noexcept : data_(std::move(other.data_)) {
  std::lock_guard lock(other.layout_mutex_);
  layout_ = std::move(other.layout_);
}

Problem& Problem::operator=(const Problem& other) {
  if (this != &other) {
    std::scoped_lock lock(layout_mutex_, other.layout_mutex_);
    data_ = other.data_;
    layout_ = other.layout_;
  }
  return *this;
}

Problem& Problem::operator=(Problem&& other) noexcept {
  if (this != &other) {
    std::scoped_lock lock(layout_mutex_, other.layout_mutex_);
    data_ = std::move(other.data_);
    layout_ = std::move(other.layout_);
  }
  return *this;
}

void Problem::add_variables(VariableBlock block) {
  std::lock_guard lock(layout_mutex_);
  data_.variables.push_back(std::move(block));
  layout_.reset();
}

void Problem::add_constraint(std::shared_ptr<const ConstraintBlock> block) {
  std::lock_guard lock(layout_mutex_);
  data_.constraints.push_back(std::move(block));
  layout_.reset();
}

void Problem::add_cost(std::shared_ptr<const CostTerm> term) {
  std::lock_guard lock(layout_mutex_);
  data_.costs.push_back(std::move(term));
  layout_.reset();
}

void Problem::set_variable_bounds(std::string_view block, Eigen::VectorXd lower,
                                  Eigen::VectorXd upper) {
  std::lock_guard lock(layout_mutex_);
  for (VariableBlock& v : data_.variables) {
    if (v.name == block) {
      v.lower = std::move(lower);
      v.upper = std::move(upper);
      layout_.reset();
      return;
    }
  }
  fail("set_variable_bounds: unknown variable block '" + std::string(block) + "'");
}

void Problem::set_initial(std::string_view block, Eigen::VectorXd initial) {
  std::lock_guard lock(layout_mutex_);
  for (VariableBlock& v : data_.variables) {
    if (v.name == block) {
      v.initial = std::move(initial);
      layout_.reset();
      return;
    }
  }
  fail("set_initial: unknown variable block '" + std::string(block) + "'");
}

std::shared_ptr<const Problem::Layout> Problem::layout() const {
  std::lock_guard lock(layout_mutex_);
  if (!layout_) layout_ = build_layout(data_.variables, data_.constraints, data_.costs);
  return layout_;
}

void Problem::validate() const { (void)layout(); }

int Problem::num_variables() const { return layout()->n; }
int Problem::num_constraints() const { return layout()->m; }
Eigen::VectorXd Problem::variable_lower() const { return layout()->xl; }
Eigen::VectorXd Problem::variable_upper() const { return layout()->xu; }
Eigen::VectorXd Problem::constraint_lower() const { return layout()->gl; }
Eigen::VectorXd Problem::constraint_upper() const { return layout()->gu; }
Eigen::VectorXd Problem::initial_point() const { return layout()->x0; }
std::vector<Nonzero> Problem::jacobian_structure() const { return layout()->structure; }

double Problem::cost(Eigen::Ref<const Eigen::VectorXd> x) const {
  const auto L = layout();
  check_size("x", x.size(), L->n);
  double f = 0.0;
  for (std::size_t t = 0; t < data_.costs.size(); ++t) {
    const auto views = views_of(*L, data_.variables, L->cost_blocks[t], x.data());
    f += data_.costs[t]->evaluate(views);
  }
  return f;
}

void Problem::cost_gradient(Eigen::Ref<const Eigen::VectorXd> x,
                            Eigen::Ref<Eigen::VectorXd> grad) const {
  const auto L = layout();
  check_size("x", x.size(), L->n);
  check_size("gradient", grad.size(), L->n);
  grad.setZero();
  Eigen::VectorXd part;
  for (std::size_t t = 0; t < data_.costs.size(); ++t) {
    const std::vector<int>& blocks = L->cost_blocks[t];
    const auto views = views_of(*L, data_.variables, blocks, x.data());
    for (std::size_t k = 0; k < blocks.size(); ++k) {
      part.resize(views[k].size());
      data_.costs[t]->gradient(views, static_cast<int>(k), part);
      grad.segment(L->var_offset[static_cast<std::size_t>(blocks[k])], part.size()) += part;
    }
  }
}

bool Problem::has_cost_hessian() const {
  const auto L = layout();
  if (L->m != 0 || data_.costs.empty()) return false;
  for (std::size_t t = 0; t < data_.costs.size(); ++t)
    if (L->cost_blocks[t].size() != 1 || !data_.costs[t]->has_hessian()) return false;
  return true;
}

void Problem::cost_hessian(Eigen::Ref<const Eigen::VectorXd> x, Eigen::Ref<Eigen::MatrixXd> h) const {
  MAST_ASSERT(has_cost_hessian(), "cost_hessian: a cost term offers no Hessian model, or there are constraints");
  const auto L = layout();
  check_size("x", x.size(), L->n);
  if (h.rows() != L->n || h.cols() != L->n) throw std::invalid_argument("cost_hessian: h must be n x n");
  h.setZero();
  Eigen::MatrixXd part;
  for (std::size_t t = 0; t < data_.costs.size(); ++t) {
    const std::vector<int>& blocks = L->cost_blocks[t];
    const auto views = views_of(*L, data_.variables, blocks, x.data());
    const auto size = views[0].size();
    part.resize(size, size);
    data_.costs[t]->hessian(views, part);
    const int at = L->var_offset[static_cast<std::size_t>(blocks[0])];
    h.block(at, at, size, size) += part;
  }
}

void Problem::constraints(Eigen::Ref<const Eigen::VectorXd> x,
                          Eigen::Ref<Eigen::VectorXd> g) const {
  const auto L = layout();
  check_size("x", x.size(), L->n);
  check_size("g", g.size(), L->m);
  for (std::size_t c = 0; c < data_.constraints.size(); ++c) {
    const auto views = views_of(*L, data_.variables, L->con_blocks[c], x.data());
    data_.constraints[c]->evaluate(views,
                                   g.segment(L->con_offset[c], data_.constraints[c]->rows()));
  }
}

void Problem::jacobian_values(Eigen::Ref<const Eigen::VectorXd> x,
                              Eigen::Ref<Eigen::VectorXd> values) const {
  const auto L = layout();
  check_size("x", x.size(), L->n);
  check_size("Jacobian values", values.size(), static_cast<int>(L->structure.size()));
  for (std::size_t c = 0; c < data_.constraints.size(); ++c) {
    const auto views = views_of(*L, data_.variables, L->con_blocks[c], x.data());
    for (std::size_t k = 0; k < L->con_blocks[c].size(); ++k)
      data_.constraints[c]->jacobian(views, static_cast<int>(k),
                                     values.segment(L->con_value_offset[c][k], L->con_nnz[c][k]));
  }
}

Violation Problem::max_violation(Eigen::Ref<const Eigen::VectorXd> x) const {
  const auto L = layout();
  check_size("x", x.size(), L->n);
  Violation worst;
  for (int i = 0; i < L->n; ++i) {
    const double v = violation(x[i], L->xl[i], L->xu[i]);
    if (v > worst.value) worst = {v, describe_variable(i)};
  }
  if (L->m > 0) {
    Eigen::VectorXd g(L->m);
    constraints(x, g);
    for (int r = 0; r < L->m; ++r) {
      const double v = violation(g[r], L->gl[r], L->gu[r]);
      if (v > worst.value) worst = {v, describe_constraint(r)};
    }
  }
  return worst;
}

int Problem::variable_offset(std::string_view block) const {
  const auto L = layout();
  const auto it = L->var_index.find(std::string(block));
  if (it == L->var_index.end()) fail("unknown variable block '" + std::string(block) + "'");
  return L->var_offset[static_cast<std::size_t>(it->second)];
}

int Problem::constraint_offset(std::string_view block) const {
  const auto L = layout();
  const auto it = L->con_index.find(std::string(block));
  if (it == L->con_index.end()) fail("unknown constraint block '" + std::string(block) + "'");
  return L->con_offset[static_cast<std::size_t>(it->second)];
}

Eigen::VectorXd Problem::block_value(std::string_view block,
                                     Eigen::Ref<const Eigen::VectorXd> x) const {
  const int offset = variable_offset(block);
  check_size("x", x.size(), num_variables());
  const auto L = layout();
  const auto size =
      data_.variables[static_cast<std::size_t>(L->var_index.at(std::string(block)))].initial.size();
  return x.segment(offset, size);
}

std::string Problem::describe_variable(int index) const {
  const auto L = layout();
  if (index < 0 || index >= L->n)
    throw std::out_of_range("variable index " + std::to_string(index) + " is outside [0, " +
                            std::to_string(L->n) + ")");
  // Offsets never decrease; the owner is the last block starting at or before index (an empty
  // block shares its offset with the next one, so it is never the last such block).
  const auto it = std::upper_bound(L->var_offset.begin(), L->var_offset.end(), index);
  const auto b = static_cast<std::size_t>(it - L->var_offset.begin() - 1);
  return data_.variables[b].name + "[" + std::to_string(index - L->var_offset[b]) + "]";
}

std::string Problem::describe_constraint(int row) const {
  const auto L = layout();
  if (row < 0 || row >= L->m)
    throw std::out_of_range("constraint row " + std::to_string(row) + " is outside [0, " +
                            std::to_string(L->m) + ")");
  for (std::size_t c = 0; c < data_.constraints.size(); ++c) {
    const int begin = L->con_offset[c];
    if (row >= begin && row < begin + data_.constraints[c]->rows())
      return data_.constraints[c]->name() + "[" + std::to_string(row - begin) + "]";
  }
  MAST_UNREACHABLE("constraint row " + std::to_string(row) + " has no block");
}

}  // namespace mast::solvers
