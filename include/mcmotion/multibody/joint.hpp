#pragma once
/// \file
/// \brief The closed set of joint types, dispatched by a switch on a small enum (no macros, no
/// virtual calls): revolute and prismatic about any axis, a 3-dof spherical joint parameterized by
/// Euler angles, and a 6-dof floating base (3 translations in the parent frame, then 3 Euler angles).
/// Fixed joints do not exist at run time: they are merged into the parent body as frames
/// (see ModelBuilder::add_fixed_body), which makes every algorithm cheaper.
///
/// Euler angles are a product of exponentials R = exp([a0] q0) exp([a1] q1) exp([a2] q2) about three
/// unit axes (columns of `axes`), so a spherical joint equals its chain of three revolute joints and
/// every coordinate is a real number a B-spline can describe. The map is singular where the first and
/// last axes line up (e.g. q1 = +-pi/2 for x-y-z); pick the order so that the motion stays far from it.

#include <Eigen/Core>
#include <stdexcept>
#include <string>

#include "mcmotion/math/rotation.hpp"
#include "mcmotion/spatial/se3.hpp"

namespace mcmotion {

enum class JointType { Revolute, Prismatic, Spherical, Floating };

inline const char* to_string(JointType t) {
  switch (t) {
    case JointType::Revolute:
      return "revolute";
    case JointType::Prismatic:
      return "prismatic";
    case JointType::Spherical:
      return "spherical";
    case JointType::Floating:
      return "floating";
  }
  return "unknown";
}

inline int joint_nv(JointType t) {
  switch (t) {
    case JointType::Revolute:
    case JointType::Prismatic:
      return 1;
    case JointType::Spherical:
      return 3;
    case JointType::Floating:
      return 6;
  }
  return 0;
}

namespace detail {
/// Index k when `a` is exactly the unit vector e_k, else -1 (enables the cheap rotation below).
inline int principal_axis_index(const Eigen::Vector3d& a) {
  for (int k = 0; k < 3; ++k)
    if (a[k] == 1.0 && a[(k + 1) % 3] == 0.0 && a[(k + 2) % 3] == 0.0) return k;
  return -1;
}

/// Rotation about e_k with cosine c and sine s.
template <typename Scalar>
MCMOTION_INLINE Matrix3Tpl<Scalar> principal_rotation(int k, const Scalar& c, const Scalar& s) {
  Matrix3Tpl<Scalar> R;
  switch (k) {
    case 0:
      R << Scalar(1), Scalar(0), Scalar(0), Scalar(0), c, -s, Scalar(0), s, c;
      break;
    case 1:
      R << c, Scalar(0), s, Scalar(0), Scalar(1), Scalar(0), -s, Scalar(0), c;
      break;
    default:
      R << c, -s, Scalar(0), s, c, Scalar(0), Scalar(0), Scalar(0), Scalar(1);
      break;
  }
  return R;
}

/// exp([a] angle) with a fast path for a principal axis.
template <typename Scalar>
MCMOTION_INLINE Matrix3Tpl<Scalar> axis_rotation(const Vector3Tpl<Scalar>& a, int principal, const Scalar& angle) {
  using std::cos;
  using std::sin;
  if (principal < 0) return rotation_about_axis(a, angle);
  return principal_rotation<Scalar>(principal, cos(angle), sin(angle));
}
}  // namespace detail

/// \brief Description of one joint: its type, its axis (or three Euler axes) and its place in q, v.
template <typename Scalar_>
struct JointModelTpl {
  using Scalar = Scalar_;
  using Vector3 = Vector3Tpl<Scalar>;
  using Matrix3 = Matrix3Tpl<Scalar>;

  JointType type = JointType::Revolute;
  Matrix3 axes = Matrix3::Identity();  ///< column 0: the axis (revolute, prismatic); columns 0..2: Euler axes
  Eigen::Vector3i principal = Eigen::Vector3i(0, 1, 2);  ///< e_k index of each axis, -1 if general
  int idx_v = -1;  ///< first index of this joint in q and v (nq = nv: no quaternions)
  int nv = 0;

