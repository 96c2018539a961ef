// Model building, name lookups and reduced (locked-joint) models.
#include <sys/stat.h>
#include <unistd.h>

#include "test_utils.hpp"

using namespace mcmotion;

TEST(Model, NameLookupsAndErrors) {
  const Model m = test::human38();
  EXPECT_EQ(m.body_name(m.body_id("head")), "head");
  EXPECT_EQ(m.joint_name(m.joint_id("neck_x")), "neck_x");
  EXPECT_EQ(m.idx_v("root_joint_tz"), 2);
  EXPECT_THROW(m.body_id("tail"), std::invalid_argument);
  EXPECT_THROW(m.joint_id("tail_joint"), std::invalid_argument);
  EXPECT_THROW(m.frame_id("tail_frame"), std::invalid_argument);
  try {
    m.idx_v("tail");
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'tail'"), std::string::npos);
  }
  for (int b = 1; b < m.nbodies(); ++b) EXPECT_LT(m.parent(b), b);
}

TEST(Model, BuilderRejectsBadInput) {
  ModelBuilder b;
  const Inertia I(1.0, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity() * 0.1);
  EXPECT_THROW(b.add_joint(3, JointModel::revolute(Eigen::Vector3d::UnitZ()), SE3::Identity(), "j", "b", I),
               std::invalid_argument);
  EXPECT_THROW(b.add_joint(0, JointModel::revolute(Eigen::Vector3d::UnitZ()),
                           SE3(2 * Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero()), "j", "b", I),
               std::invalid_argument);
  EXPECT_THROW(b.add_joint(0, JointModel::revolute(Eigen::Vector3d::UnitZ()), SE3::Identity(), "j", "b",
                           Inertia(-1.0, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity())),
               std::invalid_argument);
  JointLimits bad;
  bad.lower = Eigen::VectorXd::Zero(2);
  EXPECT_THROW(b.add_joint(0, JointModel::revolute(Eigen::Vector3d::UnitZ()), SE3::Identity(), "j", "b", I, bad),
               std::invalid_argument);
  b.add_joint(0, JointModel::revolute(Eigen::Vector3d::UnitZ()), SE3::Identity(), "j", "b", I);
  b.add_joint(1, JointModel::revolute(Eigen::Vector3d::UnitZ()), SE3::Identity(), "j", "c", I);
  EXPECT_THROW(b.build(), std::invalid_argument);  // duplicate joint name
}

TEST(Model, BuilderNumbersBodiesDepthFirst) {
  ModelBuilder b;
  const Inertia I(1.0, Eigen::Vector3d(0, 0, -0.1), Eigen::Matrix3d::Identity() * 0.1);
  const auto z = JointModel::revolute(Eigen::Vector3d::UnitZ());
  const int a = b.add_joint(0, z, SE3::Identity(), "ja", "a", I);
  const int c = b.add_joint(0, z, SE3::Identity(), "jc", "c", I);
  b.add_joint(a, JointModel::spherical(), SE3::Identity(), "jb", "b", I);
  b.add_joint(c, z, SE3::Identity(), "jd", "d", I);
  const Model m = b.build();
  EXPECT_EQ(m.body_id("a"), 1);
  EXPECT_EQ(m.body_id("b"), 2);
  EXPECT_EQ(m.body_id("c"), 3);
  EXPECT_EQ(m.subtree_end(1), 3);
  EXPECT_EQ(m.idx_v("jb"), 1);
  EXPECT_EQ(m.joint_nv("jb"), 3);
  EXPECT_EQ(m.coordinate_name(2), "jb_y");
  EXPECT_EQ(m.idx_v("jc"), 4);
}

TEST(Model, LockedJointsGiveTheReducedDynamics) {
  const Model full = test::human38();
  std::mt19937 rng(4);
  const Eigen::VectorXd q_ref = test::random_vector(full.nv(), rng, 1.0);
  const std::vector<std::string> head = {"neck_x", "neck_y", "neck_z"};
  const Model reduced = lock_joints(full, head, q_ref);
  EXPECT_EQ(reduced.nv(), 35);  // Table II-A: 6 + 32 - 3 with the head locked
  EXPECT_NEAR(reduced.total_mass(), full.total_mass(), 1e-12);
  EXPECT_TRUE(reduced.has_frame("head"));
  EXPECT_FALSE(reduced.has_joint("neck_x"));
  Data dfull(full), dred(reduced);
  for (int k = 0; k < 5; ++k) {
    Eigen::VectorXd q = test::random_vector(full.nv(), rng, 1.5), v = test::random_vector(full.nv(), rng),
                    a = test::random_vector(full.nv(), rng);
    for (const auto& j : head) {
      const int i = full.idx_v(j);
      q[i] = q_ref[i];
      v[i] = a[i] = 0.0;
    }
    const Eigen::VectorXd tau_full = rnea(full, dfull, q, v, a);
    const Eigen::VectorXd tau_red =
        rnea(reduced, dred, reduce_configuration(full, reduced, q), reduce_configuration(full, reduced, v),
             reduce_configuration(full, reduced, a));
    EXPECT_LT((reduce_configuration(full, reduced, tau_full) - tau_red).norm(), 1e-10);
    forward_kinematics(full, dfull, q);
    forward_kinematics(reduced, dred, reduce_configuration(full, reduced, q));
    EXPECT_TRUE(frame_placement(full, dfull, full.frame_id("head"))
                    .isApprox(frame_placement(reduced, dred, reduced.frame_id("head")), 1e-12));
  }
  EXPECT_THROW(lock_joints(full, {"no_such_joint"}, q_ref), std::invalid_argument);
  EXPECT_THROW(lock_joints(full, head, Eigen::VectorXd::Zero(3)), std::invalid_argument);
}

TEST(Model, PositionLimitsCanBeReplacedPerCoordinate) {
  const Model m = human::build_model(human::Subject{}).model;
  const int k = m.idx_v("l_ankle_dorsiflexion");
  const Model n = m.with_position_limits("l_ankle_dorsiflexion", -0.5, 0.6);
  EXPECT_EQ(n.lower_position_limit()[k], -0.5);
  EXPECT_EQ(n.upper_position_limit()[k], 0.6);
  for (int j = 0; j < m.nv(); ++j) {  // nothing else changes (the floating base's limits are infinite)
    if (j == k) continue;
    EXPECT_EQ(n.lower_position_limit()[j], m.lower_position_limit()[j]) << j;
    EXPECT_EQ(n.upper_position_limit()[j], m.upper_position_limit()[j]) << j;
  }
  EXPECT_EQ(m.with_position_limits("l_knee", 0.0, 2.0).upper_position_limit()[m.idx_v("l_knee")],
            2.0);                                                                       // 1-dof joint by name
  EXPECT_THROW(m.with_position_limits("l_knee", 1.0, 0.0), std::invalid_argument);      // lower > upper
  EXPECT_THROW(m.with_position_limits("l_shoulder", 0.0, 1.0), std::invalid_argument);  // 3 coordinates: name one
  EXPECT_THROW(m.with_position_limits("tail", 0.0, 1.0), std::invalid_argument);
}

// AtomicFile and the input readers: tests/test_io.cpp.
