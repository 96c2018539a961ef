#pragma once
/// \file
/// \brief Friction cones and unilaterality (paper eq. 5) as constraint values >= 0, for the optimizer.
/// F is a contact-frame force (z = normal into the body).

#include <cmath>

#include "mcmotion/math/rotation.hpp"

namespace mcmotion {

/// \brief mu^2 F_n^2 - |F_t|^2 >= 0 (smooth; together with F_n > 0 it is the second-order cone).
template <typename Scalar>
inline Scalar friction_cone(const Vector3Tpl<Scalar>& F, const Scalar& mu) {
  return mu * mu * F[2] * F[2] - (F[0] * F[0] + F[1] * F[1]);
}

/// \brief mu F_n - sqrt(|F_t|^2 + delta^2) >= 0: the second-order cone, smoothed at its apex by delta > 0
/// (conservative by delta). Unlike friction_cone its gradient does not vanish when the force does, so an
/// optimizer's multipliers stay bounded when a contact point is nearly unloaded.
template <typename Scalar>
inline Scalar friction_cone_smooth(const Vector3Tpl<Scalar>& F, const Scalar& mu, const Scalar& delta) {
  using std::sqrt;
  return mu * F[2] - sqrt(F[0] * F[0] + F[1] * F[1] + delta * delta);
}

/// \brief F_n - epsilon >= 0 (no pulling, no take-off).
template <typename Scalar>
inline Scalar unilaterality(const Vector3Tpl<Scalar>& F, const Scalar& epsilon) {
  return F[2] - epsilon;
}

/// \brief Linearized cone: `sides` values mu' F_n - (cos th_k F_x + sin th_k F_y) >= 0, th_k = 2 pi k / sides.
/// With `inner` the pyramid is inscribed in the cone (mu' = mu cos(pi / sides)): conservative.
template <typename Scalar, typename Out>
inline void friction_pyramid(const Vector3Tpl<Scalar>& F, const Scalar& mu, int sides, bool inner, Out& out) {
  using std::cos;
  if (sides < 3) throw std::invalid_argument("friction_pyramid: at least 3 sides");
  const Scalar m = inner ? Scalar(mu * cos(M_PI / sides)) : mu;
  for (int k = 0; k < sides; ++k) {
    const double th = 2.0 * M_PI * k / sides;
    out[k] = m * F[2] - (Scalar(std::cos(th)) * F[0] + Scalar(std::sin(th)) * F[1]);
  }
}

}  // namespace mcmotion
