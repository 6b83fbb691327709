#include "mast/solvers/least_squares/least_squares_problem.hpp"

#include <cmath>
#include <mutex>
#include <stdexcept>

#include "mast/common/text.hpp"

namespace mast::solvers {
namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("least-squares problem: " + what);
}

Eigen::VectorXd or_constant(const Eigen::VectorXd& v, Eigen::Index n, double value) {
  return v.size() == 0 ? Eigen::VectorXd::Constant(n, value) : v;
}

}  // namespace

void RobustLoss::evaluate(double s, double rho[3]) const {
  const double a2 = scale * scale;
  switch (kind) {
    case Kind::squared:
      rho[0] = s, rho[1] = 1, rho[2] = 0;
      return;
    case Kind::huber:
      if (s <= a2) {
        rho[0] = s, rho[1] = 1, rho[2] = 0;
      } else {
        const double r = std::sqrt(s);
        rho[0] = 2 * scale * r - a2, rho[1] = scale / r, rho[2] = -rho[1] / (2 * s);
      }
      return;
    case Kind::cauchy: {
      const double q = 1 + s / a2;
      rho[0] = a2 * std::log(q), rho[1] = 1 / q, rho[2] = -1 / (a2 * q * q);
      return;
    }
  }
}

RobustLoss::Kind robust_loss_kind(std::string_view name) {
  if (name == "squared") return RobustLoss::Kind::squared;
  if (name == "huber") return RobustLoss::Kind::huber;
  if (name == "cauchy") return RobustLoss::Kind::cauchy;
  throw std::invalid_argument("unknown robust loss '" + std::string(name) +
                              "' (known: squared, huber, cauchy)");
}

const char* to_string(RobustLoss::Kind kind) {
  switch (kind) {
    case RobustLoss::Kind::squared: return "squared";
    case RobustLoss::Kind::huber: return "huber";
    case RobustLoss::Kind::cauchy: return "cauchy";
  }
  return "?";
}

void LeastSquaresProblem::add_parameters(ParameterBlock block) { parameters_.push_back(std::move(block)); }

void LeastSquaresProblem::add_residuals(std::shared_ptr<const ResidualBlock> block, RobustLoss loss) {
  require(block != nullptr, "null residual block");
  residuals_.push_back({std::move(block), loss});
}

void LeastSquaresProblem::set_initial(std::string_view name, Eigen::VectorXd initial) {
  parameters_[block_index(name)].initial = std::move(initial);
}

std::size_t LeastSquaresProblem::block_index(std::string_view name) const {
  for (std::size_t i = 0; i < parameters_.size(); ++i)
    if (parameters_[i].name == name) return i;
  throw std::invalid_argument("least-squares problem: no parameter block '" + std::string(name) + "'");
}

void LeastSquaresProblem::set_bounds(std::string_view name, Eigen::VectorXd lower, Eigen::VectorXd upper) {
  ParameterBlock& b = parameters_[block_index(name)];
  b.lower = std::move(lower), b.upper = std::move(upper);
}

void LeastSquaresProblem::set_residual_offset(Eigen::VectorXd offset) { offset_ = std::move(offset); }

