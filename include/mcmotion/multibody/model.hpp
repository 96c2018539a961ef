#pragma once
/// \file
/// \brief ModelTpl: the immutable description of a kinematic tree (topology, joints, placements,
/// inertias, gravity, limits, named bodies, joints, coordinates and frames). Built with ModelBuilder,
/// read by the algorithms, never modified by them; per-call buffers live in DataTpl.
///
/// Body 0 is the world ("universe"). Body i > 0 is moved by joint i, whose parent body is parent(i) < i.
/// q and v have the same size nv (every coordinate is a real number, Euler angles included).

#include <Eigen/Core>
#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include "mcmotion/multibody/frame.hpp"
#include "mcmotion/multibody/joint.hpp"
#include "mcmotion/spatial/inertia.hpp"

namespace mcmotion {

template <typename Scalar>
class ModelBuilderTpl;

template <typename Scalar_>
class ModelTpl {
 public:
  using Scalar = Scalar_;
  using VectorX = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using SE3 = SE3Tpl<Scalar>;
  using Inertia = InertiaTpl<Scalar>;
  using Motion = MotionTpl<Scalar>;
  using JointModel = JointModelTpl<Scalar>;
  using Frame = FrameTpl<Scalar>;

  std::string name;  ///< the model's name (URDF robot name)

  int nv() const { return nv_; }
  int nq() const { return nv_; }
  /// Number of bodies including the world (body 0).
  int nbodies() const { return static_cast<int>(parents_.size()); }
  int parent(int body) const { return parents_[body]; }
  const std::vector<int>& parents() const { return parents_; }
  /// Children of each body, in increasing order.
  const std::vector<int>& children(int body) const { return children_[body]; }
  const JointModel& joint(int body) const { return joints_[body]; }
  /// parent_T_joint: the joint frame in the parent body frame (the child frame at q = 0).
  const SE3& joint_placement(int body) const { return placements_[body]; }
  /// True when joint_placement(body) has an identity rotation (lets the hot loops skip a product).
  bool placement_is_translation(int body) const { return placement_is_translation_[body] != 0; }
  const Inertia& inertia(int body) const { return inertias_[body]; }
  const std::string& body_name(int body) const { return body_names_[body]; }
  const std::string& joint_name(int body) const { return joint_names_[body]; }
  /// Name of coordinate k of q (joint name, or joint name + axis suffix for multi-dof joints).
  const std::string& coordinate_name(int k) const { return coordinate_names_[k]; }
  /// Body whose joint owns coordinate k.
  int coordinate_body(int k) const { return coordinate_body_[k]; }
  const std::vector<Frame>& frames() const { return frames_; }
  const Frame& frame(int id) const { return frames_.at(id); }
  int nframes() const { return static_cast<int>(frames_.size()); }
  const Motion& gravity() const { return gravity_; }
  const VectorX& lower_position_limit() const { return lower_; }
  const VectorX& upper_position_limit() const { return upper_; }
  const VectorX& velocity_limit() const { return velocity_; }
  const VectorX& effort_limit() const { return effort_; }
  /// Bodies are numbered in depth-first order: the subtree of `body` is [body, subtree_end(body)).
  int subtree_end(int body) const { return subtree_end_[body]; }
  bool in_subtree(int root, int body) const { return body >= root && body < subtree_end_[root]; }
  Scalar total_mass() const {
    Scalar m(0);
    for (const auto& I : inertias_) m += I.mass;
    return m;
  }
  /// \return the body weight m |g| (N): total_mass() times the magnitude of gravity().linear
  Scalar weight() const { return total_mass() * gravity_.linear.norm(); }

  bool has_body(const std::string& n) const { return body_index_.count(n) > 0; }
  bool has_joint(const std::string& n) const { return joint_index_.count(n) > 0; }
  bool has_frame(const std::string& n) const { return frame_index_.count(n) > 0; }
  /// Whether `n` names a coordinate (or a 1-dof joint, whose coordinate carries its name).
  bool has_coordinate(const std::string& n) const {
    return coordinate_index_.count(n) > 0 || (joint_index_.count(n) > 0 && joints_[joint_index_.at(n)].nv == 1);
  }
  int body_id(const std::string& n) const { return lookup(body_index_, n, "body"); }
  /// Body moved by the joint called `n`.
  int joint_id(const std::string& n) const { return lookup(joint_index_, n, "joint"); }
  int frame_id(const std::string& n) const { return lookup(frame_index_, n, "frame"); }
  /// Index in q and v of the first coordinate of joint `n`, or of the coordinate called `n`.
  int idx_v(const std::string& n) const {
    auto it = joint_index_.find(n);
    if (it != joint_index_.end()) return joints_[it->second].idx_v;
    return lookup(coordinate_index_, n, "joint or coordinate");
  }
  /// Number of coordinates of joint `n`.
  int joint_nv(const std::string& n) const { return joints_[joint_id(n)].nv; }

