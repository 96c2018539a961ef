#pragma once
/// \file
/// \brief Composite-rigid-body algorithm for the joint-space inertia matrix M(q) (RBDA Table 6.2).

#include "mcmotion/algorithm/check.hpp"

namespace mcmotion {

/// \brief M(q) into data.M (both triangles). Also fills data.liMi, data.joints, data.Ycrb.
template <typename Scalar>
inline const typename DataTpl<Scalar>::MatrixX& crba(const ModelTpl<Scalar>& model, DataTpl<Scalar>& data,
                                                     const ConstVectorRef<Scalar>& q) {
  using Force = ForceTpl<Scalar>;
  using Motion = MotionTpl<Scalar>;
  detail::check_data(model, data, "crba");
  detail::check_size<Scalar>(q, model.nv(), "crba", "q");
  const int nb = model.nbodies();
  for (int i = 1; i < nb; ++i) {
    const auto& jm = model.joint(i);
    joint_calc(jm, q.data() + jm.idx_v, data.zero_v.data() + jm.idx_v, data.joints[i]);
    compose_joint_placement(model.joint_placement(i), model.placement_is_translation(i), data.joints[i].M,
                            data.liMi[i]);
    data.Ycrb[i] = model.inertia(i);
  }
  typename JointStateTpl<Scalar>::Matrix6x F;
  for (int i = nb - 1; i > 0; --i) {
    const auto& ji = model.joint(i);
    const auto& Si = data.joints[i].S;
    F.resize(6, ji.nv);
    for (int k = 0; k < ji.nv; ++k) F.col(k) = (data.Ycrb[i] * Motion(Si.col(k))).toVector();
    data.M.block(ji.idx_v, ji.idx_v, ji.nv, ji.nv).noalias() = Si.transpose() * F;
    for (int j = i; model.parent(j) > 0;) {
      for (int k = 0; k < ji.nv; ++k) F.col(k) = data.liMi[j].act(Force(F.col(k))).toVector();
      j = model.parent(j);
      const auto& jj = model.joint(j);
      data.M.block(jj.idx_v, ji.idx_v, jj.nv, ji.nv).noalias() = data.joints[j].S.transpose() * F;
      data.M.block(ji.idx_v, jj.idx_v, ji.nv, jj.nv) = data.M.block(jj.idx_v, ji.idx_v, jj.nv, ji.nv).transpose();
    }
    const int p = model.parent(i);
    if (p > 0) data.Ycrb[p] += InertiaTpl<Scalar>::transformed(data.liMi[i], data.Ycrb[i]);
  }
  return data.M;
}

}  // namespace mcmotion
