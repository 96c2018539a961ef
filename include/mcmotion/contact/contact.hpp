#pragma once
/// \file
/// \brief Contacts: a frame on a body carrying one or more point forces, and the environment frame it
/// must coincide with (paper §II-A).
///
/// Sign convention. F_i is the force that the **environment exerts on the body** at point i, expressed
/// in the contact frame, whose z axis is the contact normal pointing into the body: F_n = F_z > 0 pushes.
/// With J_i the world-aligned linear Jacobian of point i and A_i the world rotation of its contact frame,
/// the dynamics read  M q̈ + C + G = [Γ; 0] + Σ_i J_iᵀ A_i F_i,  i.e.  [Γ; 0] = D − Σ_i J_iᵀ A_i F_i.
/// The paper writes eq. 4 as [Γ; 0] = D + Jᵀ F: its F is the force the body exerts on the environment
/// (minus ours), so eqs. 6–8 hold with J^T F replaced by −Σ J_iᵀ A_i F_i (see docs/contact.md).

#include <string>
#include <vector>

#include "mcmotion/algorithm/check.hpp"
#include "mcmotion/math/rotation.hpp"
#include "mcmotion/multibody/data.hpp"
#include "mcmotion/multibody/model.hpp"

namespace mcmotion {

/// \brief One point force of a contact.
template <typename Scalar>
struct ContactPointTpl {
  Vector3Tpl<Scalar> offset = Vector3Tpl<Scalar>::Zero();  ///< position in the contact frame
  Scalar mu = Scalar(0.8);                                 ///< friction coefficient
  Scalar alpha = Scalar(1);                                ///< weight of the tangential components (eq. 8)

  template <typename NewScalar>
  ContactPointTpl<NewScalar> cast() const {
    return ContactPointTpl<NewScalar>{offset.template cast<NewScalar>(), NewScalar(mu), NewScalar(alpha)};
  }
};

/// \brief Which part of the contact frame's orientation must match the environment frame.
enum class OrientationMatch {
  None,    ///< position only
  Normal,  ///< z axes aligned (2 equations)
  Yaw,     ///< z axes aligned and the same heading about z (3 equations: the full orientation)
  Hinge,   ///< y axes aligned (2 equations): free to turn about y, as a hand gripping a bar along y
};

template <typename Scalar>
struct ContactTpl {
  std::string name;
  int frame = -1;  ///< model frame that carries the contact
  std::vector<ContactPointTpl<Scalar>> points;
  SE3Tpl<Scalar> world_T_environment = SE3Tpl<Scalar>::Identity();  ///< where the contact frame must be
  OrientationMatch orientation = OrientationMatch::Yaw;
  Eigen::Matrix<bool, 3, 1> position_mask =
      Eigen::Matrix<bool, 3, 1>::Constant(true);  ///< world axes of the position rows

  template <typename NewScalar>
  ContactTpl<NewScalar> cast() const {
    ContactTpl<NewScalar> c;
    c.name = name;
    c.frame = frame;
    for (const auto& p : points) c.points.push_back(p.template cast<NewScalar>());
    c.world_T_environment = world_T_environment.template cast<NewScalar>();
    c.orientation = orientation;
    c.position_mask = position_mask;
    return c;
  }
};

using ContactPoint = ContactPointTpl<double>;
using Contact = ContactTpl<double>;

/// \brief Every contact cast to another scalar (e.g. for the Jet copy of a force distribution).
template <typename S>
std::vector<ContactTpl<S>> cast_contacts(const std::vector<Contact>& contacts) {
  std::vector<ContactTpl<S>> r;
  for (const auto& c : contacts) r.push_back(c.template cast<S>());
  return r;
}

/// \brief A contact on the model frame `frame_name`; throws if the frame does not exist.
inline Contact make_contact(const Model& model, const std::string& name, const std::string& frame_name,
                            std::vector<ContactPoint> points, const SE3& world_T_environment = SE3::Identity(),
                            OrientationMatch orientation = OrientationMatch::Yaw) {
  if (!model.has_frame(frame_name))
    throw std::invalid_argument("contact '" + name + "': unknown frame '" + frame_name + "'");
  if (points.empty()) throw std::invalid_argument("contact '" + name + "': no contact point");
  for (const auto& p : points) {
    if (!(p.mu >= 0.0) || !std::isfinite(p.mu))
      throw std::invalid_argument("contact '" + name + "': negative or non-finite friction coefficient");
    if (!(p.alpha > 0.0) || !std::isfinite(p.alpha))
      throw std::invalid_argument("contact '" + name + "': alpha must be positive");
    if (!p.offset.allFinite()) throw std::invalid_argument("contact '" + name + "': non-finite point offset");
  }
  check_rotation(world_T_environment.rotation, "contact '" + name + "' environment frame");
  Contact c;
  c.name = name;
  c.frame = model.frame_id(frame_name);
  c.points = std::move(points);
  c.world_T_environment = world_T_environment;
  c.orientation = orientation;
  return c;
}

/// \brief Number of rows of contact_placement_residual.
template <typename Scalar>
inline int contact_placement_dim(const ContactTpl<Scalar>& c) {
  return static_cast<int>(c.position_mask.count()) +
         (c.orientation == OrientationMatch::None ? 0 : (c.orientation == OrientationMatch::Yaw ? 3 : 2));
}

/// \brief Residual of the contact placement (zero when the contact frame is on its environment frame):
/// the masked position rows (world axes), then 0, 2 or 3 orientation rows by `orientation`. Needs data.oMi.
/// Each orientation row is one component of a contact axis in the environment frame that vanishes on target;
/// near it the rows are independent (a small rotation ω changes them by ±ω_x, ±ω_y, ±ω_z).
template <typename Scalar, typename Out>
inline void contact_placement_residual(const ModelTpl<Scalar>& model, const DataTpl<Scalar>& data,
                                       const ContactTpl<Scalar>& c, Out&& r) {
  detail::check_data(model, data, "contact_placement_residual");
  detail::check_frame(model, c.frame, "contact_placement_residual");
  const auto& fr = model.frame(c.frame);
  const SE3Tpl<Scalar> oMc = data.oMi[fr.body] * fr.body_T_frame;
  const Matrix3Tpl<Scalar>& Re = c.world_T_environment.rotation;
  int k = 0;
  for (int a = 0; a < 3; ++a)
    if (c.position_mask[a]) r[k++] = oMc.translation[a] - c.world_T_environment.translation[a];
  if (c.orientation == OrientationMatch::None) return;
  // Contact axes in the environment frame: R = Re^T Rc. Normal: the x, y components of R e_z vanish;
  // yaw: additionally the y component of R e_x (near the target orientation).
  const Matrix3Tpl<Scalar> R = Re.transpose() * oMc.rotation;
  if (c.orientation == OrientationMatch::Hinge) {  // the x, z components of R e_y
    r[k++] = R(0, 1);
    r[k++] = R(2, 1);
    return;
  }
  r[k++] = R(0, 2);
  r[k++] = R(1, 2);
  if (c.orientation == OrientationMatch::Yaw) r[k++] = R(1, 0);
}

}  // namespace mcmotion
