#pragma once
/// \file
/// \brief Spatial motion vectors (twists, spatial accelerations): linear part first, then angular,
/// both expressed in one frame, the linear part being the velocity of the point at its origin.

#include <Eigen/Core>

#include "mcmotion/math/rotation.hpp"

namespace mcmotion {

template <typename Scalar>
struct ForceTpl;

template <typename Scalar_>
struct MotionTpl {
  using Scalar = Scalar_;
  using Vector3 = Vector3Tpl<Scalar>;
  using Vector6 = Eigen::Matrix<Scalar, 6, 1>;

  Vector3 linear;   ///< v: velocity of the point at the frame origin
  Vector3 angular;  ///< w

  MotionTpl() = default;
  MotionTpl(const Vector3& v, const Vector3& w) : linear(v), angular(w) {}
  template <typename D>
  explicit MotionTpl(const Eigen::MatrixBase<D>& v6) : linear(v6.template head<3>()), angular(v6.template tail<3>()) {}

  static MotionTpl Zero() { return MotionTpl(Vector3::Zero(), Vector3::Zero()); }
  void setZero() {
    linear.setZero();
    angular.setZero();
  }
  Vector6 toVector() const {
    Vector6 r;
    r << linear, angular;
    return r;
  }

  MCMOTION_INLINE MotionTpl operator+(const MotionTpl& o) const {
    return MotionTpl(linear + o.linear, angular + o.angular);
  }
  MCMOTION_INLINE MotionTpl operator-(const MotionTpl& o) const {
    return MotionTpl(linear - o.linear, angular - o.angular);
  }
  MCMOTION_INLINE MotionTpl operator-() const { return MotionTpl(-linear, -angular); }
  MCMOTION_INLINE MotionTpl& operator+=(const MotionTpl& o) {
    linear += o.linear;
    angular += o.angular;
    return *this;
  }
  MCMOTION_INLINE MotionTpl& operator-=(const MotionTpl& o) {
    linear -= o.linear;
    angular -= o.angular;
    return *this;
  }
  MCMOTION_INLINE MotionTpl operator*(const Scalar& s) const { return MotionTpl(linear * s, angular * s); }

  /// \brief Motion cross product self x m (Featherstone's crm(self) m).
  MCMOTION_INLINE MotionTpl cross(const MotionTpl& m) const {
    return MotionTpl(angular.cross(m.linear) + linear.cross(m.angular), angular.cross(m.angular));
  }
  /// \brief Dual cross product self x* f (Featherstone's crf(self) f).
  ForceTpl<Scalar> cross(const ForceTpl<Scalar>& f) const;

  /// \brief 6x6 matrix of `self x` acting on motions.
  Eigen::Matrix<Scalar, 6, 6> motionCrossMatrix() const {
    Eigen::Matrix<Scalar, 6, 6> X;
    X << skew(angular), skew(linear), Matrix3Tpl<Scalar>::Zero(), skew(angular);
    return X;
  }
  /// \brief 6x6 matrix of `self x*` acting on forces: -(motionCrossMatrix())^T.
  Eigen::Matrix<Scalar, 6, 6> forceCrossMatrix() const {
    Eigen::Matrix<Scalar, 6, 6> X;
    X << skew(angular), Matrix3Tpl<Scalar>::Zero(), skew(linear), skew(angular);
    return X;
  }

  template <typename NewScalar>
  MotionTpl<NewScalar> cast() const {
    return MotionTpl<NewScalar>(linear.template cast<NewScalar>(), angular.template cast<NewScalar>());
  }
  bool isApprox(const MotionTpl& o, double prec = 1e-12) const { return toVector().isApprox(o.toVector(), prec); }
};

using Motion = MotionTpl<double>;

}  // namespace mcmotion

#include "mcmotion/spatial/force.hpp"

namespace mcmotion {
template <typename Scalar>
MCMOTION_INLINE ForceTpl<Scalar> MotionTpl<Scalar>::cross(const ForceTpl<Scalar>& f) const {
  return ForceTpl<Scalar>(angular.cross(f.linear), angular.cross(f.angular) + linear.cross(f.linear));
}
}  // namespace mcmotion
