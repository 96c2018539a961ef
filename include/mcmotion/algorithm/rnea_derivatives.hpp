#pragma once
/// \file
/// \brief Analytic derivatives of inverse dynamics: ∂τ/∂q, ∂τ/∂q̇ and ∂τ/∂q̈ = M(q), in O(nv · depth)
/// after one world-frame pass (the approach of Carpentier & Mansard, RSS 2018; derivation in
/// docs/dynamics.md, "RNEA derivatives").
///
/// Every coordinate k is a one-dof screw with world twist s_k = data.J.col(k): an Euler-angle joint is
/// its chain of revolutes and a floating joint its three translations (parent axes) then revolutes, so
/// coordinate m precedes k (m ≼ k) when m's joint is an ancestor of k's, or the same joint and m ≤ k.
/// With V⁻_m, A⁻_m the world velocity and gravity-including acceleration just before coordinate m,
/// u_m = s_m × V⁻_m and w_m = −s_m × A⁻_m + u_m × V⁻_m, and for the subtree of each joint the world
/// composite inertia I^c, the force F^c = Σ (I A + V ×* I V) and
/// M^c = Σ (I [V×] − [V×*] I) − [H ×̄] (H = Σ I V; [H ×̄] u = u ×* H):
///   m ≼ k:  ∂τ_k/∂q_m = s_kᵀ (I^c_k w_m + M^c_k u_m),   ∂τ_k/∂q̇_m = −s_kᵀ (2 I^c_k u_m + M^c_k s_m),
///   m ≻ k:  ∂τ_k/∂q_m = s_kᵀ (s_m ×* F^c_m + I^c_m w_m + M^c_m u_m),
///           ∂τ_k/∂q̇_m = −s_kᵀ (2 I^c_m u_m + M^c_m s_m),
///   M_km = s_kᵀ I^c_{deeper} s_m, zero for unrelated coordinates.
///
/// The results and buffers live in RneaDerivativesTpl rather than in Data, so that the Data of Jet and
/// Taylor scalars stays small.

#include <vector>

#include "mcmotion/algorithm/check.hpp"

namespace mcmotion {

/// \brief Results and world-frame buffers of compute_rnea_derivatives (one per thread).
template <typename Scalar>
struct RneaDerivativesTpl {
  using MatrixX = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using VectorX = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using Matrix6 = Eigen::Matrix<Scalar, 6, 6>;
  using Motion = MotionTpl<Scalar>;
  using Force = ForceTpl<Scalar>;

  explicit RneaDerivativesTpl(const ModelTpl<Scalar>& model)
      : nv(model.nv()), dtau_dq(MatrixX::Zero(nv, nv)), dtau_dv(MatrixX::Zero(nv, nv)), M(MatrixX::Zero(nv, nv)),
        tau(VectorX::Zero(nv)), V(model.nbodies(), Motion::Zero()), A(model.nbodies(), Motion::Zero()),
        Ic(model.nbodies(), Matrix6::Zero()), Mc(model.nbodies(), Matrix6::Zero()), Fc(model.nbodies(), Force::Zero()),
        s(nv, Motion::Zero()), u(nv, Motion::Zero()), w(nv, Motion::Zero()) {}

