#pragma once
/// \file
/// \brief DataTpl: every per-call buffer of the algorithms, sized once from a Model. Algorithms write
/// here and never allocate. Use one Data per thread.
///
/// Body quantities are in the body's own frame unless their name starts with `o` (world frame).

#include <Eigen/Core>
#include <vector>

#include "mcmotion/multibody/model.hpp"

namespace mcmotion {

template <typename Scalar_>
struct DataTpl {
  using Scalar = Scalar_;
  using VectorX = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using MatrixX = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using Matrix6x = Eigen::Matrix<Scalar, 6, Eigen::Dynamic>;
  using Matrix3x = Eigen::Matrix<Scalar, 3, Eigen::Dynamic>;
  using Vector3 = Vector3Tpl<Scalar>;
  using SE3 = SE3Tpl<Scalar>;
  using Motion = MotionTpl<Scalar>;
  using Force = ForceTpl<Scalar>;
  using Inertia = InertiaTpl<Scalar>;

  explicit DataTpl(const ModelTpl<Scalar>& model)
      : nv(model.nv()), joints(model.nbodies()), liMi(model.nbodies(), SE3::Identity()),
        oMi(model.nbodies(), SE3::Identity()), v(model.nbodies(), Motion::Zero()), a(model.nbodies(), Motion::Zero()),
        a_drift(model.nbodies(), Motion::Zero()), a_gf(model.nbodies(), Motion::Zero()),
        f(model.nbodies(), Force::Zero()), Ycrb(model.nbodies(), Inertia::Zero()),
        oMf(model.nframes(), SE3::Identity()), tau(VectorX::Zero(model.nv())), nle(VectorX::Zero(model.nv())),
        g(VectorX::Zero(model.nv())), M(MatrixX::Zero(model.nv(), model.nv())), J(Matrix6x::Zero(6, model.nv())),
        mass_subtree(model.nbodies(), Scalar(0)), ocom_subtree(model.nbodies(), Vector3::Zero()), com(Vector3::Zero()),
        vcom(Vector3::Zero()), Jcom(Matrix3x::Zero(3, model.nv())), zero_v(VectorX::Zero(model.nv())) {}

  int nv;
  std::vector<JointStateTpl<Scalar>> joints;  ///< X_J, S, vJ, cJ of each joint
  std::vector<SE3> liMi;                      ///< parent_T_body
  std::vector<SE3> oMi;                       ///< world_T_body
  std::vector<Motion> v;                      ///< body spatial velocities
  std::vector<Motion> a;                      ///< body spatial accelerations (without gravity)
  std::vector<Motion> a_drift;                ///< accelerations for qdd = 0 (J-dot v of each body)
  std::vector<Motion> a_gf;                   ///< accelerations minus gravity, used by RNEA
  std::vector<Force> f;                       ///< RNEA: net force transmitted by each joint
  std::vector<Inertia> Ycrb;                  ///< composite rigid-body inertias (CRBA)
  std::vector<SE3> oMf;                       ///< world_T_frame of every frame
  VectorX tau;                                ///< RNEA output
  VectorX nle;                                ///< C(q, v) + G(q)
  VectorX g;                                  ///< G(q)
  MatrixX M;                                  ///< joint-space inertia (CRBA), both triangles
  Matrix6x J;                                 ///< joint Jacobian columns in the world frame
  std::vector<Scalar> mass_subtree;           ///< mass of each subtree
  std::vector<Vector3> ocom_subtree;          ///< centre of mass of each subtree, world frame
  Vector3 com, vcom;                          ///< centre of mass of the whole model and its velocity
  Matrix3x Jcom;                              ///< Jacobian of the centre of mass (3 x nv)
  VectorX zero_v;                             ///< a zero vector of size nv (never written)
};

using Data = DataTpl<double>;

}  // namespace mcmotion