  /// \brief A copy with the position range of coordinate `n` replaced (lower <= upper; ±inf allowed).
  ModelTpl with_position_limits(const std::string& n, const Scalar& lower, const Scalar& upper) const {
    if (!(lower <= upper))
      throw std::invalid_argument("model: position limits of '" + n + "' must satisfy lower <= upper");
    const int k = idx_v(n);
    if (!coordinate_index_.count(n) && joint_nv(n) != 1)
      throw std::invalid_argument("model: '" + n + "' has several coordinates; name one");
    ModelTpl m = *this;
    m.lower_[k] = lower;
    m.upper_[k] = upper;
    return m;
  }

  /// \brief A copy with the torque (force) limit of coordinate `n` replaced (> 0; +inf allowed), e.g. a
  /// subject's measured strength.
  ModelTpl with_effort_limit(const std::string& n, const Scalar& limit) const {
    if (!(limit > Scalar(0))) throw std::invalid_argument("model: effort limit of '" + n + "' must be positive");
    const int k = idx_v(n);
    if (!coordinate_index_.count(n) && joint_nv(n) != 1)
      throw std::invalid_argument("model: '" + n + "' has several coordinates; name one");
    ModelTpl m = *this;
    m.effort_[k] = limit;
    return m;
  }

  template <typename NewScalar>
  ModelTpl<NewScalar> cast() const {
    ModelTpl<NewScalar> m;
    m.name = name;
    m.nv_ = nv_;
    m.parents_ = parents_;
    m.children_ = children_;
    m.subtree_end_ = subtree_end_;
    m.placement_is_translation_ = placement_is_translation_;
    m.body_names_ = body_names_;
    m.joint_names_ = joint_names_;
    m.coordinate_names_ = coordinate_names_;
    m.coordinate_body_ = coordinate_body_;
    m.body_index_ = body_index_;
    m.joint_index_ = joint_index_;
    m.frame_index_ = frame_index_;
    m.coordinate_index_ = coordinate_index_;
    for (const auto& j : joints_) m.joints_.push_back(j.template cast<NewScalar>());
    for (const auto& p : placements_) m.placements_.push_back(p.template cast<NewScalar>());
    for (const auto& I : inertias_) m.inertias_.push_back(I.template cast<NewScalar>());
    for (const auto& f : frames_) m.frames_.push_back(f.template cast<NewScalar>());
    m.gravity_ = gravity_.template cast<NewScalar>();
    m.lower_ = lower_.template cast<NewScalar>();
    m.upper_ = upper_.template cast<NewScalar>();
    m.velocity_ = velocity_.template cast<NewScalar>();
    m.effort_ = effort_.template cast<NewScalar>();
    return m;
  }

 private:
  template <typename>
  friend class ModelTpl;
  friend class ModelBuilderTpl<Scalar>;

  static int lookup(const std::unordered_map<std::string, int>& map, const std::string& n, const char* what) {
    auto it = map.find(n);
    if (it == map.end()) throw std::invalid_argument(std::string("model: unknown ") + what + " '" + n + "'");
    return it->second;
  }

  int nv_ = 0;
  std::vector<int> parents_, subtree_end_, coordinate_body_;
  std::vector<char> placement_is_translation_;
  std::vector<std::vector<int>> children_;
  std::vector<JointModel> joints_;
  std::vector<SE3> placements_;
  std::vector<Inertia> inertias_;
  std::vector<std::string> body_names_, joint_names_, coordinate_names_;
  std::vector<Frame> frames_;
  std::unordered_map<std::string, int> body_index_, joint_index_, frame_index_, coordinate_index_;
  Motion gravity_ = Motion(Vector3Tpl<Scalar>(Scalar(0), Scalar(0), Scalar(-9.81)), Vector3Tpl<Scalar>::Zero());
  VectorX lower_, upper_, velocity_, effort_;
};

using Model = ModelTpl<double>;

/// \brief Limits of one joint's coordinates (size nv of the joint); empty means unbounded.
struct JointLimits {
  Eigen::VectorXd lower, upper, velocity, effort;
};

}  // namespace mcmotion

#include "mcmotion/multibody/model_builder.hpp"
