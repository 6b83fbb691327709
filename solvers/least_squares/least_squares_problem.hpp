#pragma once
// A nonlinear least-squares problem assembled from named blocks:
//   minimise (1/2) sum_b sum_i rho_b(r_{b,i}(x)^2)   s.t.  lower <= x <= upper,
// with parameter blocks (values, bounds, a typical scale) and residual blocks that each touch a
// list of parameter blocks and deliver their residuals with exact Jacobians. An entry whose
// lower and upper bounds are equal is held fixed (not estimated).
//
// Every back-end (solvers/least_squares/least_squares_solver.hpp) works in scaled variables
// z = x / scale, so that the methods see parameters of unit sensitivity; the scale of a block is
// given, or taken from the residual Jacobian's column norms at the initial point.
#include <Eigen/Core>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "mast/solvers/nlp/blocks.hpp"
#include "mast/solvers/nlp/problem.hpp"

namespace mast::solvers {

/// Named parameters with bounds (+-kInf allowed), an initial point and a scale.
struct ParameterBlock {
  std::string name;
  Eigen::VectorXd initial;
  Eigen::VectorXd lower, upper;  ///< empty: unbounded
  Eigen::VectorXd scale;         ///< > 0; empty: 1 / (Jacobian column norm) at the initial point
                                 ///< (1 for a column of zeros)
  std::vector<std::string> names;  ///< one per entry, for reports; empty: "block[i]"
};

/// Residuals r(x) of the touched parameter blocks with their exact Jacobians.
class ResidualBlock {
 public:
  virtual ~ResidualBlock() = default;
  const std::string& name() const { return name_; }
  int rows() const { return rows_; }
  const std::vector<std::string>& touched() const { return touched_; }
  /// r = r(x) (rows() entries). When `jacobians` is not null it holds one matrix per touched
  /// block, already sized rows() x block size, to be overwritten with dr/dx_k. Throwing is
  /// allowed: the solve then ends with Status::failed and the exception's text.
  virtual void evaluate(Blocks x, Eigen::Ref<Eigen::VectorXd> r,
                        std::vector<Eigen::MatrixXd>* jacobians) const = 0;

 protected:
  ResidualBlock(std::string name, std::vector<std::string> touched, int rows)
      : name_(std::move(name)), touched_(std::move(touched)), rows_(rows) {}

 private:
  std::string name_;
  std::vector<std::string> touched_;
  int rows_;
};

/// Robust loss rho(s) of a squared residual s = r^2 (Ceres's convention):
///   squared  rho = s
///   huber    rho = s for s <= a^2, 2 a sqrt(s) - a^2 beyond
///   cauchy   rho = a^2 log(1 + s / a^2)
/// with a > 0 the residual size (in residual units) where outliers start.
struct RobustLoss {
  enum class Kind { squared, huber, cauchy };
  Kind kind = Kind::squared;
  double scale = 1.0;
  /// rho(s), rho'(s) and rho''(s).
  void evaluate(double s, double rho[3]) const;
};
/// "squared", "huber" or "cauchy"; throws std::invalid_argument naming the known ones.
RobustLoss::Kind robust_loss_kind(std::string_view name);
const char* to_string(RobustLoss::Kind kind);

class LeastSquaresProblem {
 public:
  void add_parameters(ParameterBlock block);
  void add_residuals(std::shared_ptr<const ResidualBlock> block, RobustLoss loss = {});
  void set_initial(std::string_view block, Eigen::VectorXd initial);
  void set_bounds(std::string_view block, Eigen::VectorXd lower, Eigen::VectorXd upper);
  /// Adds `offset` to the residuals of every block (stacked, num_residuals() entries): the
  /// residuals of r(x) + offset are those of other observations of the same model (the
  /// parametric bootstrap). Empty: none.
  void set_residual_offset(Eigen::VectorXd offset);

  /// Throws std::invalid_argument naming the block (and entry) for: no parameter or residual
  /// block, duplicate or unknown names, size mismatches, NaN or crossed bounds, an initial point
  /// outside its bounds, a non-positive scale, a residual block of no rows or touching no block.
  void validate() const;

  int num_parameters() const;
  int num_residuals() const;
  const std::vector<ParameterBlock>& parameter_blocks() const { return parameters_; }
  struct Residuals {
    std::shared_ptr<const ResidualBlock> block;
    RobustLoss loss;
  };
  const std::vector<Residuals>& residual_blocks() const { return residuals_; }
  const Eigen::VectorXd& residual_offset() const { return offset_; }

  // Flattened, in the order the blocks were added.
  Eigen::VectorXd initial_point() const;
  Eigen::VectorXd lower() const;  ///< -inf where unbounded
  Eigen::VectorXd upper() const;
  /// Fixed entries (lower == upper).
  std::vector<bool> fixed() const;
  int parameter_offset(std::string_view block) const;
  int residual_offset_of(std::string_view block) const;
  /// "block[i]" or the entry's given name.
  std::string parameter_name(int index) const;
  /// The scale of every entry: given, or from the Jacobian's column norms at the initial point.
  Eigen::VectorXd scale() const;

  /// Stacked residuals (with the offset) and, when asked, the dense Jacobian (rows x
  /// num_parameters()). Throws what a residual block throws.
  void evaluate(const Eigen::VectorXd& x, Eigen::VectorXd& r, Eigen::MatrixXd* jacobian = nullptr) const;
  /// (1/2) sum rho(r^2) at x.
  double cost(const Eigen::VectorXd& x) const;
  /// (1/2) sum rho(r_i^2) of given residuals, with this problem's losses.
  double cost_of_residuals(const Eigen::VectorXd& r) const;
  /// rho'(r_i^2) of given residuals (1 without a robust loss): the weights of the Gauss-Newton
  /// model J^T diag(w) J and of the gradient J^T diag(w) r.
  Eigen::VectorXd loss_weights(const Eigen::VectorXd& r) const;

  /// The same problem seen by the NLP layer: one variable block "scaled_parameters" (x = scale
  /// .* z), one cost term "half_sum_of_squares" with the exact gradient and the Gauss-Newton
  /// Hessian model J^T diag(rho') J (so Ipopt runs Gauss-Newton steps). Used by the Ipopt and
  /// NLopt back-ends and by the derivative checker. The NLP refers to this problem, which must
  /// outlive it.
  Problem to_nlp(const Eigen::VectorXd& scale) const;

 private:
  std::size_t block_index(std::string_view name) const;  // throws for an unknown name
  Eigen::VectorXd flat_bounds(bool upper) const;
  std::vector<ParameterBlock> parameters_;
  std::vector<Residuals> residuals_;
  Eigen::VectorXd offset_;
};

}  // namespace mast::solvers
