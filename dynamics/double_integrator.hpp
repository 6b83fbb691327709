#pragma once
// Double integrator with one bounded acceleration input per axis (thesis (3.18), (5.1)).
// Written once, templated on the scalar, and used by simulation, the NLPs and the tests.
#include <Eigen/Core>

namespace mast::dynamics {

/// State x = [p_1..p_Axes, v_1..v_Axes] (m, m/s); input u = [a_1..a_Axes] (m/s^2).
template <int Axes>
struct DoubleIntegrator {
  static_assert(Axes >= 1, "a double integrator has at least one axis");
  static constexpr int axes = Axes;
  static constexpr int state_size = 2 * Axes;
  static constexpr int input_size = Axes;

  template <class T> using State = Eigen::Matrix<T, state_size, 1>;
  template <class T> using Input = Eigen::Matrix<T, input_size, 1>;

  /// xdot = f(t, x, u). Time-invariant; t is kept so every model has one signature.
  template <class T, class XVec, class UVec>
  static State<T> derivative(const T& /*t*/, const XVec& x, const UVec& u) {
    State<T> dx;
    dx.template head<Axes>() = x.template tail<Axes>();
    dx.template tail<Axes>() = u;
    return dx;
  }
};

/// One axis of (3.18) moved exactly through h seconds of constant acceleration u: the
/// displacement v h + u h^2 / 2 (m) and the new velocity v + u h (m/s). Every simulation that
/// steps between input switches uses these, rather than an integrator, so that sampled and
/// event-driven runs agree to rounding.
template <class T>
constexpr T displacement(const T& v, const T& u, const T& h) {
  return v * h + T(0.5) * u * h * h;
}

template <class T>
struct AxisMotion {
  T position;  // m
  T velocity;  // m/s
};

template <class T>
constexpr AxisMotion<T> exact_step(const T& p, const T& v, const T& u, const T& h) {
  return {p + displacement(v, u, h), v + u * h};
}

using DoubleIntegrator1D = DoubleIntegrator<1>;
using DoubleIntegrator2D = DoubleIntegrator<2>;

}  // namespace mast::dynamics