  static JointModelTpl revolute(const Eigen::Vector3d& axis) { return single(JointType::Revolute, axis); }
  static JointModelTpl prismatic(const Eigen::Vector3d& axis) { return single(JointType::Prismatic, axis); }
  /// Spherical joint, R = exp([a0]q0) exp([a1]q1) exp([a2]q2); default x-y-z.
  static JointModelTpl spherical(const Eigen::Matrix3d& euler_axes = Eigen::Matrix3d::Identity()) {
    return triple(JointType::Spherical, euler_axes);
  }
  /// Floating base: q = (x, y, z) of the child origin in the parent frame, then Euler angles.
  static JointModelTpl floating(const Eigen::Matrix3d& euler_axes = Eigen::Matrix3d::Identity()) {
    return triple(JointType::Floating, euler_axes);
  }

  template <typename NewScalar>
  JointModelTpl<NewScalar> cast() const {
    JointModelTpl<NewScalar> j;
    j.type = type;
    j.axes = axes.template cast<NewScalar>();
    j.principal = principal;
    j.idx_v = idx_v;
    j.nv = nv;
    return j;
  }

 private:
  static JointModelTpl single(JointType t, const Eigen::Vector3d& axis) {
    const double n = axis.norm();
    if (!axis.allFinite() || n < 1e-12)
      throw std::invalid_argument(std::string(to_string(t)) + " joint: zero or non-finite axis");
    JointModelTpl j;
    j.type = t;
    j.nv = 1;
    j.axes.setZero();
    const Eigen::Vector3d u = axis / n;
    j.axes.col(0) = u.template cast<Scalar>();
    j.principal = Eigen::Vector3i(detail::principal_axis_index(u), -1, -1);
    return j;
  }
  static JointModelTpl triple(JointType t, const Eigen::Matrix3d& A) {
    JointModelTpl j;
    j.type = t;
    j.nv = joint_nv(t);
    for (int k = 0; k < 3; ++k) {
      const double n = A.col(k).norm();
      if (!A.col(k).allFinite() || n < 1e-12)
        throw std::invalid_argument(std::string(to_string(t)) + " joint: zero Euler axis");
      const Eigen::Vector3d u = A.col(k) / n;
      j.axes.col(k) = u.template cast<Scalar>();
      j.principal[k] = detail::principal_axis_index(u);
    }
    if (std::abs(A.col(0).normalized().dot(A.col(1).normalized())) > 1.0 - 1e-9 ||
        std::abs(A.col(1).normalized().dot(A.col(2).normalized())) > 1.0 - 1e-9)
      throw std::invalid_argument(std::string(to_string(t)) + " joint: consecutive Euler axes are parallel");
    return j;
  }
};

using JointModel = JointModelTpl<double>;

/// \brief Per-call state of one joint: X_J = joint_T_child, motion subspace S (child frame),
/// joint velocity vJ = S qd and bias cJ = (dS/dt) qd, Featherstone's RBDA Table 4.1.
template <typename Scalar>
struct JointStateTpl {
  using Matrix6x = Eigen::Matrix<Scalar, 6, Eigen::Dynamic, Eigen::ColMajor, 6, 6>;  // never allocates
  SE3Tpl<Scalar> M;
  Matrix6x S;
  MotionTpl<Scalar> vJ, cJ;
  JointStateTpl()
      : M(SE3Tpl<Scalar>::Identity()), S(6, 0), vJ(MotionTpl<Scalar>::Zero()), cJ(MotionTpl<Scalar>::Zero()) {}
};

namespace detail {
/// Euler product R and the child-frame columns s_k of the angular motion subspace.
template <typename Scalar>
inline void euler_map(const JointModelTpl<Scalar>& jm, const Scalar* q, Matrix3Tpl<Scalar>& R, Matrix3Tpl<Scalar>& Sw) {
  const Matrix3Tpl<Scalar> R0 = axis_rotation<Scalar>(jm.axes.col(0), jm.principal[0], q[0]);
  const Matrix3Tpl<Scalar> R1 = axis_rotation<Scalar>(jm.axes.col(1), jm.principal[1], q[1]);
  const Matrix3Tpl<Scalar> R2 = axis_rotation<Scalar>(jm.axes.col(2), jm.principal[2], q[2]);
  const Matrix3Tpl<Scalar> R12 = R1 * R2;
  R.noalias() = R0 * R12;
  Sw.col(2) = jm.axes.col(2);
  Sw.col(1).noalias() = R2.transpose() * jm.axes.col(1);
  Sw.col(0).noalias() = R12.transpose() * jm.axes.col(0);
}

/// (dS/dt) qd for the Euler product: sum_{i<j} qd_i qd_j s_i x s_j (derivation in docs/dynamics.md).
template <typename Scalar>
inline Vector3Tpl<Scalar> euler_bias(const Matrix3Tpl<Scalar>& Sw, const Scalar* qd) {
  const Vector3Tpl<Scalar> w01 = Sw.col(0) * qd[0] + Sw.col(1) * qd[1];
  return (qd[0] * qd[1]) * Sw.col(0).cross(Sw.col(1)) + w01.cross(Sw.col(2) * qd[2]);
}
}  // namespace detail

/// \brief X_J(q) = joint_T_child for a joint whose coordinates start at q[0].
template <typename Scalar>
inline SE3Tpl<Scalar> joint_transform(const JointModelTpl<Scalar>& jm, const Scalar* q) {
  using SE3 = SE3Tpl<Scalar>;
  switch (jm.type) {
    case JointType::Revolute:
      return SE3(detail::axis_rotation<Scalar>(jm.axes.col(0), jm.principal[0], q[0]), Vector3Tpl<Scalar>::Zero());
    case JointType::Prismatic:
      return SE3(Matrix3Tpl<Scalar>::Identity(), jm.axes.col(0) * q[0]);
    case JointType::Spherical:
    case JointType::Floating: {
      const int o = jm.type == JointType::Floating ? 3 : 0;
      const Scalar* qa = q + o;
      const Matrix3Tpl<Scalar> R = detail::axis_rotation<Scalar>(jm.axes.col(0), jm.principal[0], qa[0]) *
                                   detail::axis_rotation<Scalar>(jm.axes.col(1), jm.principal[1], qa[1]) *
                                   detail::axis_rotation<Scalar>(jm.axes.col(2), jm.principal[2], qa[2]);
      Vector3Tpl<Scalar> p = Vector3Tpl<Scalar>::Zero();
      if (o) p << q[0], q[1], q[2];
      return SE3(R, p);
    }
  }
  return SE3::Identity();
}

/// \brief Full joint calc: X_J, S, vJ and cJ from the joint's slice of q and qd.
template <typename Scalar>
MCMOTION_INLINE void joint_calc(const JointModelTpl<Scalar>& jm, const Scalar* q, const Scalar* qd,
                                JointStateTpl<Scalar>& js) {
  using Vector3 = Vector3Tpl<Scalar>;
  using Matrix3 = Matrix3Tpl<Scalar>;
  switch (jm.type) {
    case JointType::Revolute:
      js.M.rotation = detail::axis_rotation<Scalar>(jm.axes.col(0), jm.principal[0], q[0]);
      js.M.translation.setZero();
      js.S.resize(6, 1);
      js.S.col(0) << Vector3::Zero(), jm.axes.col(0);
      js.vJ.linear.setZero();
      js.vJ.angular = jm.axes.col(0) * qd[0];
      js.cJ.setZero();
      return;
    case JointType::Prismatic:
      js.M.rotation.setIdentity();
      js.M.translation = jm.axes.col(0) * q[0];
      js.S.resize(6, 1);
      js.S.col(0) << jm.axes.col(0), Vector3::Zero();
      js.vJ.linear = jm.axes.col(0) * qd[0];
      js.vJ.angular.setZero();
      js.cJ.setZero();
      return;
    case JointType::Spherical: {
      Matrix3 Sw;
      detail::euler_map(jm, q, js.M.rotation, Sw);
      js.M.translation.setZero();
      js.S.resize(6, 3);
      js.S.template topRows<3>().setZero();
      js.S.template bottomRows<3>() = Sw;
      js.vJ.linear.setZero();
      js.vJ.angular.noalias() = Sw * Eigen::Map<const Vector3>(qd);
      js.cJ.linear.setZero();
      js.cJ.angular = detail::euler_bias(Sw, qd);
      return;
    }
    case JointType::Floating: {
      Matrix3 Sw;
      detail::euler_map(jm, q + 3, js.M.rotation, Sw);
      js.M.translation << q[0], q[1], q[2];
      js.S.resize(6, 6);
      js.S.template topLeftCorner<3, 3>() = js.M.rotation.transpose();
      js.S.template topRightCorner<3, 3>().setZero();
      js.S.template bottomLeftCorner<3, 3>().setZero();
      js.S.template bottomRightCorner<3, 3>() = Sw;
      js.vJ.linear.noalias() = js.M.rotation.transpose() * Eigen::Map<const Vector3>(qd);
      js.vJ.angular.noalias() = Sw * Eigen::Map<const Vector3>(qd + 3);
      // d(R^T)/dt pdot = -w x (R^T pdot)
      js.cJ.linear = js.vJ.linear.cross(js.vJ.angular);
      js.cJ.angular = detail::euler_bias(Sw, qd + 3);
      return;
    }
  }
}

/// \brief parent_T_child = parent_T_joint * X_J, skipping the rotation product when parent_T_joint
/// is a pure translation (the common case of URDF models).
template <typename Scalar>
MCMOTION_INLINE void compose_joint_placement(const SE3Tpl<Scalar>& placement, bool pure_translation,
                                             const SE3Tpl<Scalar>& XJ, SE3Tpl<Scalar>& out) {
  if (pure_translation) {
    out.rotation = XJ.rotation;
    out.translation = placement.translation + XJ.translation;
  } else {
    out = placement * XJ;
  }
}

/// \brief v x vJ, the velocity-product term of the body acceleration, using the joint's structure.
template <typename Scalar>
MCMOTION_INLINE MotionTpl<Scalar> velocity_product(const JointModelTpl<Scalar>& jm, const MotionTpl<Scalar>& v,
                                                   const MotionTpl<Scalar>& vJ) {
  if (jm.type == JointType::Revolute)  // vJ = (0, w_J)
    return MotionTpl<Scalar>(v.linear.cross(vJ.angular), v.angular.cross(vJ.angular));
  if (jm.type == JointType::Prismatic)  // vJ = (v_J, 0)
    return MotionTpl<Scalar>(v.angular.cross(vJ.linear), Vector3Tpl<Scalar>::Zero());
  return v.cross(vJ);
}

/// \brief S * qdd for the joint (qdd points at the joint's first coordinate).
template <typename Scalar>
MCMOTION_INLINE MotionTpl<Scalar> joint_motion(const JointModelTpl<Scalar>& jm, const JointStateTpl<Scalar>& js,
                                               const Scalar* qdd) {
  switch (jm.type) {
    case JointType::Revolute:
      return MotionTpl<Scalar>(Vector3Tpl<Scalar>::Zero(), jm.axes.col(0) * qdd[0]);
    case JointType::Prismatic:
      return MotionTpl<Scalar>(jm.axes.col(0) * qdd[0], Vector3Tpl<Scalar>::Zero());
    default: {
      const Eigen::Matrix<Scalar, 6, 1> m =
          js.S * Eigen::Map<const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>>(qdd, jm.nv);
      return MotionTpl<Scalar>(m);
    }
  }
}

/// \brief tau_J = S^T f, written to tau[0 .. nv).
template <typename Scalar>
MCMOTION_INLINE void joint_force_projection(const JointModelTpl<Scalar>& jm, const JointStateTpl<Scalar>& js,
                                            const ForceTpl<Scalar>& f, Scalar* tau) {
  switch (jm.type) {
    case JointType::Revolute:
      tau[0] = jm.axes.col(0).dot(f.angular);
      return;
    case JointType::Prismatic:
      tau[0] = jm.axes.col(0).dot(f.linear);
      return;
    case JointType::Spherical:
      Eigen::Map<Vector3Tpl<Scalar>>(tau).noalias() = js.S.template bottomRows<3>().transpose() * f.angular;
      return;
    case JointType::Floating:
      Eigen::Map<Vector3Tpl<Scalar>>(tau).noalias() = js.M.rotation * f.linear;
      Eigen::Map<Vector3Tpl<Scalar>>(tau + 3).noalias() =
          js.S.template bottomRightCorner<3, 3>().transpose() * f.angular;
      return;
  }
}

}  // namespace mcmotion
