#pragma once
// Rotation between the vehicle frame {V} and the local-level frame {L} (thesis 3.1, (3.1)).
// {V} shares its origin with the body frame, keeps Z^V parallel to Z^L and turns by the yaw
// angle about it. Templated on the scalar so that models differentiated by
// Eigen::AutoDiffScalar can use it.
#include <Eigen/Core>
#include <cmath>

namespace mast::dynamics {

/// R_V^L of (3.1), exactly as the thesis writes it: v^L = R_V^L v^V. For yaw theta the X^V axis
/// has {L} components (cos theta, -sin theta, 0) and Y^V has (sin theta, cos theta, 0).
template <class Scalar>
Eigen::Matrix<Scalar, 3, 3> rotation_vehicle_to_local(const Scalar& yaw) {
  using std::cos;
  using std::sin;
  const Scalar c = cos(yaw), s = sin(yaw);
  Eigen::Matrix<Scalar, 3, 3> r;
  r << c, s, Scalar(0), -s, c, Scalar(0), Scalar(0), Scalar(0), Scalar(1);
  return r;
}

/// R_L^V = (R_V^L)^T, the inverse of (3.1) (it is orthogonal): v^V = R_L^V v^L.
template <class Scalar>
Eigen::Matrix<Scalar, 3, 3> rotation_local_to_vehicle(const Scalar& yaw) {
  return rotation_vehicle_to_local(yaw).transpose();
}

}  // namespace mast::dynamics
