#pragma once
// Collocation defects for any model with the dynamics/ interface (state_size, input_size,
// derivative<T>(t, x, u)): the model is evaluated through the same templated function as in
// simulation, and each interval's Jacobian comes from Eigen::AutoDiffScalar, so derivatives are
// exact and the declared sparsity is the interval structure (each interval touches only its own
// points and the duration).
//
// Points: trapezoidal uses the nodes; Hermite-Simpson (separated form) adds interval midpoints,
// so point 2k is node k and point 2k+1 the midpoint of interval k.
#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>
#include <string>
#include <vector>

#include "mast/solvers/nlp/blocks.hpp"

namespace mast::problems {

enum class CollocationScheme { trapezoidal, hermite_simpson };

struct CollocationGrid {
  int nodes = 101;
  CollocationScheme scheme = CollocationScheme::trapezoidal;

  int intervals() const { return nodes - 1; }
  int stride() const { return scheme == CollocationScheme::trapezoidal ? 1 : 2; }
  int points() const { return stride() * intervals() + 1; }
  /// Time of point p as a fraction of the duration.
  double fraction(int p) const { return static_cast<double>(p) / (points() - 1); }
};

/// Defects of one interval. `local` holds, for each of its stride+1 points, the state then the
/// input. Trapezoidal: x1 - x0 - h/2 (f0 + f1). Hermite-Simpson: the midpoint interpolation
/// xm - (x0 + x2)/2 - h/8 (f0 - f2) and Simpson's rule x2 - x0 - h/6 (f0 + 4 fm + f2).
template <class Model, class T>
Eigen::VectorX<T> interval_defects(const CollocationGrid& grid, const T& duration, double t0_frac,
                                   const Eigen::VectorX<T>& local) {
  constexpr int nx = Model::state_size, nu = Model::input_size;
  const T h = duration / static_cast<double>(grid.intervals());
  const int pts = grid.stride() + 1;
  std::vector<Eigen::Matrix<T, nx, 1>> x(pts), f(pts);
  for (int j = 0; j < pts; ++j) {
    x[j] = local.template segment<nx>(j * (nx + nu));
    const Eigen::Matrix<T, nu, 1> u = local.template segment<nu>(j * (nx + nu) + nx);
    const T t = duration * t0_frac + h * (static_cast<double>(j) / grid.stride());
    f[j] = Model::template derivative<T>(t, x[j], u);
  }
  Eigen::VectorX<T> d(nx * grid.stride());
  if (grid.scheme == CollocationScheme::trapezoidal) {
    d = x[1] - x[0] - (h / 2.0) * (f[0] + f[1]);
  } else {
    d.template head<nx>() = x[1] - (x[0] + x[2]) / 2.0 - (h / 8.0) * (f[0] - f[2]);
    d.template tail<nx>() = x[2] - x[0] - (h / 6.0) * (f[0] + 4.0 * f[1] + f[2]);
  }
  return d;
}

/// The "defects" constraint block: touches {duration, states, inputs}; every row is an equality.
template <class Model>
class CollocationDefects : public solvers::ConstraintBlock {
 public:
  static constexpr int nx = Model::state_size, nu = Model::input_size;

  CollocationDefects(CollocationGrid grid, std::string duration, std::string states,
                     std::string inputs)
      : solvers::ConstraintBlock("defects", {std::move(duration), std::move(states), std::move(inputs)},
                             Eigen::VectorXd::Zero(rows_for(grid)),
                             Eigen::VectorXd::Zero(rows_for(grid))),
        grid_(grid) {}

  int expected_size(int k) const override {
    return k == 0 ? 1 : (k == 1 ? nx : nu) * grid_.points();
  }

  void evaluate(solvers::Blocks x, Eigen::Ref<Eigen::VectorXd> g) const override {
    const int rows_per = nx * grid_.stride();
    for (int i = 0; i < grid_.intervals(); ++i) {
      g.segment(i * rows_per, rows_per) = interval_defects<Model, double>(
          grid_, x[0](0), grid_.fraction(i * grid_.stride()), gather<double>(x, i));
    }
  }

  std::vector<solvers::Nonzero> sparsity(int k) const override {
    std::vector<solvers::Nonzero> nz;
    const int rows_per = nx * grid_.stride(), pts = grid_.stride() + 1;
    for (int i = 0; i < grid_.intervals(); ++i) {
      for (int r = 0; r < rows_per; ++r) {
        const int row = i * rows_per + r;
        if (k == 0) {
          nz.push_back({row, 0});
          continue;
        }
        const int width = (k == 1) ? nx : nu;
        for (int j = 0; j < pts; ++j) {
          for (int c = 0; c < width; ++c) nz.push_back({row, (i * grid_.stride() + j) * width + c});
        }
      }
    }
    return nz;
  }

  void jacobian(solvers::Blocks x, int k, Eigen::Ref<Eigen::VectorXd> values) const override {
    // Derivative vectors with a compile-time maximum size live on the stack: no allocation per
    // operation (three points of state and input, plus the duration).
    using Derivatives = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 1 + 3 * (nx + nu), 1>;
    using AD = Eigen::AutoDiffScalar<Derivatives>;
    const int rows_per = nx * grid_.stride(), pts = grid_.stride() + 1;
    const int local_size = pts * (nx + nu);
    Eigen::Index v = 0;
    for (int i = 0; i < grid_.intervals(); ++i) {
      // Derivative slots: 0 is the duration, 1 + j is entry j of the local vector.
      const Eigen::VectorXd local_value = gather<double>(x, i);
      Eigen::VectorX<AD> local(local_size);
      for (int j = 0; j < local_size; ++j) local(j) = AD(local_value(j), local_size + 1, j + 1);
      const AD duration(x[0](0), local_size + 1, 0);
      const Eigen::VectorX<AD> d = interval_defects<Model, AD>(
          grid_, duration, grid_.fraction(i * grid_.stride()), local);
      for (int r = 0; r < rows_per; ++r) {
        const Derivatives& dd = d(r).derivatives();
        if (k == 0) {
          values(v++) = dd.size() ? dd(0) : 0.0;
          continue;
        }
        const int width = (k == 1) ? nx : nu, offset = (k == 1) ? 0 : nx;
        for (int j = 0; j < pts; ++j) {
          for (int c = 0; c < width; ++c) {
            const int slot = 1 + j * (nx + nu) + offset + c;
            values(v++) = dd.size() ? dd(slot) : 0.0;
          }
        }
      }
    }
  }

 private:
  static int rows_for(const CollocationGrid& g) { return nx * g.stride() * g.intervals(); }

  template <class T>
  Eigen::VectorX<T> gather(solvers::Blocks x, int interval) const {
    const int pts = grid_.stride() + 1;
    Eigen::VectorX<T> local(pts * (nx + nu));
    for (int j = 0; j < pts; ++j) {
      const int p = interval * grid_.stride() + j;
      local.segment(j * (nx + nu), nx) = x[1].segment(p * nx, nx).template cast<T>();
      local.segment(j * (nx + nu) + nx, nu) = x[2].segment(p * nu, nu).template cast<T>();
    }
    return local;
  }

  CollocationGrid grid_;
};

}  // namespace mast::problems
