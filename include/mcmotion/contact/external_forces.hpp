#pragma once
/// \file
/// \brief The contact forces of a force distribution as the external forces of rnea(): one wrench per
/// body, in the body frame about its origin. With them, rnea() gives the joint torques Γ = ID − Jᵀ F and
/// data.f the wrench each joint transmits, contacts included (human/isb_moments.hpp reads the moments).
#include <stdexcept>
#include <string>
#include <vector>

#include "mcmotion/contact/force_distribution.hpp"
#include "mcmotion/multibody/data.hpp"
#include "mcmotion/multibody/model.hpp"

namespace mcmotion {

/// \brief Per-body external wrenches of a distribution's point forces.
/// \param data with data.oMi at the configuration of the forces (forward kinematics)
/// \param world_forces one force per point of `fd` (its point order), world axes, N (e.g.
///        ForceDistributionData::world_forces or PointValues::world_forces)
/// \return nbodies wrenches (entry 0, the world, zero), each in its body frame about the body origin
template <typename Scalar>
std::vector<ForceTpl<Scalar>> contact_external_forces(const ModelTpl<Scalar>& model, const DataTpl<Scalar>& data,
                                                      const ForceDistributionTpl<Scalar>& fd,
                                                      const std::vector<Vector3Tpl<Scalar>>& world_forces) {
  if (static_cast<int>(world_forces.size()) != fd.n_points())
    throw std::invalid_argument("contact_external_forces: " + std::to_string(world_forces.size()) + " forces for " +
                                std::to_string(fd.n_points()) + " contact points");
  std::vector<ForceTpl<Scalar>> fext(model.nbodies(), ForceTpl<Scalar>::Zero());
  for (int i = 0; i < fd.n_points(); ++i) {
    const int c = fd.point_contact(i);
    const auto& contact = fd.contacts()[c];
    const auto& frame = model.frame(contact.frame);
    // The point in its body's frame does not depend on q; only the force is rotated.
    const Vector3Tpl<Scalar> r = frame.body_T_frame.act(contact.points[i - fd.contact_first_point(c)].offset);
    const Vector3Tpl<Scalar> F = data.oMi[frame.body].rotation.transpose() * world_forces[i];
    fext[frame.body].linear += F;
    fext[frame.body].angular += r.cross(F);
  }
  return fext;
}

}  // namespace mcmotion