void LeastSquaresProblem::validate() const {
  require(!parameters_.empty(), "no parameter block");
  require(!residuals_.empty(), "no residual block");
  for (std::size_t i = 0; i < parameters_.size(); ++i) {
    const ParameterBlock& b = parameters_[i];
    const std::string where = "parameter block '" + b.name + "'";
    require(!b.name.empty(), "parameter block " + std::to_string(i) + " has no name");
    for (std::size_t k = 0; k < i; ++k) require(parameters_[k].name != b.name, "duplicate " + where);
    const Eigen::Index n = b.initial.size();
    require(n > 0, where + " is empty");
    require(b.lower.size() == 0 || b.lower.size() == n,
            where + ": " + std::to_string(b.lower.size()) + " lower bounds for " + std::to_string(n) + " entries");
    require(b.upper.size() == 0 || b.upper.size() == n,
            where + ": " + std::to_string(b.upper.size()) + " upper bounds for " + std::to_string(n) + " entries");
    require(b.scale.size() == 0 || b.scale.size() == n,
            where + ": " + std::to_string(b.scale.size()) + " scales for " + std::to_string(n) + " entries");
    require(b.names.empty() || b.names.size() == static_cast<std::size_t>(n),
            where + ": " + std::to_string(b.names.size()) + " names for " + std::to_string(n) + " entries");
    const Eigen::VectorXd lo = or_constant(b.lower, n, -kInf), hi = or_constant(b.upper, n, kInf);
    for (Eigen::Index j = 0; j < n; ++j) {
      const std::string entry = where + "[" + std::to_string(j) + "]";
      require(!std::isnan(lo(j)) && !std::isnan(hi(j)), entry + ": NaN bound");
      require(lo(j) <= hi(j), entry + ": lower bound " + common::shortest(lo(j)) + " > upper bound " +
                                  common::shortest(hi(j)));
      require(std::isfinite(b.initial(j)), entry + ": initial value " + common::shortest(b.initial(j)));
      require(b.initial(j) >= lo(j) && b.initial(j) <= hi(j),
              entry + ": initial value " + common::shortest(b.initial(j)) + " outside [" +
                  common::shortest(lo(j)) + ", " + common::shortest(hi(j)) + "]");
      if (b.scale.size() != 0)
        require(b.scale(j) > 0 && std::isfinite(b.scale(j)), entry + ": scale " + common::shortest(b.scale(j)) +
                                                                  " must be finite and > 0");
    }
  }
  int rows = 0;
  for (std::size_t i = 0; i < residuals_.size(); ++i) {
    const ResidualBlock& r = *residuals_[i].block;
    const std::string where = "residual block '" + r.name() + "'";
    for (std::size_t k = 0; k < i; ++k) require(residuals_[k].block->name() != r.name(), "duplicate " + where);
    require(r.rows() > 0, where + " has no rows");
    require(!r.touched().empty(), where + " touches no parameter block");
    for (const std::string& t : r.touched()) {
      bool found = false;
      for (const ParameterBlock& b : parameters_) found = found || b.name == t;
      require(found, where + " touches unknown parameter block '" + t + "'");
    }
    require(residuals_[i].loss.scale > 0 && std::isfinite(residuals_[i].loss.scale),
            where + ": robust loss scale " + common::shortest(residuals_[i].loss.scale) + " must be finite and > 0");
    rows += r.rows();
  }
  require(offset_.size() == 0 || offset_.size() == rows,
          "residual offset has " + std::to_string(offset_.size()) + " entries for " + std::to_string(rows) +
              " residuals");
}

int LeastSquaresProblem::num_parameters() const {
  int n = 0;
  for (const ParameterBlock& b : parameters_) n += static_cast<int>(b.initial.size());
  return n;
}

int LeastSquaresProblem::num_residuals() const {
  int m = 0;
  for (const Residuals& r : residuals_) m += r.block->rows();
  return m;
}

Eigen::VectorXd LeastSquaresProblem::initial_point() const {
  Eigen::VectorXd x(num_parameters());
  Eigen::Index o = 0;
  for (const ParameterBlock& b : parameters_) x.segment(o, b.initial.size()) = b.initial, o += b.initial.size();
  return x;
}

Eigen::VectorXd LeastSquaresProblem::flat_bounds(bool upper) const {
  Eigen::VectorXd x(num_parameters());
  Eigen::Index o = 0;
  for (const ParameterBlock& b : parameters_) {
    const Eigen::Index n = b.initial.size();
    x.segment(o, n) = upper ? or_constant(b.upper, n, kInf) : or_constant(b.lower, n, -kInf);
    o += n;
  }
  return x;
}

Eigen::VectorXd LeastSquaresProblem::lower() const { return flat_bounds(false); }
Eigen::VectorXd LeastSquaresProblem::upper() const { return flat_bounds(true); }

