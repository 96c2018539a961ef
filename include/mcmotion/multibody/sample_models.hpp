#pragma once
/// \file
/// \brief Small models with known answers, for tests, examples and benchmarks.

#include <random>

#include "mcmotion/multibody/model.hpp"

namespace mcmotion {
namespace sample_models {

/// \brief Point-like bob of mass m (inertia Ic about its centre) at distance l below a revolute-y joint.
inline Model pendulum(double m = 1.0, double l = 1.0, double Ic = 0.0) {
  ModelBuilder b("pendulum");
  b.add_joint(0, JointModel::revolute(Eigen::Vector3d::UnitY()), SE3::Identity(), "hinge", "bob",
              Inertia(m, Eigen::Vector3d(0, 0, -l), Ic * Eigen::Matrix3d::Identity()));
  return b.build();
}

/// \brief Two point masses m1, m2 on massless links l1, l2, both hinges about y, hanging along -z.
inline Model double_pendulum(double m1 = 1.0, double m2 = 1.0, double l1 = 1.0, double l2 = 1.0) {
  ModelBuilder b("double_pendulum");
  const int b1 = b.add_joint(0, JointModel::revolute(Eigen::Vector3d::UnitY()), SE3::Identity(), "hinge1", "link1",
                             Inertia(m1, Eigen::Vector3d(0, 0, -l1), Eigen::Matrix3d::Zero()));
  b.add_joint(b1, JointModel::revolute(Eigen::Vector3d::UnitY()),
              SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, -l1)), "hinge2", "link2",
              Inertia(m2, Eigen::Vector3d(0, 0, -l2), Eigen::Matrix3d::Zero()));
  return b.build();
}

/// \brief A single rigid body on a floating base (box-like inertia, centre of mass at `com`).
inline Model free_body(double m = 2.0, const Eigen::Vector3d& com = Eigen::Vector3d::Zero()) {
  ModelBuilder b("free_body");
  b.add_joint(0, JointModel::floating(), SE3::Identity(), "root_joint", "body",
              Inertia(m, com, Eigen::Vector3d(0.1, 0.2, 0.25).asDiagonal()));
  return b.build();
}

/// \brief A random rigid-body inertia (positive definite, physically consistent).
inline Inertia random_inertia(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), pos(0.5, 2.0);
  const Eigen::Vector3d d(pos(rng), pos(rng), pos(rng));  // principal second moments of the mass distribution
  const Eigen::Matrix3d Rp = rpy_to_matrix(u(rng) * 3.0, u(rng) * 1.5, u(rng) * 3.0);
  const double m = pos(rng);
  const Eigen::Vector3d moments(d[1] + d[2], d[0] + d[2], d[0] + d[1]);  // triangle inequality by construction
  return Inertia(m, Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.3,
                 0.05 * m * Rp * moments.asDiagonal() * Rp.transpose());
}

/// \brief A tree with every joint type: floating base, spherical (general and x-y-z axes), revolute about
/// general and principal axes, prismatic, a welded body and an operational frame; random placements and
/// inertias. Branches: two arms of length `depth`.
inline Model all_joints_tree(unsigned seed = 7, int depth = 3) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto placement = [&]() {
    return SE3(rpy_to_matrix(u(rng), u(rng), u(rng)), Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.4);
  };
  auto axis = [&]() { return Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized(); };
  ModelBuilder b("all_joints_tree");
  const int base = b.add_joint(0, JointModel::floating(), SE3::Identity(), "root_joint", "base", random_inertia(rng));
  for (int arm = 0; arm < 2; ++arm) {
    int parent = base;
    for (int k = 0; k < depth; ++k) {
      const std::string s = std::to_string(arm) + "_" + std::to_string(k);
      JointModel j;
      switch (k % 4) {
        case 0:
          j = arm == 0 ? JointModel::spherical() : JointModel::spherical(rpy_to_matrix(u(rng), u(rng), u(rng)));
          break;
        case 1:
          j = JointModel::revolute(axis());
          break;
        case 2:
          j = JointModel::prismatic(axis());
          break;
        default:
          j = JointModel::revolute(Eigen::Vector3d::UnitZ());
          break;
      }
      parent = b.add_joint(parent, j, placement(), "joint" + s, "body" + s, random_inertia(rng));
    }
    b.add_fixed_body(parent, placement(), "tip" + std::to_string(arm), random_inertia(rng));
    b.add_frame("tool" + std::to_string(arm), parent, placement());
  }
  return b.build();
}

}  // namespace sample_models
}  // namespace mcmotion
