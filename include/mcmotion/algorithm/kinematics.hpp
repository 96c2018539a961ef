#pragma once
/// \file
/// \brief Forward kinematics at position, velocity and acceleration level (RBDA §4.?, eq. 3.x):
///   v_i = X_i<-p v_p + vJ,   a_i = X_i<-p a_p + S qdd + cJ + v_i x vJ.
/// a_i is the time derivative of the body-frame coordinates of v_i.

#include "mcmotion/algorithm/check.hpp"

namespace mcmotion {

/// \brief Placements: data.liMi, data.oMi (and data.joints[i].M).
template <typename Scalar>
inline void forward_kinematics(const ModelTpl<Scalar>& model, DataTpl<Scalar>& data, const ConstVectorRef<Scalar>& q) {
  detail::check_data(model, data, "forward_kinematics");
  detail::check_size<Scalar>(q, model.nv(), "forward_kinematics", "q");
  for (int i = 1; i < model.nbodies(); ++i) {
    const auto& jm = model.joint(i);
    data.joints[i].M = joint_transform(jm, q.data() + jm.idx_v);
    compose_joint_placement(model.joint_placement(i), model.placement_is_translation(i), data.joints[i].M,
                            data.liMi[i]);
    const int p = model.parent(i);
    data.oMi[i] = p > 0 ? data.oMi[p] * data.liMi[i] : data.liMi[i];
  }
}

namespace detail {
template <typename Scalar, bool WithAcceleration>
inline void forward_kinematics_impl(const ModelTpl<Scalar>& model, DataTpl<Scalar>& data, const Scalar* q,
                                    const Scalar* v, const Scalar* a) {
  for (int i = 1; i < model.nbodies(); ++i) {
    const auto& jm = model.joint(i);
    auto& js = data.joints[i];
    joint_calc(jm, q + jm.idx_v, v + jm.idx_v, js);
    compose_joint_placement(model.joint_placement(i), model.placement_is_translation(i), js.M, data.liMi[i]);
    const int p = model.parent(i);
    data.oMi[i] = p > 0 ? data.oMi[p] * data.liMi[i] : data.liMi[i];
    data.v[i] = data.liMi[i].actInv(data.v[p]) + js.vJ;
    const MotionTpl<Scalar> bias = js.cJ + velocity_product(jm, data.v[i], js.vJ);
    data.a_drift[i] = data.liMi[i].actInv(data.a_drift[p]) + bias;
    if (WithAcceleration) data.a[i] = data.liMi[i].actInv(data.a[p]) + joint_motion(jm, js, a + jm.idx_v) + bias;
  }
}
}  // namespace detail

/// \brief Placements and velocities: also data.v, data.joints (S, vJ, cJ) and data.a_drift.
template <typename Scalar>
inline void forward_kinematics(const ModelTpl<Scalar>& model, DataTpl<Scalar>& data, const ConstVectorRef<Scalar>& q,
                               const ConstVectorRef<Scalar>& v) {
  detail::check_data(model, data, "forward_kinematics");
  detail::check_size<Scalar>(q, model.nv(), "forward_kinematics", "q");
  detail::check_size<Scalar>(v, model.nv(), "forward_kinematics", "v");
  detail::forward_kinematics_impl<Scalar, false>(model, data, q.data(), v.data(), nullptr);
}

/// \brief Placements, velocities and accelerations: also data.a.
template <typename Scalar>
inline void forward_kinematics(const ModelTpl<Scalar>& model, DataTpl<Scalar>& data, const ConstVectorRef<Scalar>& q,
                               const ConstVectorRef<Scalar>& v, const ConstVectorRef<Scalar>& a) {
  detail::check_data(model, data, "forward_kinematics");
  detail::check_size<Scalar>(q, model.nv(), "forward_kinematics", "q");
  detail::check_size<Scalar>(v, model.nv(), "forward_kinematics", "v");
  detail::check_size<Scalar>(a, model.nv(), "forward_kinematics", "a");
  detail::forward_kinematics_impl<Scalar, true>(model, data, q.data(), v.data(), a.data());
}

}  // namespace mcmotion
