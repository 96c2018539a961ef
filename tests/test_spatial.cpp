// Spatial algebra against its 6x6 matrix forms.
#include "test_utils.hpp"

using namespace mcmotion;

namespace {
SE3 random_se3(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-2, 2);
  return SE3(rpy_to_matrix(u(rng), u(rng), u(rng)), Eigen::Vector3d(u(rng), u(rng), u(rng)));
}
Motion random_motion(std::mt19937& rng) { return Motion(test::random_vector(6, rng)); }
Force random_force(std::mt19937& rng) { return Force(test::random_vector(6, rng)); }
}  // namespace

TEST(Spatial, ActionsMatchMatrices) {
  std::mt19937 rng(1);
  for (int k = 0; k < 20; ++k) {
    const SE3 M = random_se3(rng);
    const Motion m = random_motion(rng);
    const Force f = random_force(rng);
    EXPECT_LT((M.act(m).toVector() - M.toActionMatrix() * m.toVector()).norm(), 1e-12);
    EXPECT_LT((M.act(f).toVector() - M.toDualActionMatrix() * f.toVector()).norm(), 1e-12);
    EXPECT_LT((M.actInv(m).toVector() - M.inverse().toActionMatrix() * m.toVector()).norm(), 1e-12);
    EXPECT_LT((M.actInv(f).toVector() - M.inverse().toDualActionMatrix() * f.toVector()).norm(), 1e-12);
    // dual: X^* = X^{-T}
    EXPECT_LT((M.toDualActionMatrix() - M.toActionMatrix().inverse().transpose()).norm(), 1e-10);
    // power is frame invariant
    EXPECT_NEAR(M.act(f).dot(M.act(m)), f.dot(m), 1e-12);
    EXPECT_TRUE((M * M.inverse()).isApprox(SE3::Identity(), 1e-12));
    const SE3 N = random_se3(rng);
    EXPECT_TRUE(M.actInv(N).isApprox(M.inverse() * N, 1e-12));
    EXPECT_LT(((M * N).toActionMatrix() - M.toActionMatrix() * N.toActionMatrix()).norm(), 1e-10);
  }
}

TEST(Spatial, CrossProductsMatchMatrices) {
  std::mt19937 rng(2);
  const Motion m = random_motion(rng), n = random_motion(rng);
  const Force f = random_force(rng);
  EXPECT_LT((m.cross(n).toVector() - m.motionCrossMatrix() * n.toVector()).norm(), 1e-12);
  EXPECT_LT((m.cross(f).toVector() - m.forceCrossMatrix() * f.toVector()).norm(), 1e-12);
  EXPECT_LT((m.forceCrossMatrix() + m.motionCrossMatrix().transpose()).norm(), 1e-14);
  // <m x n, f> = -<n, m x* f>
  EXPECT_NEAR(f.dot(m.cross(n)), -m.cross(f).dot(n), 1e-12);
  // transforms commute with cross products: X(m x n) = (Xm) x (Xn)
  const SE3 M = random_se3(rng);
  EXPECT_TRUE(M.act(m.cross(n)).isApprox(M.act(m).cross(M.act(n)), 1e-10));
}

TEST(Spatial, InertiaProductsAndComposition) {
  std::mt19937 rng(3);
  const Inertia I1 = sample_models::random_inertia(rng), I2 = sample_models::random_inertia(rng);
  const Motion v = random_motion(rng);
  EXPECT_LT(((I1 * v).toVector() - I1.matrix() * v.toVector()).norm(), 1e-12);
  EXPECT_LT(((I1 + I2).matrix() - I1.matrix() - I2.matrix()).norm(), 1e-12);
  const SE3 M = random_se3(rng);
  // I_a = X^* I_b X^{-1}
  const Eigen::Matrix<double, 6, 6> Ia = M.toDualActionMatrix() * I1.matrix() * M.inverse().toActionMatrix();
  EXPECT_LT((Inertia::transformed(M, I1).matrix() - Ia).norm(), 1e-10);
  EXPECT_GT(I1.kinetic_energy(v), 0.0);
  EXPECT_NEAR(I1.kinetic_energy(v), 0.5 * v.toVector().dot(I1.matrix() * v.toVector()), 1e-12);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> es(I1.matrix());
  EXPECT_GT(es.eigenvalues().minCoeff(), 0.0);
}

TEST(Spatial, CastToJetKeepsValues) {
  std::mt19937 rng(4);
  const SE3 M = random_se3(rng);
  const auto Mj = M.cast<test::Jet8>();
  const Inertia I = sample_models::random_inertia(rng);
  const auto Ij = I.cast<test::Jet8>();
  const Motion m = random_motion(rng);
  const auto f = Ij * Mj.act(m.cast<test::Jet8>());
  const Force fd = I * M.act(m);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(f.linear[k].a, fd.linear[k], 1e-12);
    EXPECT_NEAR(f.angular[k].a, fd.angular[k], 1e-12);
    EXPECT_EQ(f.linear[k].v.norm(), 0.0);
  }
  EXPECT_TRUE(M.cast<float>().cast<double>().isApprox(M, 1e-6));
}

TEST(Spatial, InertiaChecksRejectNonPhysical) {
  EXPECT_THROW(check_inertia(Inertia(-1.0, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity()), "b"),
               std::invalid_argument);
  EXPECT_THROW(check_inertia(Inertia(1.0, Eigen::Vector3d::Zero(), -Eigen::Matrix3d::Identity()), "b"),
               std::invalid_argument);
  EXPECT_THROW(check_inertia(Inertia(1.0, Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 1, 3).asDiagonal()), "b"),
               std::invalid_argument);  // triangle inequality
  Eigen::Matrix3d asym = Eigen::Matrix3d::Identity();
  asym(0, 1) = 0.5;
  EXPECT_THROW(check_inertia(Inertia(1.0, Eigen::Vector3d::Zero(), asym), "b"), std::invalid_argument);
  EXPECT_THROW(check_inertia(Inertia(std::nan(""), Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity()), "b"),
               std::invalid_argument);
  EXPECT_NO_THROW(check_inertia(Inertia(1.0, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Zero()), "point mass"));
  try {
    check_inertia(Inertia(-1.0, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity()), "body 'thigh'");
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("thigh"), std::string::npos);
  }
}
