#pragma once
/// \file
/// \brief Placement, velocity and acceleration of any frame, read from a forward_kinematics pass. Every
/// function checks that `data` was built for `model` and the frame index (std::invalid_argument).

#include "mcmotion/algorithm/check.hpp"

namespace mcmotion {

/// \brief world_T_frame for every frame, into data.oMf (after forward_kinematics).
template <typename Scalar>
inline void update_frame_placements(const ModelTpl<Scalar>& model, DataTpl<Scalar>& data) {
  detail::check_data(model, data, "update_frame_placements");
  for (int f = 0; f < model.nframes(); ++f) {
    const auto& fr = model.frame(f);
    data.oMf[f] = data.oMi[fr.body] * fr.body_T_frame;
  }
}

/// \brief world_T_frame of one frame, stored in data.oMf[frame] (after forward_kinematics).
template <typename Scalar>
inline const SE3Tpl<Scalar>& frame_placement(const ModelTpl<Scalar>& model, DataTpl<Scalar>& data, int frame) {
  detail::check_data(model, data, "frame_placement");
  detail::check_frame(model, frame, "frame_placement");
  const auto& fr = model.frame(frame);
  data.oMf[frame] = data.oMi[fr.body] * fr.body_T_frame;
  return data.oMf[frame];
}

namespace detail {
/// A body-frame motion of the frame's body, re-expressed for the frame in `rf`.
template <typename Scalar>
inline MotionTpl<Scalar> express_frame_motion(const ModelTpl<Scalar>& model, const DataTpl<Scalar>& data, int frame,
                                              const MotionTpl<Scalar>& body_motion, ReferenceFrame rf) {
  const auto& fr = model.frame(frame);
  const MotionTpl<Scalar> local = fr.body_T_frame.actInv(body_motion);
  if (rf == ReferenceFrame::Local) return local;
  const SE3Tpl<Scalar> oMf = data.oMi[fr.body] * fr.body_T_frame;
  if (rf == ReferenceFrame::World) return oMf.act(local);
  return MotionTpl<Scalar>(oMf.rotation * local.linear, oMf.rotation * local.angular);
}
}  // namespace detail

/// \brief Spatial velocity of a frame (after forward_kinematics(q, v)). LocalWorldAligned gives the
/// velocity of the frame origin and the angular velocity, in world axes.
template <typename Scalar>
inline MotionTpl<Scalar> frame_velocity(const ModelTpl<Scalar>& model, const DataTpl<Scalar>& data, int frame,
                                        ReferenceFrame rf = ReferenceFrame::Local) {
  detail::check_data(model, data, "frame_velocity");
  detail::check_frame(model, frame, "frame_velocity");
  return detail::express_frame_motion(model, data, frame, data.v[model.frame(frame).body], rf);
}

/// \brief Spatial acceleration of a frame (after forward_kinematics(q, v, a)): the derivative of its
/// Local velocity coordinates, expressed in `rf` (for LocalWorldAligned use frame_classical_acceleration
/// to get the acceleration of the origin).
template <typename Scalar>
inline MotionTpl<Scalar> frame_acceleration(const ModelTpl<Scalar>& model, const DataTpl<Scalar>& data, int frame,
                                            ReferenceFrame rf = ReferenceFrame::Local) {
  detail::check_data(model, data, "frame_acceleration");
  detail::check_frame(model, frame, "frame_acceleration");
  return detail::express_frame_motion(model, data, frame, data.a[model.frame(frame).body], rf);
}

namespace detail {
/// d/dt (J_rf v) from a body-frame spatial acceleration `acc` of the frame's body.
template <typename Scalar>
inline MotionTpl<Scalar> frame_velocity_derivative(const ModelTpl<Scalar>& model, const DataTpl<Scalar>& data,
                                                   int frame, const MotionTpl<Scalar>& acc, ReferenceFrame rf) {
  const auto& fr = model.frame(frame);
  const MotionTpl<Scalar> a_local = fr.body_T_frame.actInv(acc);
  if (rf == ReferenceFrame::Local) return a_local;
  const SE3Tpl<Scalar> oMf = data.oMi[fr.body] * fr.body_T_frame;
  if (rf == ReferenceFrame::World) return oMf.act(a_local);  // d/dt(X v) = X a, since Xdot v = X (v x v) = 0
  const MotionTpl<Scalar> v_local = fr.body_T_frame.actInv(data.v[fr.body]);
  return MotionTpl<Scalar>(oMf.rotation * (a_local.linear + v_local.angular.cross(v_local.linear)),
                           oMf.rotation * a_local.angular);
}
}  // namespace detail

/// \brief Classical acceleration of the frame origin and angular acceleration, expressed in `rf`
/// (Local or LocalWorldAligned) after forward_kinematics(q, v, a).
template <typename Scalar>
inline MotionTpl<Scalar> frame_classical_acceleration(const ModelTpl<Scalar>& model, const DataTpl<Scalar>& data,
                                                      int frame,
                                                      ReferenceFrame rf = ReferenceFrame::LocalWorldAligned) {
  detail::check_data(model, data, "frame_classical_acceleration");
  detail::check_frame(model, frame, "frame_classical_acceleration");
  const auto& fr = model.frame(frame);
  const MotionTpl<Scalar> lwa =
      detail::frame_velocity_derivative(model, data, frame, data.a[fr.body], ReferenceFrame::LocalWorldAligned);
  if (rf != ReferenceFrame::Local) return lwa;
  const Matrix3Tpl<Scalar> Rt = (data.oMi[fr.body].rotation * fr.body_T_frame.rotation).transpose();
  return MotionTpl<Scalar>(Rt * lwa.linear, Rt * lwa.angular);
}

/// \brief J-dot v of a frame in `rf`: d/dt(J_rf(q) v) at qdd = 0, so that
/// d/dt(J_rf v) = J_rf a + frame_jdot_v. Needs forward_kinematics(q, v) (reads data.a_drift).
template <typename Scalar>
inline MotionTpl<Scalar> frame_jdot_v(const ModelTpl<Scalar>& model, const DataTpl<Scalar>& data, int frame,
                                      ReferenceFrame rf = ReferenceFrame::Local) {
  detail::check_data(model, data, "frame_jdot_v");
  detail::check_frame(model, frame, "frame_jdot_v");
  return detail::frame_velocity_derivative(model, data, frame, data.a_drift[model.frame(frame).body], rf);
}

}  // namespace mcmotion
