#pragma once
/// \file
/// \brief Spatial force vectors (wrenches): force first, then the moment about the frame origin.

#include <Eigen/Core>

#include "mcmotion/math/rotation.hpp"

namespace mcmotion {

template <typename Scalar>
struct MotionTpl;

template <typename Scalar_>
struct ForceTpl {
  using Scalar = Scalar_;
  using Vector3 = Vector3Tpl<Scalar>;
  using Vector6 = Eigen::Matrix<Scalar, 6, 1>;

  Vector3 linear;   ///< f
  Vector3 angular;  ///< n, moment about the origin

  ForceTpl() = default;
  ForceTpl(const Vector3& f, const Vector3& n) : linear(f), angular(n) {}
  template <typename D>
  explicit ForceTpl(const Eigen::MatrixBase<D>& f6) : linear(f6.template head<3>()), angular(f6.template tail<3>()) {}

  static ForceTpl Zero() { return ForceTpl(Vector3::Zero(), Vector3::Zero()); }
  void setZero() {
    linear.setZero();
    angular.setZero();
  }
  Vector6 toVector() const {
    Vector6 r;
    r << linear, angular;
    return r;
  }

  MCMOTION_INLINE ForceTpl operator+(const ForceTpl& o) const {
    return ForceTpl(linear + o.linear, angular + o.angular);
  }
  MCMOTION_INLINE ForceTpl operator-(const ForceTpl& o) const {
    return ForceTpl(linear - o.linear, angular - o.angular);
  }
  MCMOTION_INLINE ForceTpl operator-() const { return ForceTpl(-linear, -angular); }
  MCMOTION_INLINE ForceTpl& operator+=(const ForceTpl& o) {
    linear += o.linear;
    angular += o.angular;
    return *this;
  }
  MCMOTION_INLINE ForceTpl& operator-=(const ForceTpl& o) {
    linear -= o.linear;
    angular -= o.angular;
    return *this;
  }
  MCMOTION_INLINE ForceTpl operator*(const Scalar& s) const { return ForceTpl(linear * s, angular * s); }

  /// \brief Power pairing <m, f> = v.f + w.n (the duality between motions and forces).
  MCMOTION_INLINE Scalar dot(const MotionTpl<Scalar>& m) const { return linear.dot(m.linear) + angular.dot(m.angular); }

  template <typename NewScalar>
  ForceTpl<NewScalar> cast() const {
    return ForceTpl<NewScalar>(linear.template cast<NewScalar>(), angular.template cast<NewScalar>());
  }
  bool isApprox(const ForceTpl& o, double prec = 1e-12) const { return toVector().isApprox(o.toVector(), prec); }
};

using Force = ForceTpl<double>;

}  // namespace mcmotion
