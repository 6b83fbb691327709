#include "mast/problems/time_optimal/collocation_layout.hpp"

#include <stdexcept>

namespace mast::problems {
namespace {

// Entry k * width + j of a block is column j of point k.
Eigen::MatrixXd by_point(const Eigen::VectorXd& block, int width, const std::string& name) {
  if (width <= 0 || block.size() % width != 0)
    throw std::invalid_argument("collocation block '" + name + "' has " + std::to_string(block.size()) +
                                " entries, not a multiple of " + std::to_string(width));
  const Eigen::Index points = block.size() / width;
  Eigen::MatrixXd out(points, width);
  for (Eigen::Index k = 0; k < points; ++k)
    for (Eigen::Index j = 0; j < width; ++j) out(k, j) = block(k * width + j);
  return out;
}

Eigen::VectorXd flat(const Eigen::MatrixXd& rows) {
  Eigen::VectorXd out(rows.size());
  for (Eigen::Index k = 0; k < rows.rows(); ++k)
    for (Eigen::Index j = 0; j < rows.cols(); ++j) out(k * rows.cols() + j) = rows(k, j);
  return out;
}

}  // namespace

std::string phase_block(const std::string& what, int k) {
  std::string name = what;
  name += '_';
  name += std::to_string(k);
  return name;
}

CollocationBlocks CollocationBlocks::phase(int k) {
  const CollocationBlocks plain;
  return {phase_block(plain.duration, k), phase_block(plain.states, k), phase_block(plain.inputs, k)};
}

CollocationTrajectory read_trajectory(const solvers::Problem& problem, const Eigen::VectorXd& x,
                                      const CollocationBlocks& blocks, int state_size, int input_size) {
  CollocationTrajectory out;
  out.duration = problem.block_value(blocks.duration, x)(0);
  out.states = by_point(problem.block_value(blocks.states, x), state_size, blocks.states);
  out.inputs = by_point(problem.block_value(blocks.inputs, x), input_size, blocks.inputs);
  return out;
}

void set_initial_trajectory(solvers::Problem& problem, const CollocationTrajectory& guess, const CollocationBlocks& blocks) {
  problem.set_initial(blocks.states, flat(guess.states));
  problem.set_initial(blocks.inputs, flat(guess.inputs));
  problem.set_initial(blocks.duration, Eigen::VectorXd::Constant(1, guess.duration));
}

CubicPoint cubic_between(const Eigen::VectorXd& p0, const Eigen::VectorXd& v0, const Eigen::VectorXd& pf,
                         const Eigen::VectorXd& vf, double T, double s) {
  const double h00 = 2 * s * s * s - 3 * s * s + 1, h10 = s * s * s - 2 * s * s + s;
  const double h01 = -2 * s * s * s + 3 * s * s, h11 = s * s * s - s * s;
  const double d00 = 6 * s * s - 6 * s, d10 = 3 * s * s - 4 * s + 1;
  const double d01 = -6 * s * s + 6 * s, d11 = 3 * s * s - 2 * s;
  const double e00 = 12 * s - 6, e10 = 6 * s - 4, e01 = -12 * s + 6, e11 = 6 * s - 2;
  return {h00 * p0 + h10 * T * v0 + h01 * pf + h11 * T * vf,
          d00 * p0 / T + d10 * v0 + d01 * pf / T + d11 * vf,
          (e00 * p0 + e10 * T * v0 + e01 * pf + e11 * T * vf) / (T * T)};
}

CollocationTrajectory cubic_guess(const CollocationGrid& grid, double T, const Eigen::VectorXd& p0,
                                  const Eigen::VectorXd& v0, const Eigen::VectorXd& pf, const Eigen::VectorXd& vf) {
  const int points = grid.points(), axes = static_cast<int>(p0.size());
  CollocationTrajectory out;
  out.duration = T;
  out.states.resize(points, 2 * axes);
  out.inputs.resize(points, axes);
  for (int p = 0; p < points; ++p) {
    const CubicPoint c = cubic_between(p0, v0, pf, vf, T, grid.fraction(p));
    out.states.row(p) << c.position.transpose(), c.velocity.transpose();
    out.inputs.row(p) = c.acceleration.transpose();
  }
  return out;
}

}  // namespace mast::problems
