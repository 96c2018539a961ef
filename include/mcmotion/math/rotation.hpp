#pragma once
/// \file
/// \brief Rotation helpers: skew matrices, rotations about an axis, roll-pitch-yaw, and the
/// product-of-exponentials Euler maps used by the 3-dof joints.

#include <Eigen/Core>
#include <cmath>
#include <stdexcept>
#include <string>

#include "mcmotion/math/scalar.hpp"

namespace mcmotion {

template <typename Scalar>
using Vector3Tpl = Eigen::Matrix<Scalar, 3, 1>;
template <typename Scalar>
using Matrix3Tpl = Eigen::Matrix<Scalar, 3, 3>;

/// \brief [v]x, the matrix with skew(v) * w = v x w.
template <typename Derived>
inline Matrix3Tpl<typename Derived::Scalar> skew(const Eigen::MatrixBase<Derived>& v) {
  using Scalar = typename Derived::Scalar;
  Matrix3Tpl<Scalar> S;
  S << Scalar(0), -v[2], v[1], v[2], Scalar(0), -v[0], -v[1], v[0], Scalar(0);
  return S;
}

/// \brief Rotation by `angle` about the unit vector `axis` (Rodrigues' formula).
template <typename Scalar>
inline Matrix3Tpl<Scalar> rotation_about_axis(const Vector3Tpl<Scalar>& axis, const Scalar& angle) {
  using std::cos;
  using std::sin;
  const Scalar s = sin(angle), c = cos(angle);
  const Scalar t = Scalar(1) - c;
  const Scalar &x = axis[0], &y = axis[1], &z = axis[2];
  Matrix3Tpl<Scalar> R;
  R << c + t * x * x, t * x * y - s * z, t * x * z + s * y,  //
      t * x * y + s * z, c + t * y * y, t * y * z - s * x,   //
      t * x * z - s * y, t * y * z + s * x, c + t * z * z;
  return R;
}

/// \brief URDF roll-pitch-yaw: R = Rz(yaw) Ry(pitch) Rx(roll).
template <typename Scalar>
inline Matrix3Tpl<Scalar> rpy_to_matrix(const Scalar& roll, const Scalar& pitch, const Scalar& yaw) {
  const Vector3Tpl<Scalar> ex = Vector3Tpl<Scalar>::UnitX(), ey = Vector3Tpl<Scalar>::UnitY(),
                           ez = Vector3Tpl<Scalar>::UnitZ();
  return rotation_about_axis(ez, yaw) * rotation_about_axis(ey, pitch) * rotation_about_axis(ex, roll);
}

/// \brief Inverse of rpy_to_matrix (double only: used for export). Pitch in [-pi/2, pi/2].
inline Eigen::Vector3d matrix_to_rpy(const Eigen::Matrix3d& R) {
  const double pitch = std::atan2(-R(2, 0), std::hypot(R(0, 0), R(1, 0)));
  if (std::abs(std::cos(pitch)) < 1e-12) {
    // Gimbal lock: only roll +/- yaw is defined; put it all into yaw.
    return Eigen::Vector3d(0.0, pitch, std::atan2(-R(0, 1), R(1, 1)));
  }
  return Eigen::Vector3d(std::atan2(R(2, 1), R(2, 2)), pitch, std::atan2(R(1, 0), R(0, 0)));
}

/// \brief Throws unless `R` is a rotation matrix to `tol` (used at public boundaries).
inline void check_rotation(const Eigen::Matrix3d& R, const std::string& what, double tol = 1e-9) {
  if (!R.allFinite() || (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > tol || R.determinant() < 0.0)
    throw std::invalid_argument(what + ": not a rotation matrix");
}

}  // namespace mcmotion
