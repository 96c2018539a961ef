// Joints: the native spherical and floating joints against their chains of 1-dof joints, and the
// joint bias terms against finite differences.
#include "test_utils.hpp"

using namespace mcmotion;

namespace {
// The same tree with each 3-dof joint written as three revolute joints (massless links) and the floating
// base as prismatic x, y, z + revolute joints from a fixed world: URDF export, re-import without fusing.
Model as_chains(const Model& m) {
  urdf::LoadOptions opt;
  opt.fuse_euler_chains = false;
  return urdf::load_from_string(urdf::to_string(m), opt);
}
}  // namespace

TEST(Joints, NativeJointsEqualTheirChains) {
  const Model native = sample_models::all_joints_tree(11, 4);
  const Model chain = as_chains(native);
  ASSERT_EQ(chain.nv(), native.nv());
  ASSERT_GT(chain.nbodies(), native.nbodies());
  for (int k = 0; k < native.nv(); ++k) ASSERT_EQ(chain.coordinate_name(k), native.coordinate_name(k));
  Data dn(native), dc(chain);
  std::mt19937 rng(5);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::VectorXd q = test::random_vector(native.nv(), rng, 1.2), v = test::random_vector(native.nv(), rng),
                          a = test::random_vector(native.nv(), rng);
    EXPECT_LT((rnea(native, dn, q, v, a) - rnea(chain, dc, q, v, a)).norm(), 1e-10);
    EXPECT_LT((crba(native, dn, q) - crba(chain, dc, q)).norm(), 1e-10);
    forward_kinematics(native, dn, q, v, a);
    forward_kinematics(chain, dc, q, v, a);
    for (const char* f : {"tool0", "tool1", "tip0", "body1_3"}) {
      const int fn = native.frame_id(f), fc = chain.frame_id(f);
      EXPECT_TRUE(frame_placement(native, dn, fn).isApprox(frame_placement(chain, dc, fc), 1e-10)) << f;
      EXPECT_TRUE(frame_velocity(native, dn, fn, ReferenceFrame::World)
                      .isApprox(frame_velocity(chain, dc, fc, ReferenceFrame::World), 1e-10));
      EXPECT_TRUE(frame_acceleration(native, dn, fn).isApprox(frame_acceleration(chain, dc, fc), 1e-10));
    }
  }
}

TEST(Joints, BiasEqualsDerivativeOfJointVelocity) {
  std::mt19937 rng(6);
  const Eigen::Matrix3d general = rpy_to_matrix(0.3, -0.7, 1.1);
  for (const JointModel& jm : {JointModel::revolute(Eigen::Vector3d(1, 2, 3)),
                               JointModel::prismatic(Eigen::Vector3d(0, 1, 1)), JointModel::spherical(),
                               JointModel::spherical(general), JointModel::floating(), JointModel::floating(general)}) {
    const Eigen::VectorXd q = test::random_vector(jm.nv, rng, 1.5), qd = test::random_vector(jm.nv, rng);
    JointStateTpl<double> js;
    joint_calc(jm, q.data(), qd.data(), js);
    // vJ(t) = S(q + t qd) qd, in the child frame; its coordinate derivative at qdd = 0 is cJ.
    const Eigen::VectorXd dvJ = test::central_difference([&](double t) {
      JointStateTpl<double> s;
      const Eigen::VectorXd qt = q + t * qd;
      joint_calc(jm, qt.data(), qd.data(), s);
      return Eigen::VectorXd(s.vJ.toVector());
    });
    EXPECT_LT((dvJ - js.cJ.toVector()).norm(), 1e-8) << to_string(jm.type);
    // vJ is the body twist of X_J(q(t)): R^T Rdot = [w]x, R^T pdot = v
    const double h = 1e-6;
    const Eigen::VectorXd qp = q + h * qd, qm = q - h * qd;
    const SE3 Mp = joint_transform(jm, qp.data()), Mm = joint_transform(jm, qm.data());
    const Eigen::Vector3d w_world = test::angular_from_rotations(Mp.rotation, Mm.rotation, h);
    EXPECT_LT((js.M.rotation.transpose() * w_world - js.vJ.angular).norm(), 1e-8);
    EXPECT_LT((js.M.rotation.transpose() * (Mp.translation - Mm.translation) / (2 * h) - js.vJ.linear).norm(), 1e-8);
    EXPECT_LT((js.S * qd - js.vJ.toVector()).norm(), 1e-14);
  }
}

TEST(Joints, EulerSingularityStaysFinite) {
  // x-y-z Euler angles are singular at q1 = pi/2 (first and last axes aligned): S loses rank, but
  // kinematics and dynamics stay finite and equal to the revolute chain.
  const Model native = sample_models::all_joints_tree(3, 2);
  const Model chain = as_chains(native);
  Data dn(native), dc(chain);
  std::mt19937 rng(8);
  Eigen::VectorXd q = test::random_vector(native.nv(), rng), v = test::random_vector(native.nv(), rng);
  const int k = native.idx_v("joint0_0");
  q[k + 1] = M_PI / 2;
  q[4] = M_PI / 2;  // the floating base's second Euler angle
  const Eigen::VectorXd tau = rnea(native, dn, q, v, v);
  EXPECT_TRUE(tau.allFinite());
  EXPECT_LT((tau - rnea(chain, dc, q, v, v)).norm(), 1e-10);
  const Eigen::MatrixXd M = crba(native, dn, q);
  EXPECT_TRUE(M.allFinite());
  JointStateTpl<double> js;
  joint_calc(native.joint(native.joint_id("joint0_0")), q.data() + k, v.data() + k, js);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(js.S);
  EXPECT_LT(svd.singularValues()[2], 1e-12);  // rank 2 at the singularity
}

TEST(Joints, RejectDegenerateAxes) {
  EXPECT_THROW(JointModel::revolute(Eigen::Vector3d::Zero()), std::invalid_argument);
  EXPECT_THROW(JointModel::prismatic(Eigen::Vector3d(std::nan(""), 0, 0)), std::invalid_argument);
  Eigen::Matrix3d parallel;
  parallel << 1, 1, 0, 0, 0, 1, 0, 0, 0;
  EXPECT_THROW(JointModel::spherical(parallel), std::invalid_argument);
}