std::vector<bool> LeastSquaresProblem::fixed() const {
  const Eigen::VectorXd lo = lower(), hi = upper();
  std::vector<bool> out(static_cast<std::size_t>(lo.size()));
  for (Eigen::Index j = 0; j < lo.size(); ++j) out[static_cast<std::size_t>(j)] = lo(j) == hi(j);
  return out;
}

int LeastSquaresProblem::parameter_offset(std::string_view name) const {
  int o = 0;
  for (const ParameterBlock& b : parameters_) {
    if (b.name == name) return o;
    o += static_cast<int>(b.initial.size());
  }
  throw std::invalid_argument("least-squares problem: no parameter block '" + std::string(name) + "'");
}

int LeastSquaresProblem::residual_offset_of(std::string_view name) const {
  int o = 0;
  for (const Residuals& r : residuals_) {
    if (r.block->name() == name) return o;
    o += r.block->rows();
  }
  throw std::invalid_argument("least-squares problem: no residual block '" + std::string(name) + "'");
}

std::string LeastSquaresProblem::parameter_name(int index) const {
  int o = 0;
  for (const ParameterBlock& b : parameters_) {
    const int n = static_cast<int>(b.initial.size());
    if (index < o + n)
      return b.names.empty() ? b.name + "[" + std::to_string(index - o) + "]"
                             : b.names[static_cast<std::size_t>(index - o)];
    o += n;
  }
  throw std::invalid_argument("least-squares problem: no parameter " + std::to_string(index));
}

void LeastSquaresProblem::evaluate(const Eigen::VectorXd& x, Eigen::VectorXd& r, Eigen::MatrixXd* J) const {
  if (x.size() != num_parameters())
    throw std::invalid_argument("least-squares problem: point of " + std::to_string(x.size()) + " entries for " +
                                std::to_string(num_parameters()) + " parameters");
  r.resize(num_residuals());
  if (J != nullptr) J->setZero(r.size(), x.size());
  Eigen::Index row = 0;
  std::vector<BlockView> views;
  std::vector<int> offsets;
  std::vector<Eigen::MatrixXd> jac;
  for (const Residuals& res : residuals_) {
    const ResidualBlock& b = *res.block;
    views.clear(), offsets.clear(), jac.clear();
    for (const std::string& t : b.touched()) {
      const int o = parameter_offset(t);
      const Eigen::Index n = parameters_[block_index(t)].initial.size();
      views.emplace_back(x.data() + o, n);
      offsets.push_back(o);
      if (J != nullptr) jac.push_back(Eigen::MatrixXd::Zero(b.rows(), n));
    }
    b.evaluate(Blocks(views), r.segment(row, b.rows()), J != nullptr ? &jac : nullptr);
    if (J != nullptr)
      for (std::size_t k = 0; k < jac.size(); ++k)
        J->block(row, offsets[k], b.rows(), jac[k].cols()) += jac[k];
    row += b.rows();
  }
  if (offset_.size() != 0) r += offset_;
}

double LeastSquaresProblem::cost_of_residuals(const Eigen::VectorXd& r) const {
  double sum = 0;
  Eigen::Index row = 0;
  double rho[3] = {0, 0, 0};
  for (const Residuals& res : residuals_) {
    for (int i = 0; i < res.block->rows(); ++i, ++row) {
      res.loss.evaluate(r(row) * r(row), rho);
      sum += rho[0];
    }
  }
  return 0.5 * sum;
}

Eigen::VectorXd LeastSquaresProblem::loss_weights(const Eigen::VectorXd& r) const {
  Eigen::VectorXd w(r.size());
  Eigen::Index row = 0;
  double rho[3] = {0, 0, 0};
  for (const Residuals& res : residuals_)
    for (int i = 0; i < res.block->rows(); ++i, ++row) {
      res.loss.evaluate(r(row) * r(row), rho);
      w(row) = rho[1];
    }
  return w;
}

