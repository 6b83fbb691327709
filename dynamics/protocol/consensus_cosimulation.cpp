#include "mast/dynamics/protocol/consensus_cosimulation.hpp"

#include <algorithm>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "mast/dynamics/integrators/rk4.hpp"

namespace mast::dynamics::protocol {
namespace {

void require(bool ok, const std::string& field, double value, const std::string& limit) {
  if (ok) return;
  std::ostringstream msg;
  msg << "consensus co-simulation: " << field << " = " << value << " must be " << limit;
  throw std::invalid_argument(msg.str());
}

void validate(const PacketNetwork& net, const Eigen::MatrixX2d& p0, const Eigen::MatrixX2d& v0,
              const CosimOptions& o) {
  const auto rows = static_cast<double>(p0.rows());
  require(p0.rows() >= 1, "p0 rows", rows, ">= 1");
  require(p0.rows() == net.agents(), "p0 rows", rows,
          "the network's agent count " + std::to_string(net.agents()));
  require(v0.rows() == p0.rows(), "v0 rows", static_cast<double>(v0.rows()),
          "the p0 rows " + std::to_string(p0.rows()));
  require(p0.allFinite(), "p0", NAN, "finite");
  require(v0.allFinite(), "v0", NAN, "finite");
  require(o.damping > 0 && std::isfinite(o.damping), "damping", o.damping, "> 0 and finite (1/s)");
  require(o.duration > 0 && std::isfinite(o.duration), "duration", o.duration, "> 0 and finite (s)");
  require(o.step > 0, "step", o.step, "> 0 (s)");
  require(o.window > 0, "window", o.window, "> 0 (s)");
  require(o.record_every > 0, "record_every", o.record_every, "> 0 (s)");
  require(o.neighbour_timeout > 0, "neighbour_timeout", o.neighbour_timeout, "> 0 (s)");
  require(o.max_speed >= 0 && std::isfinite(o.max_speed), "max_speed", o.max_speed, ">= 0 and finite (m/s)");
  require(o.consensus_radius >= 0, "consensus_radius", o.consensus_radius, ">= 0 (m)");
}

class Cosim {
 public:
  Cosim(PacketNetwork& net, const Eigen::MatrixX2d& p0, const Eigen::MatrixX2d& v0, const CosimOptions& o)
      : net_(net), o_(o), n_(static_cast<int>(p0.rows())), p_(p0), v_(v0), own_(p0),
        last_rx_(Eigen::MatrixXd::Constant(n_, n_, NAN)),
        held_(static_cast<std::size_t>(n_ * n_), Eigen::Vector2d::Zero()),
        tol_(1e-9 * std::min({o.window, o.step, o.record_every})) {}

  CosimResult run() {
    observe();
    const long windows = std::max(1L, static_cast<long>(std::ceil(o_.duration / o_.window - 1e-9)));
    for (long w = 0; w < windows; ++w) {
      const double end = w + 1 == windows ? o_.duration : static_cast<double>(w + 1) * o_.window;
      for (const Delivery& d : net_.advance(end, p_)) {
        check(d, end);
        integrate_to(std::clamp(d.received, t_, end));
        apply(d);
      }
      integrate_to(end);
    }
    flush_records();
    out_.time_to_consensus = since_;
    out_.final_positions = p_;
    out_.final_velocities = v_;
    out_.consensus_point = p_.colwise().mean().transpose();
    out_.log = net_.log();
    return std::move(out_);
  }

 private:
  void check(const Delivery& d, double end) const {
    const bool agents = d.receiver >= 0 && d.sender >= 0 && d.receiver < n_ && d.sender < n_ && d.receiver != d.sender;
    if (!agents || d.received < t_ - tol_ || d.received > end + tol_ || !d.position.allFinite())
      throw std::runtime_error("consensus co-simulation: " + net_.name() + " delivered " +
                               std::to_string(d.sender) + " -> " + std::to_string(d.receiver) + " at " +
                               std::to_string(d.received) + " s, outside the agents, the window (" +
                               std::to_string(t_) + ", " + std::to_string(end) + ") or out of order");
  }

  // A NaN reception time (never heard) compares false: not a neighbour.
  bool fresh(int i, int j) const { return last_rx_(i, j) + o_.neighbour_timeout > t_; }

