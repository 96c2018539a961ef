#pragma once
/// \file
/// \brief Jet placements and joint Jacobian from a double pass and the world twists, without a Jet
/// kinematics pass (no Jet sin/cos or 3x3 products): with s_m = data.J.col(m) = (v_m, ω_m),
///   ∂(oMi)/∂q_m = (ω_m × R, v_m + ω_m × p)  when coordinate m supports body i,
///   ∂s_k/∂q_m = s_m × s_k                     when m ≺ k (rnea_derivatives.hpp for the order),
/// exact because every coordinate is a one-dof screw along s_m.

#include <array>

#include "mcmotion/algorithm/jacobian.hpp"
#include "mcmotion/math/jet.hpp"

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

}  // namespace mcmotion
