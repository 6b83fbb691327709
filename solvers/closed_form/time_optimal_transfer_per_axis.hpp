#pragma once
// Per-axis minimum-time transfer of a planar double integrator whose axes are independent, each
// with its own acceleration bound (thesis 3.3.2: the small-angle quadrotor is two double
// integrators). Each axis runs its own bang-bang profile; the transfer ends when the slower axis
// arrives, so the total time is the maximum over the axes.
#include <Eigen/Core>

#include "mast/solvers/closed_form/time_optimal_transfer.hpp"

namespace mast::solvers {

struct PlanarTransferProfile {
  TransferProfile axis[2];  // x, y
  double duration = 0;      // s, max over the axes
  int slowest_axis = 0;     // 0 (x) or 1 (y)
};

/// p0, v0 -> pf, vf with acceleration bounds a (m/s^2, per axis).
[[nodiscard]] inline PlanarTransferProfile time_optimal_transfer_per_axis(
    const Eigen::Vector2d& p0, const Eigen::Vector2d& v0, const Eigen::Vector2d& pf,
    const Eigen::Vector2d& vf, const Eigen::Vector2d& a) noexcept {
  PlanarTransferProfile out;
  for (int i = 0; i < 2; ++i) out.axis[i] = time_optimal_transfer(p0[i], v0[i], pf[i], vf[i], a[i]);
  out.slowest_axis = out.axis[1].duration > out.axis[0].duration ? 1 : 0;
  out.duration = out.axis[out.slowest_axis].duration;
  return out;
}

/// Throws std::invalid_argument for a bad input of either axis (the message names the axis).
void validate_transfer_inputs_per_axis(const Eigen::Vector2d& p0, const Eigen::Vector2d& v0,
                                       const Eigen::Vector2d& pf, const Eigen::Vector2d& vf,
                                       const Eigen::Vector2d& a);

}  // namespace mast::solvers