  double next_expiry() const {
    double next = INFINITY;
    for (int i = 0; i < n_; ++i)
      for (int j = 0; j < n_; ++j)
        if (fresh(i, j)) next = std::min(next, last_rx_(i, j) + o_.neighbour_timeout);
    return next;
  }

  void apply(const Delivery& d) {
    held_[static_cast<std::size_t>(d.receiver * n_ + d.sender)] = d.position;
    last_rx_(d.receiver, d.sender) = t_;
    own_.row(d.receiver) = p_.row(d.receiver);  // the zero-order hold recomputes u_i now
  }

  // Breaks the interval at every step, record time and neighbour expiry, so that the
  // neighbour sets are constant over each sub-step.
  void integrate_to(double target) {
    while (t_ < target) {
      flush_records();
      const double next = std::min({target, t_ + o_.step, record_time(), next_expiry()});
      step_to(next);
      observe();
    }
  }

  void step_to(double t1) {
    const double h = t1 - t_, g = o_.damping;
    for (int i = 0; i < n_; ++i) {
      Eigen::Vector2d sum = Eigen::Vector2d::Zero();
      int d = 0;
      for (int j = 0; j < n_; ++j)
        if (j != i && fresh(i, j)) sum += held_[static_cast<std::size_t>(i * n_ + j)], ++d;
      const double c = o_.form == InteractionForm::centroid ? 1.0 / (d + 1) : 1.0;
      Eigen::Vector2d p = p_.row(i).transpose(), v = v_.row(i).transpose();
      if (o_.hold_own_position) {
        // u constant: the exact solution, the same as Phi of sampled_consensus.hpp.
        const Eigen::Vector2d u = c * (sum - d * own_.row(i).transpose());
        const double e = std::exp(-g * h), k = -std::expm1(-g * h) / g;
        p += k * v + (h - k) / g * u;
        v = e * v + k * u;
      } else {
        // u = a - b p: linear in the agent's own state; RK4 on [p; v].
        const Eigen::Vector2d a = c * sum;
        const double b = c * d;
        const auto f = [&](double, const Eigen::Vector4d& x) {
          Eigen::Vector4d dx;
          dx << x.tail<2>(), a - b * x.head<2>() - g * x.tail<2>();
          return dx;
        };
        Eigen::Vector4d x;
        x << p, v;
        x = rk4_step(f, t_, x, h);
        p = x.head<2>();
        v = x.tail<2>();
      }
      if (o_.max_speed > 0 && v.norm() > o_.max_speed) v *= o_.max_speed / v.norm();
      p_.row(i) = p.transpose();
      v_.row(i) = v.transpose();
    }
    t_ = t1;
  }

  double record_time() const { return static_cast<double>(records_) * o_.record_every; }

  void flush_records() {
    while (record_time() <= t_ + tol_ && record_time() <= o_.duration + tol_) {
      out_.times.push_back(record_time());
      out_.positions.push_back(p_);
      out_.disagreement.push_back(max_pairwise_distance(p_));
      ++records_;
    }
  }

  // Tracks the start of the current run of steps within the consensus radius.
  void observe() {
    if (max_pairwise_distance(p_) > o_.consensus_radius) since_ = NAN;
    else if (std::isnan(since_)) since_ = t_;
  }

  PacketNetwork& net_;
  const CosimOptions& o_;
  int n_;
  Eigen::MatrixX2d p_, v_, own_;      // own_: i's position latched at its last reception
  Eigen::MatrixXd last_rx_;           // (i, j): s, when i last heard j; NaN before
  std::vector<Eigen::Vector2d> held_; // [i * n + j]: the position in that packet
  double tol_, t_ = 0, since_ = NAN;
  long records_ = 0;
  CosimResult out_;
};

}  // namespace

double max_pairwise_distance(const Eigen::MatrixX2d& positions) {
  double worst = 0;
  for (Eigen::Index i = 0; i < positions.rows(); ++i)
    for (Eigen::Index j = i + 1; j < positions.rows(); ++j)
      worst = std::max(worst, (positions.row(i) - positions.row(j)).norm());
  return worst;
}

CosimResult simulate_consensus_over(PacketNetwork& net, const Eigen::MatrixX2d& p0,
                                    const Eigen::MatrixX2d& v0, const CosimOptions& options) {
  validate(net, p0, v0, options);
  return Cosim(net, p0, v0, options).run();
}

}  // namespace mast::dynamics::protocol