double LeastSquaresProblem::cost(const Eigen::VectorXd& x) const {
  Eigen::VectorXd r;
  evaluate(x, r);
  return cost_of_residuals(r);
}

Eigen::VectorXd LeastSquaresProblem::scale() const {
  validate();
  const Eigen::Index n = num_parameters();
  Eigen::VectorXd s = Eigen::VectorXd::Ones(n);
  bool need_jacobian = false;
  for (const ParameterBlock& b : parameters_) need_jacobian = need_jacobian || b.scale.size() == 0;
  Eigen::MatrixXd J;
  if (need_jacobian) {
    Eigen::VectorXd r;
    evaluate(initial_point(), r, &J);
  }
  Eigen::Index o = 0;
  for (const ParameterBlock& b : parameters_) {
    for (Eigen::Index j = 0; j < b.initial.size(); ++j) {
      if (b.scale.size() != 0) {
        s(o + j) = b.scale(j);
      } else {
        const double norm = J.col(o + j).norm();
        if (norm > 0 && std::isfinite(norm)) s(o + j) = 1 / norm;
      }
    }
    o += b.initial.size();
  }
  return s;
}

namespace {

// (1/2) sum rho(r^2) over the scaled variables z (x = scale .* z), for the NLP back-ends. The
// residuals and Jacobian of the last point are cached (Ipopt asks for the cost, the gradient and
// the Hessian at the same point).
class HalfSumOfSquares final : public CostTerm {
 public:
  HalfSumOfSquares(const LeastSquaresProblem& p, Eigen::VectorXd scale)
      : CostTerm("half_sum_of_squares", {"scaled_parameters"}), p_(p), scale_(std::move(scale)) {}

  int expected_size(int) const override { return static_cast<int>(scale_.size()); }

  double evaluate(Blocks x) const override {
    Eigen::VectorXd r;
    p_.evaluate(scale_.cwiseProduct(x[0]), r);
    return p_.cost_of_residuals(r);
  }

  void gradient(Blocks x, int, Eigen::Ref<Eigen::VectorXd> grad) const override {
    std::lock_guard<std::mutex> lock(mutex_);
    update(x);
    grad = J_.transpose() * weights_.cwiseProduct(r_);
  }

  bool has_hessian() const override { return true; }
  void hessian(Blocks x, Eigen::Ref<Eigen::MatrixXd> h) const override {
    std::lock_guard<std::mutex> lock(mutex_);
    update(x);
    h = J_.transpose() * weights_.asDiagonal() * J_;
  }

 private:
  // J_ is the Jacobian in z; weights_ are rho'(r^2) (1 without a robust loss).
  void update(Blocks x) const {
    if (has_cache_ && z_ == x[0]) return;
    p_.evaluate(scale_.cwiseProduct(x[0]), r_, &J_);
    J_ = J_ * scale_.asDiagonal();
    weights_ = p_.loss_weights(r_);
    z_ = x[0];
    has_cache_ = true;
  }

  const LeastSquaresProblem& p_;
  Eigen::VectorXd scale_;
  mutable std::mutex mutex_;
  mutable bool has_cache_ = false;
  mutable Eigen::VectorXd z_, r_, weights_;
  mutable Eigen::MatrixXd J_;
};

}  // namespace

Problem LeastSquaresProblem::to_nlp(const Eigen::VectorXd& scale) const {
  validate();
  if (scale.size() != num_parameters())
    throw std::invalid_argument("least-squares problem: " + std::to_string(scale.size()) + " scales for " +
                                std::to_string(num_parameters()) + " parameters");
  const Eigen::VectorXd inv = scale.cwiseInverse();
  Problem nlp;
  nlp.add_variables({"scaled_parameters", lower().cwiseProduct(inv), upper().cwiseProduct(inv),
                     initial_point().cwiseProduct(inv)});
  nlp.add_cost(std::make_shared<HalfSumOfSquares>(*this, scale));
  return nlp;
}

}  // namespace mast::solvers