  int nv;
  MatrixX dtau_dq;  ///< ∂τ/∂q
  MatrixX dtau_dv;  ///< ∂τ/∂q̇
  MatrixX M;        ///< ∂τ/∂q̈, the joint-space inertia
  VectorX tau;      ///< τ from the same world-frame pass (equals rnea up to rounding)
  // World frame, about the origin: body velocity V, acceleration A (gravity included, a_0 = −g),
  // subtree composites I^c, M^c, F^c; per coordinate s, u, w.
  std::vector<Motion> V, A;
  std::vector<Matrix6> Ic, Mc;
  std::vector<Force> Fc;
  std::vector<Motion> s, u, w;
};

namespace detail {
/// [h ×̄] as a matrix on motions u = (v, ω): u ×* h = (ω × f, v × f + ω × n) for h = (f, n).
template <typename Scalar>
inline Eigen::Matrix<Scalar, 6, 6> force_bar_matrix(const ForceTpl<Scalar>& h) {
  Eigen::Matrix<Scalar, 6, 6> B;
  const Matrix3Tpl<Scalar> F = skew(h.linear), N = skew(h.angular);
  B << Matrix3Tpl<Scalar>::Zero(), -F, -F, -N;
  return B;
}
template <typename Scalar>
inline Scalar dot6(const Eigen::Matrix<Scalar, 6, 1>& a, const MotionTpl<Scalar>& m) {
  return a.template head<3>().dot(m.linear) + a.template tail<3>().dot(m.angular);
}
}  // namespace detail

/// \brief ∂τ/∂q, ∂τ/∂q̇ and M = ∂τ/∂q̈ of τ = rnea(q, q̇, q̈) into `out`; also fills data.liMi, data.oMi,
/// data.joints and data.J as rnea_and_jacobians does (bitwise the same placements and Jacobian).
template <typename Scalar>
inline void compute_rnea_derivatives(const ModelTpl<Scalar>& model, DataTpl<Scalar>& data,
                                     const ConstVectorRef<Scalar>& q, const ConstVectorRef<Scalar>& v,
                                     const ConstVectorRef<Scalar>& a, RneaDerivativesTpl<Scalar>& out) {
  using Motion = MotionTpl<Scalar>;
  using Force = ForceTpl<Scalar>;
  using Vector6 = Eigen::Matrix<Scalar, 6, 1>;
  detail::check_data(model, data, "compute_rnea_derivatives");
  detail::check_size<Scalar>(q, model.nv(), "compute_rnea_derivatives", "q");
  detail::check_size<Scalar>(v, model.nv(), "compute_rnea_derivatives", "v");
  detail::check_size<Scalar>(a, model.nv(), "compute_rnea_derivatives", "a");
  if (out.nv != model.nv() || static_cast<int>(out.V.size()) != model.nbodies())
    throw std::invalid_argument("compute_rnea_derivatives: derivative data was built for another model");
  const int nb = model.nbodies();
  // Forward: placements, world twists, and the velocity/acceleration just before each coordinate.
  for (int i = 1; i < nb; ++i) {
    const auto& jm = model.joint(i);
    auto& js = data.joints[i];
    const int p = model.parent(i);
    joint_calc(jm, q.data() + jm.idx_v, v.data() + jm.idx_v, js);
    compose_joint_placement(model.joint_placement(i), model.placement_is_translation(i), js.M, data.liMi[i]);
    data.oMi[i] = p > 0 ? data.oMi[p] * data.liMi[i] : data.liMi[i];
    Motion Vp = p > 0 ? out.V[p] : Motion::Zero();
    Motion Ap = p > 0 ? out.A[p] : -model.gravity();
    for (int c = 0; c < jm.nv; ++c) {
      const int k = jm.idx_v + c;
      data.J.col(k) = data.oMi[i].act(Motion(js.S.col(c))).toVector();
      const Motion sk(data.J.col(k));
      out.s[k] = sk;
      out.u[k] = sk.cross(Vp);
      out.w[k] = out.u[k].cross(Vp) - sk.cross(Ap);
      Ap = Ap + sk * a[k] + Vp.cross(sk) * v[k];  // ṡ_k = V⁻_k × s_k
      Vp = Vp + sk * v[k];
    }
    out.V[i] = Vp;
    out.A[i] = Ap;
    const auto I = InertiaTpl<Scalar>::transformed(data.oMi[i], model.inertia(i)).matrix();
    const Force H(Vector6(I * Vp.toVector()));
    out.Ic[i] = I;
    out.Mc[i] = I * Vp.motionCrossMatrix() - Vp.forceCrossMatrix() * I - detail::force_bar_matrix(H);
    out.Fc[i] = Force(Vector6(I * Ap.toVector())) + Vp.cross(H);
  }
  // Backward: subtree composites.
  for (int i = nb - 1; i > 0; --i) {
    const int p = model.parent(i);
    if (p <= 0) continue;
    out.Ic[p] += out.Ic[i];
    out.Mc[p] += out.Mc[i];
    out.Fc[p] += out.Fc[i];
  }
  out.dtau_dq.setZero();
  out.dtau_dv.setZero();
  out.M.setZero();
  for (int i = 1; i < nb; ++i) {
    const auto& jm = model.joint(i);
    for (int c = 0; c < jm.nv; ++c) {
      const int k = jm.idx_v + c;
      const Motion& sk = out.s[k];
      out.tau[k] = sk.toVector().dot(out.Fc[i].toVector());
      const Vector6 ak = out.Ic[i] * sk.toVector();              // I^c_k s_k (I^c symmetric)
      const Vector6 bk = out.Mc[i].transpose() * sk.toVector();  // M^cᵀ_k s_k
      // Coordinate k against itself, and its subtree's effect on every coordinate m ≺ k.
      const Vector6 Yk =
          sk.cross(out.Fc[i]).toVector() + out.Ic[i] * out.w[k].toVector() + out.Mc[i] * out.u[k].toVector();
      const Vector6 Zk = -(Scalar(2) * (out.Ic[i] * out.u[k].toVector()) + out.Mc[i] * sk.toVector());
      auto pair = [&](int m) {  // m ≼ k
        out.dtau_dq(k, m) = detail::dot6(ak, out.w[m]) + detail::dot6(bk, out.u[m]);
        out.dtau_dv(k, m) = Scalar(-2) * detail::dot6(ak, out.u[m]) - detail::dot6(bk, out.s[m]);
        out.M(k, m) = detail::dot6(ak, out.s[m]);
        if (m == k) return;
        out.dtau_dq(m, k) = detail::dot6(Yk, out.s[m]);
        out.dtau_dv(m, k) = detail::dot6(Zk, out.s[m]);
        out.M(m, k) = out.M(k, m);
      };
      for (int m = jm.idx_v; m <= k; ++m) pair(m);
      for (int j = model.parent(i); j > 0; j = model.parent(j))
        for (int m = model.joint(j).idx_v; m < model.joint(j).idx_v + model.joint(j).nv; ++m) pair(m);
    }
  }
}

using RneaDerivatives = RneaDerivativesTpl<double>;

}  // namespace mcmotion
