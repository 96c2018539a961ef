#pragma once
/// \file
/// \brief Reduced models: lock joints at given values (the head is locked in the paper). A locked
/// joint's body is welded to its parent (inertia merged, its name kept as a Fixed frame); the other
/// joints keep their names, coordinate names, limits and order.

#include <set>
#include <string>
#include <vector>

#include "mcmotion/multibody/model.hpp"

namespace mcmotion {

/// \brief The model with `locked` joints fixed at their values in the full configuration `q_ref`.
inline Model lock_joints(const Model& model, const std::vector<std::string>& locked, const Eigen::VectorXd& q_ref) {
  if (q_ref.size() != model.nv())
    throw std::invalid_argument("lock_joints: q_ref has size " + std::to_string(q_ref.size()) + ", expected " +
                                std::to_string(model.nv()));
  if (!q_ref.allFinite()) throw std::invalid_argument("lock_joints: q_ref is not finite");
  std::set<int> lock;
  for (const auto& n : locked) {
    const int b = model.joint_id(n);  // throws on an unknown name
    if (b == 0) throw std::invalid_argument("lock_joints: cannot lock the universe joint");
    lock.insert(b);
  }
  ModelBuilder builder(model.name);
  builder.set_gravity(model.gravity().linear);
  std::vector<int> new_body(model.nbodies(), 0);
  std::vector<SE3> new_T_old(model.nbodies(), SE3::Identity());
  for (int i = 1; i < model.nbodies(); ++i) {
    const int p = model.parent(i);
    const SE3 placement = new_T_old[p] * model.joint_placement(i);
    const auto& jm = model.joint(i);
    if (lock.count(i)) {
      new_body[i] = new_body[p];
      new_T_old[i] = placement * joint_transform(jm, q_ref.data() + jm.idx_v);
      builder.add_fixed_body(new_body[i], new_T_old[i], model.body_name(i), model.inertia(i));
      continue;
    }
    JointLimits lim{model.lower_position_limit().segment(jm.idx_v, jm.nv),
                    model.upper_position_limit().segment(jm.idx_v, jm.nv),
                    model.velocity_limit().segment(jm.idx_v, jm.nv), model.effort_limit().segment(jm.idx_v, jm.nv)};
    std::vector<std::string> names;
    for (int k = jm.idx_v; k < jm.idx_v + jm.nv; ++k) names.push_back(model.coordinate_name(k));
    new_body[i] = builder.add_joint(new_body[p], jm, placement, model.joint_name(i), model.body_name(i),
                                    model.inertia(i), lim, names);
  }
  for (const auto& f : model.frames()) {
    if (f.type == FrameType::Body) continue;
    builder.add_frame(f.name, new_body[f.body], new_T_old[f.body] * f.body_T_frame, f.type);
  }
  return builder.build();
}

/// \brief The coordinates of `q_full` (a configuration of `full`) that `reduced` keeps, matched by name.
inline Eigen::VectorXd reduce_configuration(const Model& full, const Model& reduced, const Eigen::VectorXd& q_full) {
  if (q_full.size() != full.nv()) throw std::invalid_argument("reduce_configuration: q_full has the wrong size");
  Eigen::VectorXd q(reduced.nv());
  for (int k = 0; k < reduced.nv(); ++k) q[k] = q_full[full.idx_v(reduced.coordinate_name(k))];
  return q;
}

}  // namespace mcmotion
