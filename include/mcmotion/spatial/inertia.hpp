#pragma once
/// \file
/// \brief Spatial inertia of a rigid body: mass m, centre of mass c and rotational inertia Ic about
/// the centre of mass, all in the body frame. A sum of rigid-body inertias is again one (composite
/// rigid body), so the same type serves CRBA.

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <stdexcept>
#include <string>

#include "mcmotion/spatial/se3.hpp"

namespace mcmotion {

template <typename Scalar_>
struct InertiaTpl {
  using Scalar = Scalar_;
  using Vector3 = Vector3Tpl<Scalar>;
  using Matrix3 = Matrix3Tpl<Scalar>;
  using Matrix6 = Eigen::Matrix<Scalar, 6, 6>;
  using Motion = MotionTpl<Scalar>;
  using Force = ForceTpl<Scalar>;

  Scalar mass;
  Vector3 lever;    ///< c, centre of mass in the body frame
  Matrix3 inertia;  ///< Ic, rotational inertia about the centre of mass, body axes

  InertiaTpl() = default;
  InertiaTpl(const Scalar& m, const Vector3& c, const Matrix3& Ic) : mass(m), lever(c), inertia(Ic) {}
  static InertiaTpl Zero() { return InertiaTpl(Scalar(0), Vector3::Zero(), Matrix3::Zero()); }

  /// \brief Momentum I * v (Featherstone eq. 2.63 in our (linear, angular) ordering).
  MCMOTION_INLINE Force operator*(const Motion& v) const {
    const Vector3 f = mass * (v.linear - lever.cross(v.angular));
    return Force(f, inertia * v.angular + lever.cross(f));
  }

  /// \brief Composite inertia of two bodies expressed in the same frame.
  MCMOTION_INLINE InertiaTpl operator+(const InertiaTpl& o) const {
    const Scalar m = mass + o.mass;
    if (scalar_value(m) == 0.0) return InertiaTpl(m, Vector3::Zero(), inertia + o.inertia);
    const Vector3 c = (mass * lever + o.mass * o.lever) / m;
    const Vector3 d1 = lever - c, d2 = o.lever - c;
    return InertiaTpl(m, c, inertia + o.inertia + parallel_axis(mass, d1) + parallel_axis(o.mass, d2));
  }
  InertiaTpl& operator+=(const InertiaTpl& o) { return *this = *this + o; }

  /// \brief Inertia of a body expressed in frame b, moved to frame a by a_T_b.
  static InertiaTpl transformed(const SE3Tpl<Scalar>& a_T_b, const InertiaTpl& I) {
    return InertiaTpl(I.mass, a_T_b.act(I.lever), a_T_b.rotation * I.inertia * a_T_b.rotation.transpose());
  }

  /// \brief m (|d|^2 1 - d d^T): the parallel-axis term.
  static Matrix3 parallel_axis(const Scalar& m, const Vector3& d) {
    return m * (d.squaredNorm() * Matrix3::Identity() - d * d.transpose());
  }

  /// \brief 6x6 matrix [[m 1, -m [c]x], [m [c]x, Ic - m [c]x^2]].
  Matrix6 matrix() const {
    const Matrix3 C = skew(lever);
    Matrix6 M;
    M << mass * Matrix3::Identity(), -mass * C, mass * C, inertia - mass * C * C;
    return M;
  }

  /// \brief Kinetic energy 1/2 v^T I v.
  Scalar kinetic_energy(const Motion& v) const { return Scalar(0.5) * ((*this) * v).dot(v); }

  template <typename NewScalar>
  InertiaTpl<NewScalar> cast() const {
    return InertiaTpl<NewScalar>(NewScalar(mass), lever.template cast<NewScalar>(), inertia.template cast<NewScalar>());
  }
};

using Inertia = InertiaTpl<double>;

/// \brief Throws unless (m, Ic) is physical: m >= 0 and finite, Ic symmetric with nonnegative principal
/// moments satisfying the triangle inequality. A point mass (Ic = 0) is allowed; `what` names the body.
inline void check_inertia(const Inertia& I, const std::string& what) {
  if (!std::isfinite(I.mass) || !I.lever.allFinite() || !I.inertia.allFinite())
    throw std::invalid_argument(what + ": inertia has a non-finite entry");
  if (I.mass < 0.0) throw std::invalid_argument(what + ": negative mass " + std::to_string(I.mass));
  const double scale = std::max(1.0, I.inertia.cwiseAbs().maxCoeff());
  if ((I.inertia - I.inertia.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale)
    throw std::invalid_argument(what + ": rotational inertia is not symmetric");
  const Eigen::Vector3d e = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I.inertia).eigenvalues();
  const double tol = 1e-12 * scale;
  if (e.minCoeff() < -tol)
    throw std::invalid_argument(what + ": rotational inertia is not positive definite (smallest principal moment " +
                                std::to_string(e.minCoeff()) + ")");
  if (e[0] + e[1] < e[2] - tol)
    throw std::invalid_argument(what + ": principal moments violate the triangle inequality");
  if (I.mass == 0.0 && e.maxCoeff() > tol) throw std::invalid_argument(what + ": rotational inertia without mass");
}

}  // namespace mcmotion
