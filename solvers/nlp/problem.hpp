#pragma once
// An NLP assembled from named blocks, flattened for the back-ends:
//   minimise sum of cost terms  s.t.  x_l <= x <= x_u,  g_l <= g(x) <= g_u.
// Variables are laid out in the order their blocks were added, constraint rows likewise.
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "mast/solvers/nlp/blocks.hpp"

namespace mast::solvers {

/// The largest bound violation at a point and where it occurs ("block[i]"; empty if none).
struct Violation {
  double value = 0.0;
  std::string where;
};

class Problem {
 public:
  Problem() = default;
  Problem(const Problem& other);
  Problem(Problem&& other) noexcept;
  Problem& operator=(const Problem& other);
  Problem& operator=(Problem&& other) noexcept;
  ~Problem() = default;

  // Assembly. Nothing is checked here; validate() (or the first flattened query) checks all.
  void add_variables(VariableBlock block);
  void add_constraint(std::shared_ptr<const ConstraintBlock> block);
  void add_cost(std::shared_ptr<const CostTerm> term);
  /// Replace a variable block's bounds (e.g. a finite search box for a global method).
  void set_variable_bounds(std::string_view block, Eigen::VectorXd lower, Eigen::VectorXd upper);
  void set_initial(std::string_view block, Eigen::VectorXd initial);

  const std::vector<VariableBlock>& variable_blocks() const { return data_.variables; }
  const std::vector<std::shared_ptr<const ConstraintBlock>>& constraint_blocks() const {
    return data_.constraints;
  }
  const std::vector<std::shared_ptr<const CostTerm>>& cost_terms() const { return data_.costs; }

  /// Throws std::invalid_argument naming the offending block (and index) for: empty problem,
  /// unknown or duplicate names, size mismatches, lower > upper or NaN bounds, initial point
  /// outside its bounds, sparsity entries out of range or duplicated.
  void validate() const;

  // Flattened problem. Each query validates first (once, then cached) and throws like validate().
  int num_variables() const;
  int num_constraints() const;
  Eigen::VectorXd variable_lower() const;
  Eigen::VectorXd variable_upper() const;
  Eigen::VectorXd constraint_lower() const;
  Eigen::VectorXd constraint_upper() const;
  Eigen::VectorXd initial_point() const;

  double cost(Eigen::Ref<const Eigen::VectorXd> x) const;
  void cost_gradient(Eigen::Ref<const Eigen::VectorXd> x, Eigen::Ref<Eigen::VectorXd> grad) const;
  /// True when there are no constraint rows and every cost term offers a Hessian model for
  /// the single block it touches (CostTerm::has_hessian).
  bool has_cost_hessian() const;
  /// The sum of the cost terms' Hessian models, dense n x n (requires has_cost_hessian()).
  void cost_hessian(Eigen::Ref<const Eigen::VectorXd> x, Eigen::Ref<Eigen::MatrixXd> h) const;
  void constraints(Eigen::Ref<const Eigen::VectorXd> x, Eigen::Ref<Eigen::VectorXd> g) const;
  /// Global (row, col) of every Jacobian nonzero, block by block in declared sparsity order.
  std::vector<Nonzero> jacobian_structure() const;
  void jacobian_values(Eigen::Ref<const Eigen::VectorXd> x,
                       Eigen::Ref<Eigen::VectorXd> values) const;

  /// Largest violation of variable and constraint bounds at x (NaN counts as infinite).
  Violation max_violation(Eigen::Ref<const Eigen::VectorXd> x) const;

  // Naming and lookup.
  int variable_offset(std::string_view block) const;
  int constraint_offset(std::string_view block) const;
  /// The named variable block's entries of a flat vector x (e.g. a solution).
  Eigen::VectorXd block_value(std::string_view block, Eigen::Ref<const Eigen::VectorXd> x) const;
  /// "block[i]" for a flat variable index / constraint row.
  std::string describe_variable(int index) const;
  std::string describe_constraint(int row) const;

  struct Layout;  // resolved indices and offsets; defined in problem.cpp

 private:
  std::shared_ptr<const Layout> layout() const;

  struct Data {
    std::vector<VariableBlock> variables;
    std::vector<std::shared_ptr<const ConstraintBlock>> constraints;
    std::vector<std::shared_ptr<const CostTerm>> costs;
  };
  Data data_;
  // Flattened layout built from data_ on first use; reset by every change to data_.
  mutable std::mutex layout_mutex_;
  mutable std::shared_ptr<const Layout> layout_;
};

}  // namespace mast::solvers
