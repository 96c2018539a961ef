#pragma once
/// \file
/// \brief Rigid transforms a_T_b = (R, p): x_a = R x_b + p. Frame names follow `a_T_b`.
/// act() maps vectors expressed in b into a; actInv() maps them from a into b.

#include <Eigen/Core>

#include "mcmotion/spatial/motion.hpp"

namespace mcmotion {

template <typename Scalar_>
struct SE3Tpl {
  using Scalar = Scalar_;
  using Vector3 = Vector3Tpl<Scalar>;
  using Matrix3 = Matrix3Tpl<Scalar>;
  using Matrix6 = Eigen::Matrix<Scalar, 6, 6>;
  using Motion = MotionTpl<Scalar>;
  using Force = ForceTpl<Scalar>;

  Matrix3 rotation;
  Vector3 translation;

  SE3Tpl() = default;
  SE3Tpl(const Matrix3& R, const Vector3& p) : rotation(R), translation(p) {}
  static SE3Tpl Identity() { return SE3Tpl(Matrix3::Identity(), Vector3::Zero()); }
  void setIdentity() {
    rotation.setIdentity();
    translation.setZero();
  }

  /// a_T_b * b_T_c = a_T_c
  MCMOTION_INLINE SE3Tpl operator*(const SE3Tpl& o) const {
    return SE3Tpl(rotation * o.rotation, rotation * o.translation + translation);
  }
  SE3Tpl inverse() const {
    const Matrix3 Rt = rotation.transpose();
    return SE3Tpl(Rt, -(Rt * translation));
  }
  /// b_T_a^{-1} * ... : this^{-1} * o without forming the inverse.
  MCMOTION_INLINE SE3Tpl actInv(const SE3Tpl& o) const {
    return SE3Tpl(rotation.transpose() * o.rotation, rotation.transpose() * (o.translation - translation));
  }

  /// \brief Point x_b -> x_a.
  MCMOTION_INLINE Vector3 act(const Vector3& x) const { return rotation * x + translation; }
  MCMOTION_INLINE Vector3 actInv(const Vector3& x) const { return rotation.transpose() * (x - translation); }

  /// \brief Motion in b -> motion in a (Featherstone's X_{a<-b}).
  MCMOTION_INLINE Motion act(const Motion& m) const {
    const Vector3 w = rotation * m.angular;
    return Motion(rotation * m.linear + translation.cross(w), w);
  }
  MCMOTION_INLINE Motion actInv(const Motion& m) const {
    return Motion(rotation.transpose() * (m.linear - translation.cross(m.angular)), rotation.transpose() * m.angular);
  }
  /// \brief Force in b -> force in a (the dual action X_{a<-b}^*).
  MCMOTION_INLINE Force act(const Force& f) const {
    const Vector3 lin = rotation * f.linear;
    return Force(lin, rotation * f.angular + translation.cross(lin));
  }
  MCMOTION_INLINE Force actInv(const Force& f) const {
    return Force(rotation.transpose() * f.linear, rotation.transpose() * (f.angular - translation.cross(f.linear)));
  }

  /// \brief 6x6 motion transform matrix X_{a<-b} (linear rows first).
  Matrix6 toActionMatrix() const {
    Matrix6 X;
    X << rotation, skew(translation) * rotation, Matrix3::Zero(), rotation;
    return X;
  }
  /// \brief 6x6 force transform matrix X^*_{a<-b} = X_{a<-b}^{-T}.
  Matrix6 toDualActionMatrix() const {
    Matrix6 X;
    X << rotation, Matrix3::Zero(), skew(translation) * rotation, rotation;
    return X;
  }

  template <typename NewScalar>
  SE3Tpl<NewScalar> cast() const {
    return SE3Tpl<NewScalar>(rotation.template cast<NewScalar>(), translation.template cast<NewScalar>());
  }
  bool isApprox(const SE3Tpl& o, double prec = 1e-12) const {
    return rotation.isApprox(o.rotation, prec) &&
           (translation - o.translation).norm() <= prec * (1.0 + scalar_value(translation.norm()));
  }
};

using SE3 = SE3Tpl<double>;

}  // namespace mcmotion
