#pragma once
/// \file
/// \brief Joint and frame Jacobians (6 x nv, linear rows first).

#include "mcmotion/algorithm/kinematics.hpp"

namespace mcmotion {

/// \brief Placements and the world-frame motion subspace of every joint, into data.J
/// (column k = the world spatial velocity, at the world origin, produced by v_k = 1).
template <typename Scalar>
inline const typename DataTpl<Scalar>::Matrix6x& compute_joint_jacobians(const ModelTpl<Scalar>& model,
                                                                         DataTpl<Scalar>& data,
                                                                         const ConstVectorRef<Scalar>& q) {
  detail::check_data(model, data, "compute_joint_jacobians");
  detail::check_size<Scalar>(q, model.nv(), "compute_joint_jacobians", "q");
  for (int i = 1; i < model.nbodies(); ++i) {
    const auto& jm = model.joint(i);
    auto& js = data.joints[i];
    joint_calc(jm, q.data() + jm.idx_v, data.zero_v.data() + jm.idx_v, js);
    compose_joint_placement(model.joint_placement(i), model.placement_is_translation(i), js.M, data.liMi[i]);
    const int p = model.parent(i);
    data.oMi[i] = p > 0 ? data.oMi[p] * data.liMi[i] : data.liMi[i];
    for (int k = 0; k < jm.nv; ++k)
      data.J.col(jm.idx_v + k) = data.oMi[i].act(MotionTpl<Scalar>(js.S.col(k))).toVector();
  }
  return data.J;
}

/// \brief Jacobian of a frame, from data.J (after compute_joint_jacobians): J_rf such that
/// J_rf v = frame_velocity(..., rf). Columns of joints that do not support the frame are zero.
/// \param J output, 6 x nv.
template <typename Scalar, typename Derived>
inline void frame_jacobian(const ModelTpl<Scalar>& model, const DataTpl<Scalar>& data, int frame, ReferenceFrame rf,
                           const Eigen::MatrixBase<Derived>& J_) {
  detail::check_data(model, data, "frame_jacobian");
  detail::check_frame(model, frame, "frame_jacobian");
  auto& J = const_cast<Eigen::MatrixBase<Derived>&>(J_);
  if (J.rows() != 6 || J.cols() != model.nv())
    throw std::invalid_argument("frame_jacobian: output must be 6 x nv (got " + std::to_string(J.rows()) + " x " +
                                std::to_string(J.cols()) + ")");
  J.setZero();
  const auto& fr = model.frame(frame);
  const SE3Tpl<Scalar> oMf = data.oMi[fr.body] * fr.body_T_frame;
  for (int b = fr.body; b > 0; b = model.parent(b)) {
    const auto& jm = model.joint(b);
    for (int k = jm.idx_v; k < jm.idx_v + jm.nv; ++k) {
      const MotionTpl<Scalar> col(data.J.col(k));
      switch (rf) {
        case ReferenceFrame::World:
          J.col(k) = col.toVector();
          break;
        case ReferenceFrame::Local:
          J.col(k) = oMf.actInv(col).toVector();
          break;
        case ReferenceFrame::LocalWorldAligned:
          J.col(k).template head<3>() = col.linear + col.angular.cross(oMf.translation);
          J.col(k).template tail<3>() = col.angular;
          break;
      }
    }
  }
}

/// \brief compute_joint_jacobians then frame_jacobian; also fills data.oMf[frame].
template <typename Scalar, typename Derived>
inline void compute_frame_jacobian(const ModelTpl<Scalar>& model, DataTpl<Scalar>& data,
                                   const ConstVectorRef<Scalar>& q, int frame, ReferenceFrame rf,
                                   const Eigen::MatrixBase<Derived>& J) {
  detail::check_frame(model, frame, "compute_frame_jacobian");
  compute_joint_jacobians(model, data, q);
  data.oMf[frame] = data.oMi[model.frame(frame).body] * model.frame(frame).body_T_frame;
  frame_jacobian(model, data, frame, rf, J);
}

}  // namespace mcmotion
