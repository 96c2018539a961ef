#pragma once
/// \file
/// \brief Centre of mass of the whole model, its velocity and its Jacobian (world frame).

#include "mcmotion/algorithm/jacobian.hpp"

namespace mcmotion {

namespace detail {
/// Subtree masses and world centres of mass from data.oMi (bodies are numbered depth-first).
template <typename Scalar>
inline void subtree_centers_of_mass(const ModelTpl<Scalar>& model, DataTpl<Scalar>& data) {
  const int nb = model.nbodies();
  for (int i = 0; i < nb; ++i) {
    const auto& I = model.inertia(i);
    data.mass_subtree[i] = I.mass;
    data.ocom_subtree[i] = I.mass * data.oMi[i].act(I.lever);
  }
  for (int i = nb - 1; i > 0; --i) {
    const int p = model.parent(i);
    data.mass_subtree[p] += data.mass_subtree[i];
    data.ocom_subtree[p] += data.ocom_subtree[i];
  }
  for (int i = 0; i < nb; ++i)
    if (scalar_value(data.mass_subtree[i]) > 0.0) data.ocom_subtree[i] /= data.mass_subtree[i];
  if (!(scalar_value(data.mass_subtree[0]) > 0.0)) throw std::invalid_argument("center_of_mass: the model has no mass");
  data.com = data.ocom_subtree[0];
}
}  // namespace detail

/// \brief Centre of mass into data.com (also data.oMi, data.mass_subtree, data.ocom_subtree).
template <typename Scalar>
inline const Vector3Tpl<Scalar>& center_of_mass(const ModelTpl<Scalar>& model, DataTpl<Scalar>& data,
                                                const ConstVectorRef<Scalar>& q) {
  forward_kinematics(model, data, q);
  detail::subtree_centers_of_mass(model, data);
  return data.com;
}

/// \brief Centre of mass and its velocity (data.com, data.vcom).
template <typename Scalar>
inline const Vector3Tpl<Scalar>& center_of_mass(const ModelTpl<Scalar>& model, DataTpl<Scalar>& data,
                                                const ConstVectorRef<Scalar>& q, const ConstVectorRef<Scalar>& v) {
  forward_kinematics(model, data, q, v);
  detail::subtree_centers_of_mass(model, data);
  data.vcom.setZero();
  for (int i = 1; i < model.nbodies(); ++i) {
    const auto& I = model.inertia(i);
    data.vcom += I.mass * (data.oMi[i].rotation * (data.v[i].linear + data.v[i].angular.cross(I.lever)));
  }
  data.vcom /= data.mass_subtree[0];
  return data.com;
}

/// \brief Jacobian of the centre of mass (3 x nv) into data.Jcom; also data.com and data.J.
/// Column k = (m_subtree / m) * velocity of the subtree's centre of mass produced by v_k = 1.
template <typename Scalar>
inline const typename DataTpl<Scalar>::Matrix3x& jacobian_center_of_mass(const ModelTpl<Scalar>& model,
                                                                         DataTpl<Scalar>& data,
                                                                         const ConstVectorRef<Scalar>& q) {
  compute_joint_jacobians(model, data, q);
  detail::subtree_centers_of_mass(model, data);
  const Scalar inv_mass = Scalar(1) / data.mass_subtree[0];
  for (int i = 1; i < model.nbodies(); ++i) {
    const auto& jm = model.joint(i);
    const Scalar w = data.mass_subtree[i] * inv_mass;
    for (int k = jm.idx_v; k < jm.idx_v + jm.nv; ++k) {
      const Vector3Tpl<Scalar> lin = data.J.col(k).template head<3>(), ang = data.J.col(k).template tail<3>();
      data.Jcom.col(k) = w * (lin + ang.cross(data.ocom_subtree[i]));
    }
  }
  return data.Jcom;
}

}  // namespace mcmotion
