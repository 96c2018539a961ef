#pragma once
/// \file
/// \brief Shoulder and elbow joint moments of the human model in anatomical terms: the joint coordinate
/// systems (JCS) of the ISB recommendation for the upper limb (Wu et al. 2005, J Biomech 38:981-992,
/// thorax, humerus and forearm frames).
///
/// The model's shoulder coordinates are Euler angles, and their generalized torques are not the
/// flexion, adduction and rotation moments biomechanists report once the arm is flexed and turned. Here
/// the 3D moment M a joint transmits (proximal segment on distal, about the joint centre) is projected on
/// the JCS axes (e1, e2, e3): e1 fixed in the proximal segment, e3 in the distal one, e2 = e3 × e1 /
/// |e3 × e1| the floating axis; m_i = M · e_i, the moment about each anatomical axis. These are the
/// moments conjugate to the JCS angle rates (joint power M · ω = Σ m_i θ̇_i with ω = Σ θ̇_i e_i), bounded
/// by |M| even near the JCS's singularity, and they recompose the moment with the reciprocal basis:
/// M = Σ m_i e^i, [e^1 e^2 e^3] = [e1 e2 e3]^-T. (The coordinates of M in the basis (e1, e2, e3) would
/// recompose it with the axes themselves, but they grow without bound near the singularity: the SPT's
/// leading arm, reaching sideways for its handle, comes within a few degrees of it.)
/// - Shoulder (thorax / humerus): e1 = thorax Z (to the right: flexion/extension), e3 = humerus Y (the long
///   axis, towards the glenohumeral centre: internal/external rotation), e2 (ab/adduction). This is the
///   Z-X-Y order, not Wu et al.'s Y-X-Y for angles, which is singular with the arm hanging (the SPT's
///   posture); Z-X-Y is singular only with the humerus along the thorax's Z axis (90° abduction in the
///   thorax's frontal plane), where e2 is undefined (sin_e1_e3 reports how close a posture is).
/// - Elbow (humerus / forearm): e1 = humerus Z (flexion/extension), e3 = forearm Y (long axis:
///   pronation/supination), e2 (varus/valgus: a reaction of the joint, no muscle moment). In this model the
///   elbow hinge is the humerus Z axis and the forearm axis is perpendicular to it, so the basis is
///   orthonormal (projections and coordinates agree) and m1, m3 are the elbow and pronation coordinate
///   torques.
///
/// ISB frames of this model (x forward, y left, z up in the zero posture, every body frame aligned with the
/// world there): thorax = the torso body (X = x, Y = z, Z = −y); humerus = the upper arm (Y = z from the
/// elbow to the glenohumeral centre, Z = −y along the epicondyle (hinge) axis, X = x); forearm = the forearm
/// (Y = z from the wrist to the elbow, Z = −y, X = x). Z points to the right on both sides. Signs are
/// anatomical and the same for both sides: flexion, adduction (varus at the elbow), internal rotation and
/// pronation are positive (the left side's e2 and e3 components change sign).
#include <Eigen/Core>
#include <stdexcept>
#include <string>

#include "mcmotion/human/human_model.hpp"
#include "mcmotion/multibody/data.hpp"

