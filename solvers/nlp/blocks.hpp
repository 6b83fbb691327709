#pragma once
// The pieces an NLP is composed of: variable blocks, constraint blocks and cost terms.
// Each constraint or cost sees only the variable blocks it names ("touched" blocks) and fills
// only its own Jacobian/gradient block, so problems can be assembled from independent parts.
#include <Eigen/Core>
#include <limits>
#include <span>
#include <string>
#include <vector>

namespace mast::solvers {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

/// Read-only view of one variable block's current values.
using BlockView = Eigen::Map<const Eigen::VectorXd>;
/// The touched blocks' current values, in the order of the block's `touched()` list.
using Blocks = std::span<const BlockView>;

/// A structural nonzero (row, col) of a Jacobian block; col indexes the variable block.
struct Nonzero {
  int row = 0;
  int col = 0;
  friend bool operator==(const Nonzero&, const Nonzero&) = default;
};

/// Named variables with bounds (+-kInf allowed) and an initial point, all of one size.
struct VariableBlock {
  std::string name;
  Eigen::VectorXd lower;
  Eigen::VectorXd upper;
  Eigen::VectorXd initial;
};

/// A block with the same scalar bounds on every entry.
VariableBlock variables(std::string name, Eigen::VectorXd initial, double lower = -kInf,
                        double upper = kInf);

/// Rows lower <= g(x) <= upper; a row with lower == upper is an equality.
class ConstraintBlock {
 public:
  virtual ~ConstraintBlock() = default;

  const std::string& name() const { return name_; }
  int rows() const { return static_cast<int>(lower_.size()); }
  const Eigen::VectorXd& lower() const { return lower_; }
  const Eigen::VectorXd& upper() const { return upper_; }
  const std::vector<std::string>& touched() const { return touched_; }

  /// Size the k-th touched block must have, or -1 if the block does not declare it.
  virtual int expected_size(int /*k*/) const { return -1; }

  /// g = g(x), g has rows() entries.
  virtual void evaluate(Blocks x, Eigen::Ref<Eigen::VectorXd> g) const = 0;
  /// Structural nonzeros of dg/dx_k, declared from the formula, never read off values.
  virtual std::vector<Nonzero> sparsity(int k) const = 0;
  /// Values of dg/dx_k in the order of sparsity(k).
  virtual void jacobian(Blocks x, int k, Eigen::Ref<Eigen::VectorXd> values) const = 0;

 protected:
  ConstraintBlock(std::string name, std::vector<std::string> touched, Eigen::VectorXd lower,
                  Eigen::VectorXd upper);

 private:
  std::string name_;
  std::vector<std::string> touched_;
  Eigen::VectorXd lower_;
  Eigen::VectorXd upper_;
};

/// A scalar term of the objective; the problem minimises the sum of its terms.
class CostTerm {
 public:
  virtual ~CostTerm() = default;

  const std::string& name() const { return name_; }
  const std::vector<std::string>& touched() const { return touched_; }
  virtual int expected_size(int /*k*/) const { return -1; }

  virtual double evaluate(Blocks x) const = 0;
  /// grad = d(term)/dx_k, dense, sized like the k-th touched block (overwritten).
  virtual void gradient(Blocks x, int k, Eigen::Ref<Eigen::VectorXd> grad) const = 0;
  /// Terms that touch one block may offer a second-order model: the Hessian or a positive
  /// semidefinite stand-in for it (Gauss-Newton J^T J for a sum of squares). Ipopt then uses it
  /// instead of its limited-memory approximation when every cost term offers one and the
  /// problem has no constraint rows.
  virtual bool has_hessian() const { return false; }
  /// h = the term's Hessian model in the single touched block (overwritten, symmetric).
  virtual void hessian(Blocks /*x*/, Eigen::Ref<Eigen::MatrixXd> h) const { h.setZero(); }

 protected:
  CostTerm(std::string name, std::vector<std::string> touched);

 private:
  std::string name_;
  std::vector<std::string> touched_;
};

/// Every (row, col) of a rows x cols block: a structural statement that all entries may be nonzero.
std::vector<Nonzero> dense_pattern(int rows, int cols);

}  // namespace mast::solvers
