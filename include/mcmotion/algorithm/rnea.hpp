#pragma once
/// \file
/// \brief Recursive Newton-Euler inverse dynamics, tau = M(q) a + C(q, v) + G(q) - J^T f_ext
/// (RBDA Table 5.1), in body frames; gravity enters as the base acceleration a_0 = -g.

#include <vector>

#include "mcmotion/algorithm/check.hpp"

namespace mcmotion {

namespace detail {
template <typename Scalar>
inline const typename DataTpl<Scalar>::VectorX& rnea_impl(const ModelTpl<Scalar>& model, DataTpl<Scalar>& data,
                                                          const Scalar* q, const Scalar* v, const Scalar* a,
                                                          const std::vector<ForceTpl<Scalar>>* fext,
                                                          bool with_jacobians = false) {
  const int nb = model.nbodies();
  data.v[0].setZero();
  data.a_gf[0] = -model.gravity();
  for (int i = 1; i < nb; ++i) {
    const auto& jm = model.joint(i);
    auto& js = data.joints[i];
    const int iv = jm.idx_v;
    const int p = model.parent(i);
    const auto& I = model.inertia(i);
    joint_calc(jm, q + iv, v + iv, js);
    compose_joint_placement(model.joint_placement(i), model.placement_is_translation(i), js.M, data.liMi[i]);
    if (with_jacobians) {  // as compute_joint_jacobians, sharing this pass's joint calc
      data.oMi[i] = p > 0 ? data.oMi[p] * data.liMi[i] : data.liMi[i];
      for (int k = 0; k < jm.nv; ++k) data.J.col(iv + k) = data.oMi[i].act(MotionTpl<Scalar>(js.S.col(k))).toVector();
    }
    data.v[i] = data.liMi[i].actInv(data.v[p]) + js.vJ;
    data.a_gf[i] = data.liMi[i].actInv(data.a_gf[p]) + joint_motion(jm, js, a + iv) + js.cJ +
                   velocity_product(jm, data.v[i], js.vJ);
    data.f[i] = I * data.a_gf[i] + data.v[i].cross(I * data.v[i]);
    if (fext) data.f[i] -= (*fext)[i];
  }
  for (int i = nb - 1; i > 0; --i) {
    const auto& jm = model.joint(i);
    const int p = model.parent(i);
    joint_force_projection(jm, data.joints[i], data.f[i], data.tau.data() + jm.idx_v);
    if (p > 0) data.f[p] += data.liMi[i].act(data.f[i]);
  }
  return data.tau;
}
}  // namespace detail

/// \brief Inverse dynamics tau = M a + C v + G, into data.tau (also fills data.liMi, data.v, data.a_gf,
/// data.f, data.joints).
template <typename Scalar>
inline const typename DataTpl<Scalar>::VectorX& rnea(const ModelTpl<Scalar>& model, DataTpl<Scalar>& data,
                                                     const ConstVectorRef<Scalar>& q, const ConstVectorRef<Scalar>& v,
                                                     const ConstVectorRef<Scalar>& a) {
  detail::check_data(model, data, "rnea");
  detail::check_size<Scalar>(q, model.nv(), "rnea", "q");
  detail::check_size<Scalar>(v, model.nv(), "rnea", "v");
  detail::check_size<Scalar>(a, model.nv(), "rnea", "a");
  return detail::rnea_impl<Scalar>(model, data, q.data(), v.data(), a.data(), nullptr);
}

/// \brief Inverse dynamics with external forces: tau = M a + C v + G - sum_i J_i^T f_ext[i].
/// \param fext one force per body (size nbodies, entry 0 ignored), applied to the body and expressed in
///        the body frame (moment about the body origin).
template <typename Scalar>
inline const typename DataTpl<Scalar>::VectorX& rnea(const ModelTpl<Scalar>& model, DataTpl<Scalar>& data,
                                                     const ConstVectorRef<Scalar>& q, const ConstVectorRef<Scalar>& v,
                                                     const ConstVectorRef<Scalar>& a,
                                                     const std::vector<ForceTpl<Scalar>>& fext) {
  detail::check_data(model, data, "rnea");
  detail::check_size<Scalar>(q, model.nv(), "rnea", "q");
  detail::check_size<Scalar>(v, model.nv(), "rnea", "v");
  detail::check_size<Scalar>(a, model.nv(), "rnea", "a");
  if (static_cast<int>(fext.size()) != model.nbodies())
    throw std::invalid_argument("rnea: fext has " + std::to_string(fext.size()) +
                                " entries, expected nbodies = " + std::to_string(model.nbodies()));
  return detail::rnea_impl<Scalar>(model, data, q.data(), v.data(), a.data(), &fext);
}

/// \brief rnea(q, v, a) that also fills data.oMi and data.J as compute_joint_jacobians(q) would, in the
/// same pass (what the force distribution needs).
template <typename Scalar>
inline const typename DataTpl<Scalar>::VectorX& rnea_and_jacobians(const ModelTpl<Scalar>& model, DataTpl<Scalar>& data,
                                                                   const ConstVectorRef<Scalar>& q,
                                                                   const ConstVectorRef<Scalar>& v,
                                                                   const ConstVectorRef<Scalar>& a) {
  detail::check_data(model, data, "rnea_and_jacobians");
  detail::check_size<Scalar>(q, model.nv(), "rnea_and_jacobians", "q");
  detail::check_size<Scalar>(v, model.nv(), "rnea_and_jacobians", "v");
  detail::check_size<Scalar>(a, model.nv(), "rnea_and_jacobians", "a");
  return detail::rnea_impl<Scalar>(model, data, q.data(), v.data(), a.data(), nullptr, true);
}

/// \brief Nonlinear effects C(q, v) + G(q) into data.nle.
template <typename Scalar>
inline const typename DataTpl<Scalar>::VectorX& nonlinear_effects(const ModelTpl<Scalar>& model, DataTpl<Scalar>& data,
                                                                  const ConstVectorRef<Scalar>& q,
                                                                  const ConstVectorRef<Scalar>& v) {
  detail::check_data(model, data, "nonlinear_effects");
  detail::check_size<Scalar>(q, model.nv(), "nonlinear_effects", "q");
  detail::check_size<Scalar>(v, model.nv(), "nonlinear_effects", "v");
  data.nle = detail::rnea_impl<Scalar>(model, data, q.data(), v.data(), data.zero_v.data(), nullptr);
  return data.nle;
}

/// \brief Gravity torques G(q) into data.g.
template <typename Scalar>
inline const typename DataTpl<Scalar>::VectorX& compute_generalized_gravity(const ModelTpl<Scalar>& model,
                                                                            DataTpl<Scalar>& data,
                                                                            const ConstVectorRef<Scalar>& q) {
  detail::check_data(model, data, "compute_generalized_gravity");
  detail::check_size<Scalar>(q, model.nv(), "compute_generalized_gravity", "q");
  data.g = detail::rnea_impl<Scalar>(model, data, q.data(), data.zero_v.data(), data.zero_v.data(), nullptr);
  return data.g;
}

}  // namespace mcmotion