namespace mcmotion {
namespace human {

/// \brief A joint moment in a JCS.
template <typename Scalar>
struct JcsMomentTpl {
  /// Anatomical components, N·m: [flexion(+)/extension(−), adduction(+)/abduction(−) (elbow: varus(+)/
  /// valgus(−)), internal(+)/external(−) rotation (elbow: pronation(+)/supination(−))]: the projections
  /// with the side's signs.
  Eigen::Matrix<Scalar, 3, 1> anatomical;
  /// Columns e1, e2, e3 in world axes (unit vectors).
  Eigen::Matrix<Scalar, 3, 3> axes;
  /// M · e_i, without the side's signs: axesᵀ M = projections, M = axes^-T projections.
  Eigen::Matrix<Scalar, 3, 1> projections;
  /// |e3 × e1|: 0 at the JCS's singularity, 1 with e1 ⟂ e3.
  Scalar sin_e1_e3;
};
using JcsMoment = JcsMomentTpl<double>;

/// \brief The moment a joint transmits from its parent body to its own body, about its frame's origin (the
/// joint centre for the human model), in world axes.
/// \param data after rnea() with the external forces on every body (contact forces), and forward kinematics
/// \param body the joint's (child) body index
/// \return 3-vector, N·m
template <typename Scalar>
Eigen::Matrix<Scalar, 3, 1> joint_moment_world(const DataTpl<Scalar>& data, int body) {
  return data.oMi[body].rotation * data.f[body].angular;
}

/// \brief Projects a world moment on a JCS.
/// \param e1 3-vector, unit, the proximal segment's axis
/// \param e3 3-vector, unit, the distal segment's axis
/// \param moment 3-vector, world, N·m
/// \param sign_e2_e3 +1 (right side) or −1 (left side): the anatomical sign of the e2 and e3 components
/// \param who named in the error
/// \return the components; throws std::domain_error when e1 and e3 are parallel (the JCS is singular)
template <typename Scalar>
JcsMomentTpl<Scalar> jcs_moment(const Eigen::Matrix<Scalar, 3, 1>& e1, const Eigen::Matrix<Scalar, 3, 1>& e3,
                                const Eigen::Matrix<Scalar, 3, 1>& moment, double sign_e2_e3, const std::string& who) {
  using std::sqrt;
  const Eigen::Matrix<Scalar, 3, 1> c = e3.cross(e1);
  const Scalar n = sqrt(c.squaredNorm());
  if (!(n > Scalar(1e-9)))
    throw std::domain_error(who + ": the joint coordinate system is singular (e1 parallel to e3)");
  JcsMomentTpl<Scalar> out;
  out.axes.col(0) = e1;
  out.axes.col(1) = c / n;
  out.axes.col(2) = e3;
  out.sin_e1_e3 = n;
  out.projections = out.axes.transpose() * moment;
  out.anatomical = out.projections;
  out.anatomical[1] *= Scalar(sign_e2_e3);
  out.anatomical[2] *= Scalar(sign_e2_e3);
  return out;
}

namespace detail {
inline double isb_side_sign(const char* who, const std::string& side) {
  check_side(who, side);
  return side == "r_" ? 1.0 : -1.0;
}
}  // namespace detail

/// \brief The shoulder moment of `side` ("l_" or "r_") in the thorax/humerus JCS.
/// \param data after rnea() with the contact forces as external forces (joint_moment_world)
/// \return anatomical [flexion, adduction, internal rotation], N·m
template <typename Scalar>
JcsMomentTpl<Scalar> shoulder_moment_isb(const HumanModel& h, const DataTpl<Scalar>& data, const std::string& side) {
  const double s = detail::isb_side_sign("shoulder_moment_isb", side);
  const int thorax = h.model.body_id("torso"), humerus = h.model.body_id(side + "upper_arm");
  const Eigen::Matrix<Scalar, 3, 1> e1 = -data.oMi[thorax].rotation.col(1), e3 = data.oMi[humerus].rotation.col(2);
  return jcs_moment<Scalar>(e1, e3, joint_moment_world(data, humerus), s, side + "shoulder");
}

/// \brief The elbow moment of `side` in the humerus/forearm JCS (the moment the elbow transmits to the
/// forearm, through the massless elbow link).
/// \return anatomical [flexion, varus, pronation], N·m
template <typename Scalar>
JcsMomentTpl<Scalar> elbow_moment_isb(const HumanModel& h, const DataTpl<Scalar>& data, const std::string& side) {
  const double s = detail::isb_side_sign("elbow_moment_isb", side);
  const int humerus = h.model.body_id(side + "upper_arm"), forearm = h.model.body_id(side + "forearm");
  const Eigen::Matrix<Scalar, 3, 1> e1 = -data.oMi[humerus].rotation.col(1), e3 = data.oMi[forearm].rotation.col(2);
  return jcs_moment<Scalar>(e1, e3, joint_moment_world(data, forearm), s, side + "elbow");
}

}  // namespace human
}  // namespace mcmotion
