#pragma once
/// \file
/// \brief Jet placements and joint Jacobian from a double pass and the world twists, without a Jet
/// kinematics pass (no Jet sin/cos or 3x3 products): with s_m = data.J.col(m) = (v_m, ω_m),
///   ∂(oMi)/∂q_m = (ω_m × R, v_m + ω_m × p)  when coordinate m supports body i,
///   ∂s_k/∂q_m = s_m × s_k                     when m ≺ k (rnea_derivatives.hpp for the order),
/// exact because every coordinate is a one-dof screw along s_m. Second order, for coordinates a ≼ b (a nearer
/// the root; ∂s_b/∂q_a = s_a × s_b and the Jacobi identity):
///   ∂²R/∂q_a∂q_b = ω_a × (ω_b × R),  ∂²p/∂q_a∂q_b = ω_a × (ω_b × p + v_b)   when both support body i,
///   ∂²s_k/∂q_a∂q_b = s_a × (s_b × s_k)                                       when both precede k.

#include <array>

#include "mcmotion/algorithm/jacobian.hpp"
#include "mcmotion/math/jet.hpp"
#include "mcmotion/math/taylor.hpp"

namespace mcmotion {

namespace detail {
/// Whether coordinate m strictly precedes coordinate k on k's path to the root.
template <typename Scalar>
inline bool coordinate_precedes(const ModelTpl<Scalar>& model, int m, int k) {
  const int bm = model.coordinate_body(m), bk = model.coordinate_body(k);
  return bm == bk ? m < k : model.in_subtree(bm, bk);
}
}  // namespace detail

/// \brief dj.oMi and dj.J as Jets: values from `data` (after compute_joint_jacobians or rnea_and_jacobians
/// at q), derivative part d along coordinate `coordinate[d]` (−1: none). Equals compute_joint_jacobians
/// on Jets seeded the same way, to rounding.
template <int N>
inline void seed_joint_jacobians(const Model& model, const Data& data, const std::array<int, N>& coordinate,
                                 DataTpl<ceres::Jet<double, N>>& dj) {
  using Jet = ceres::Jet<double, N>;
  if (dj.nv != model.nv() || static_cast<int>(dj.oMi.size()) != model.nbodies())
    throw std::invalid_argument("seed_joint_jacobians: Jet data was built for another model");
  for (int d = 0; d < N; ++d)
    if (coordinate[d] < -1 || coordinate[d] >= model.nv())
      throw std::invalid_argument("seed_joint_jacobians: coordinate " + std::to_string(coordinate[d]) +
                                  " out of range");
  for (int b = 1; b < model.nbodies(); ++b) {
    const Eigen::Matrix3d& R = data.oMi[b].rotation;
    const Eigen::Vector3d& p = data.oMi[b].translation;
    auto& out = dj.oMi[b];
    for (int c = 0; c < 3; ++c) {
      out.translation[c] = Jet(p[c]);
      for (int r = 0; r < 3; ++r) out.rotation(r, c) = Jet(R(r, c));
    }
    for (int d = 0; d < N; ++d) {
      const int m = coordinate[d];
      if (m < 0 || !model.in_subtree(model.coordinate_body(m), b)) continue;
      const Eigen::Vector3d v = data.J.col(m).head<3>(), w = data.J.col(m).tail<3>();
      const Eigen::Matrix3d dR = skew(w) * R;
      const Eigen::Vector3d dp = v + w.cross(p);
      for (int c = 0; c < 3; ++c) {
        out.translation[c].v[d] = dp[c];
        for (int r = 0; r < 3; ++r) out.rotation(r, c).v[d] = dR(r, c);
      }
    }
  }
  for (int k = 0; k < model.nv(); ++k) {
    const MotionTpl<double> sk(data.J.col(k));
    for (int r = 0; r < 6; ++r) dj.J(r, k) = Jet(data.J(r, k));
    for (int d = 0; d < N; ++d) {
      const int m = coordinate[d];
      if (m < 0 || !detail::coordinate_precedes(model, m, k)) continue;
      const Eigen::Matrix<double, 6, 1> ds = MotionTpl<double>(data.J.col(m)).cross(sk).toVector();
      for (int r = 0; r < 6; ++r) dj.J(r, k).v[d] = ds[r];
    }
  }
}

/// \brief The same to second order, as Taylor<Jet, 1> (the exact Hessian's scalar): c[0] the value with
/// its derivative d along `inner[d]`, c[1] the derivative along `outer` (−1: none) with its derivatives
/// along `inner`. Equals compute_joint_jacobians on Taylor-Jets seeded the same way, to rounding.
template <int N>
inline void seed_joint_jacobians_second_order(const Model& model, const Data& data, int outer,
                                              const std::array<int, N>& inner,
                                              DataTpl<Taylor<ceres::Jet<double, N>, 1>>& dh) {
  using Jet = ceres::Jet<double, N>;
  using H = Taylor<Jet, 1>;
  using Vector3 = Eigen::Vector3d;
  if (dh.nv != model.nv() || static_cast<int>(dh.oMi.size()) != model.nbodies())
    throw std::invalid_argument("seed_joint_jacobians_second_order: data was built for another model");
  for (int d = -1; d < N; ++d) {
    const int m = d < 0 ? outer : inner[d];
    if (m < -1 || m >= model.nv())
      throw std::invalid_argument("seed_joint_jacobians_second_order: coordinate " + std::to_string(m) +
                                  " out of range");
  }
  auto v_of = [&](int m) -> Vector3 { return data.J.col(m).head<3>(); };
  auto w_of = [&](int m) -> Vector3 { return data.J.col(m).tail<3>(); };
  // (a, b) with a nearer the root (both on one path to the root)
  auto ordered = [&](int m1, int m2) {
    return detail::coordinate_precedes(model, m2, m1) ? std::pair<int, int>(m2, m1) : std::pair<int, int>(m1, m2);
  };
  for (int b = 1; b < model.nbodies(); ++b) {
    const Eigen::Matrix3d& R = data.oMi[b].rotation;
    const Vector3& p = data.oMi[b].translation;
    auto& out = dh.oMi[b];
    auto supports = [&](int m) { return m >= 0 && model.in_subtree(model.coordinate_body(m), b); };
    for (int c = 0; c < 3; ++c) {
      out.translation[c] = H(Jet(p[c]));
      for (int r = 0; r < 3; ++r) out.rotation(r, c) = H(Jet(R(r, c)));
    }
    auto first = [&](int m, Eigen::Matrix3d& dR, Vector3& dp) {
      dR = skew(w_of(m)) * R;
      dp = v_of(m) + w_of(m).cross(p);
    };
    Eigen::Matrix3d dR;
    Vector3 dp;
    const bool outer_moves = supports(outer);
    if (outer_moves) {
      first(outer, dR, dp);
      for (int c = 0; c < 3; ++c) {
        out.translation[c].c[1].a = dp[c];
        for (int r = 0; r < 3; ++r) out.rotation(r, c).c[1].a = dR(r, c);
      }
    }
    for (int d = 0; d < N; ++d) {
      const int m = inner[d];
      if (!supports(m)) continue;
      first(m, dR, dp);
      for (int c = 0; c < 3; ++c) {
        out.translation[c].c[0].v[d] = dp[c];
        for (int r = 0; r < 3; ++r) out.rotation(r, c).c[0].v[d] = dR(r, c);
      }
      if (!outer_moves) continue;
      const auto [ma, mb] = ordered(outer, m);
      const Eigen::Matrix3d d2R = skew(w_of(ma)) * (skew(w_of(mb)) * R);
      const Vector3 d2p = w_of(ma).cross(w_of(mb).cross(p) + v_of(mb));
      for (int c = 0; c < 3; ++c) {
        out.translation[c].c[1].v[d] = d2p[c];
        for (int r = 0; r < 3; ++r) out.rotation(r, c).c[1].v[d] = d2R(r, c);
      }
    }
  }
  for (int k = 0; k < model.nv(); ++k) {
    const MotionTpl<double> sk(data.J.col(k));
    auto precedes = [&](int m) { return m >= 0 && detail::coordinate_precedes(model, m, k); };
    for (int r = 0; r < 6; ++r) dh.J(r, k) = H(Jet(data.J(r, k)));
    const bool outer_moves = precedes(outer);
    if (outer_moves) {
      const Eigen::Matrix<double, 6, 1> ds = MotionTpl<double>(data.J.col(outer)).cross(sk).toVector();
      for (int r = 0; r < 6; ++r) dh.J(r, k).c[1].a = ds[r];
    }
    for (int d = 0; d < N; ++d) {
      const int m = inner[d];
      if (!precedes(m)) continue;
      const Eigen::Matrix<double, 6, 1> ds = MotionTpl<double>(data.J.col(m)).cross(sk).toVector();
      for (int r = 0; r < 6; ++r) dh.J(r, k).c[0].v[d] = ds[r];
      if (!outer_moves) continue;
      const auto [ma, mb] = ordered(outer, m);
      const Eigen::Matrix<double, 6, 1> d2s =
          MotionTpl<double>(data.J.col(ma)).cross(MotionTpl<double>(data.J.col(mb)).cross(sk)).toVector();
      for (int r = 0; r < 6; ++r) dh.J(r, k).c[1].v[d] = d2s[r];
    }
  }
}

}  // namespace mcmotion
