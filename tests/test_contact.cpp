// Force distribution (eqs. 8-13) against independent solutions of the same QP, and its error paths.
#include <Eigen/LU>
#include <Eigen/QR>

#include "contact_fixtures.hpp"

using namespace mcmotion;

namespace {
struct HumanoidContacts {
  Model model = test::human38();
  std::vector<Contact> contacts = test::humanoid_contacts(model);
  ForceDistribution fd{model, contacts, {"l_knee", "r_knee"}};
};
Eigen::VectorXd stack(const std::vector<Eigen::Vector3d>& f) {
  Eigen::VectorXd x(3 * f.size());
  for (std::size_t i = 0; i < f.size(); ++i) x.segment<3>(3 * i) = f[i];
  return x;
}
}  // namespace

static void check_closed_form(const HumanoidContacts& s) {
  Data data(s.model);
  ForceDistributionData out(s.fd);
  std::mt19937 rng(1);
  for (int trial = 0; trial < 10; ++trial) {
    const int nv = s.model.nv();
    const Eigen::VectorXd q = test::random_vector(nv, rng, 1.0), v = test::random_vector(nv, rng),
                          a = test::random_vector(nv, rng);
    const Eigen::VectorXd beta = (test::random_vector(4, rng).array() + 1.5).matrix();
    const Eigen::Vector2d targets(12.0, -7.5);
    ASSERT_TRUE(s.fd.compute(s.model, data, q, v, a, beta, targets, out)) << out.message;
    // Independent: contact Jacobian from frame Jacobians, dense KKT of the same QP.
    const Eigen::MatrixXd Jc = test::contact_jacobian(s.model, data, s.contacts, q);
    const Eigen::VectorXd D = rnea(s.model, data, q, v, a);
    const std::vector<int> rows = {0, 1, 2, 3, 4, 5, s.model.idx_v("l_knee"), s.model.idx_v("r_knee")};
    const int nr = 8, nf = static_cast<int>(Jc.rows());
    Eigen::MatrixXd C(nr, nf);
    Eigen::VectorXd b(nr);
    for (int r = 0; r < nr; ++r) {
      C.row(r) = Jc.col(rows[r]).transpose();
      b[r] = D[rows[r]] - (r < 6 ? 0.0 : targets[r - 6]);
    }
    Eigen::VectorXd w(nf);
    int i = 0;
    for (int c = 0; c < 4; ++c)
      for (const auto& p : s.contacts[c].points) {
        w.segment<3>(3 * i) << beta[c] * p.alpha, beta[c] * p.alpha, beta[c];
        ++i;
      }
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(nf + nr, nf + nr);
    K.topLeftCorner(nf, nf) = w.asDiagonal();
    K.topRightCorner(nf, nr) = C.transpose();
    K.bottomLeftCorner(nr, nf) = C;
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(nf + nr);
    rhs.tail(nr) = b;
    const Eigen::VectorXd sol = K.fullPivLu().solve(rhs);
    EXPECT_LT((stack(out.forces) - sol.head(nf)).norm(), 1e-9 * (1 + sol.head(nf).norm()));
    EXPECT_LT((out.C - C).norm(), 1e-10);
    // The per-contact form: C_i row r = a_r + w_r × o_i with y_r = (a_r, w_r) in Y, and Ω = C W⁻¹ Cᵀ.
    for (int c = 0, pt = 0; c < 4; ++c)
      for (const auto& p : s.contacts[c].points) {
        for (int r = 0; r < nr; ++r) {
          const Eigen::Vector3d ar = out.Y.block<1, 3>(r, 6 * c).transpose(), wr = out.Y.block<1, 3>(r, 6 * c + 3).transpose();
          EXPECT_LT((C.block<1, 3>(r, 3 * pt).transpose() - (ar + wr.cross(p.offset))).norm(), 1e-10);
        }
        ++pt;
      }
    const Eigen::MatrixXd Omega = C * w.cwiseInverse().asDiagonal() * C.transpose();
    EXPECT_LT((out.Omega - Omega).norm(), 1e-10 * (1 + Omega.norm()));
    // Eqs. 6 and 7 hold; Γ = D - Jc^T F.
    EXPECT_LT(out.residual_base, 1e-10);
    EXPECT_LT(out.residual_constant, 1e-10);
    EXPECT_NEAR(out.tau[s.model.idx_v("l_knee")], 12.0, 1e-10);
    EXPECT_NEAR(out.tau[s.model.idx_v("r_knee")], -7.5, 1e-10);
    EXPECT_LT(out.tau.head(6).cwiseAbs().maxCoeff(), 1e-10);
    EXPECT_LT((out.tau - (D - Jc.transpose() * stack(out.forces))).norm(), 1e-9);
    EXPECT_GE(out.omega_condition, 1.0);
    EXPECT_GE(out.omega_condition_number(), 1.0);
    EXPECT_LT(out.omega_condition_number(), 1e9);
  }
}

TEST(ForceDistribution, ClosedFormEqualsTheKktSolutionAndBalances) { check_closed_form(HumanoidContacts{}); }

// A contact of one point (its M_c has rank 3) and one of two points (rank 5): the factor S_c keeps only the
// positive pivots.
TEST(ForceDistribution, ContactsOfOneAndTwoPointsToo) {
  HumanoidContacts s;
  s.contacts[2].points.resize(1);
  s.contacts[3].points.resize(2);
  s.fd = ForceDistribution(s.model, s.contacts, {"l_knee", "r_knee"});
  check_closed_form(s);
}

TEST(ForceDistribution, UnitWeightsGiveTheMinimumNormSolution) {
  HumanoidContacts s;
  for (auto& c : s.contacts)
    for (auto& p : c.points) p.alpha = 1.0;
  const ForceDistribution fd(s.model, s.contacts, {"l_knee", "r_knee"});
  Data data(s.model);
  ForceDistributionData out(fd);
  std::mt19937 rng(2);
  const int nv = s.model.nv();
  const Eigen::VectorXd q = test::random_vector(nv, rng), v = test::random_vector(nv, rng),
                        a = test::random_vector(nv, rng);
  ASSERT_TRUE(fd.compute(s.model, data, q, v, a, Eigen::VectorXd::Ones(4), Eigen::Vector2d(3.0, 4.0), out));
  const Eigen::VectorXd F = out.C.completeOrthogonalDecomposition().pseudoInverse() * out.b;
  EXPECT_LT((stack(out.forces) - F).norm(), 1e-9 * (1 + F.norm()));
}

TEST(ForceDistribution, BetaMovesInternalForcesButNotTheBalance) {
  HumanoidContacts s;
  Data data(s.model);
  ForceDistributionData o1(s.fd), o2(s.fd);
  std::mt19937 rng(3);
  const int nv = s.model.nv();
  const Eigen::VectorXd q = test::random_vector(nv, rng), v = test::random_vector(nv, rng),
                        a = test::random_vector(nv, rng);
  ASSERT_TRUE(s.fd.compute(s.model, data, q, v, a, Eigen::Vector4d(1, 1, 1, 1), Eigen::Vector2d(20, 20), o1));
  ASSERT_TRUE(s.fd.compute(s.model, data, q, v, a, Eigen::Vector4d(1, 5, 0.2, 3), Eigen::Vector2d(20, 20), o2));
  EXPECT_GT((stack(o1.forces) - stack(o2.forces)).norm(), 1.0);
  EXPECT_LT((o1.C * stack(o1.forces) - o2.C * stack(o2.forces)).norm(), 1e-9);  // same b: same balance
  EXPECT_LT((o1.tau.head(6) - o2.tau.head(6)).norm(), 1e-9);
  // The total contact wrench on the body is the same.
  Eigen::Vector3d f1 = Eigen::Vector3d::Zero(), f2 = f1;
  for (int i = 0; i < s.fd.n_points(); ++i) {
    f1 += o1.world_forces[i];
    f2 += o2.world_forces[i];
  }
  EXPECT_LT((f1 - f2).norm(), 1e-9);
}

TEST(ForceDistribution, HealthyCaseWithoutConstantTorqueJoints) {
  HumanoidContacts s;
  const ForceDistribution fd(s.model, s.contacts);
  Data data(s.model);
  ForceDistributionData out(fd);
  std::mt19937 rng(4);
  const int nv = s.model.nv();
  const Eigen::VectorXd q = test::random_vector(nv, rng), v = test::random_vector(nv, rng),
                        a = test::random_vector(nv, rng);
  ASSERT_TRUE(fd.compute(s.model, data, q, v, a, Eigen::Vector4d::Ones(), Eigen::VectorXd(0), out));
  EXPECT_EQ(fd.n_rows(), 6);
  EXPECT_LT(out.residual_base, 1e-10);
}

TEST(ForceDistribution, StandingSymmetricallyOnTwoFeetCarriesHalfTheWeightEach) {
  const double m = 60.0;
  const Model model = sample_models::free_body(m);
  ModelBuilder b("biped_box");
  const int body = b.add_joint(0, JointModel::floating(), SE3::Identity(), "root_joint", "body",
                               Inertia(m, Eigen::Vector3d::Zero(), Eigen::Vector3d(5, 4, 2).asDiagonal()));
  b.add_frame("l_sole", body, SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0.1, -0.9)));
  b.add_frame("r_sole", body, SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, -0.1, -0.9)));
  const Model biped = b.build();
  std::vector<ContactPoint> sole;
  for (double x : {-0.1, 0.1})
    for (double y : {-0.05, 0.05}) sole.push_back(ContactPoint{Eigen::Vector3d(x, y, 0), 0.7, 1.0});
  const ForceDistribution fd(
      biped, {make_contact(biped, "left", "l_sole", sole), make_contact(biped, "right", "r_sole", sole)});
  Data data(biped);
  ForceDistributionData out(fd);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(6);
  q[2] = 0.9;
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(6);
  ASSERT_TRUE(fd.compute(biped, data, q, zero, zero, Eigen::Vector2d(1, 1), Eigen::VectorXd(0), out));
  double left = 0, right = 0;
  for (int i = 0; i < 4; ++i) {
    left += out.forces[i][2];
    right += out.forces[4 + i][2];
    EXPECT_NEAR(out.forces[i][2], m * 9.81 / 8, 1e-9);
    EXPECT_NEAR(out.forces[i].head<2>().norm(), 0.0, 1e-9);
  }
  EXPECT_NEAR(left, m * 9.81 / 2, 1e-9);
  EXPECT_NEAR(right, m * 9.81 / 2, 1e-9);
  // Each foot's resultant sums its four points (world axes): half the weight, vertical.
  for (int c = 0; c < 2; ++c)
    EXPECT_LT((fd.resultant(out.world_forces, c) - Eigen::Vector3d(0, 0, m * 9.81 / 2)).norm(), 1e-9) << c;
  EXPECT_THROW(fd.resultant(out.world_forces, 2), std::out_of_range);
  // Friction cone values of a purely normal force.
  EXPECT_NEAR(friction_cone<double>(out.forces[0], 0.7), std::pow(0.7 * m * 9.81 / 8, 2), 1e-6);
  EXPECT_GT(unilaterality<double>(out.forces[0], 1.0), 0.0);
  (void)model;
}

TEST(ForceDistribution, FrictionConeAndPyramid) {
  const Eigen::Vector3d F(3.0, 4.0, 10.0);
  EXPECT_NEAR(friction_cone<double>(F, 0.5), 25.0 - 25.0, 1e-12);  // exactly on the cone
  Eigen::VectorXd pyr(4);
  friction_pyramid<double>(F, 0.8, 4, false, pyr);
  EXPECT_NEAR(pyr[0], 8.0 - 3.0, 1e-12);
  EXPECT_NEAR(pyr[1], 8.0 - 4.0, 1e-12);
  EXPECT_NEAR(pyr[2], 8.0 + 3.0, 1e-12);
  // The inscribed pyramid is inside the cone: every force it accepts is in the cone.
  std::mt19937 rng(5);
  for (int k = 0; k < 1000; ++k) {
    const Eigen::Vector3d f = test::random_vector(3, rng) + Eigen::Vector3d(0, 0, 1.0);
    Eigen::VectorXd p(8);
    friction_pyramid<double>(f, 0.6, 8, true, p);
    if (p.minCoeff() >= 0 && f[2] > 0) {
      EXPECT_GE(friction_cone<double>(f, 0.6), -1e-12);
    }
  }
  EXPECT_THROW(friction_pyramid<double>(F, 0.8, 2, true, pyr), std::invalid_argument);
}

TEST(ForceDistribution, BadInputIsReported) {
  HumanoidContacts s;
  // The neck has no contact below it: eq. 7 cannot hold.
  try {
    ForceDistribution bad(s.model, s.contacts, {"neck_x"});
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'neck_x' is not in a closed kinematic chain"), std::string::npos) << e.what();
  }
  // With only foot contacts, the pelvis-to-foot chain does not close: every contact is below the hip.
  const std::vector<Contact> feet(s.contacts.begin(), s.contacts.begin() + 1);
  EXPECT_THROW(ForceDistribution(s.model, feet, {"l_knee"}), std::invalid_argument);
  EXPECT_THROW(ForceDistribution(s.model, {}, {}), std::invalid_argument);
  EXPECT_THROW(ForceDistribution(s.model, s.contacts, {"no_such_joint"}), std::invalid_argument);
  EXPECT_THROW(ForceDistribution(s.model, s.contacts, {"root_joint_tx"}), std::invalid_argument);
  EXPECT_THROW(make_contact(s.model, "c", "no_frame", {ContactPoint{}}), std::invalid_argument);
  EXPECT_THROW(make_contact(s.model, "c", "l_hand", {ContactPoint{Eigen::Vector3d::Zero(), -0.1, 1.0}}),
               std::invalid_argument);
  EXPECT_THROW(make_contact(s.model, "c", "l_hand", {ContactPoint{Eigen::Vector3d::Zero(), 0.5, 0.0}}),
               std::invalid_argument);
  EXPECT_THROW(make_contact(s.model, "c", "l_hand", {}), std::invalid_argument);
  Data data(s.model);
  ForceDistributionData out(s.fd);
  const Eigen::VectorXd z = Eigen::VectorXd::Zero(s.model.nv());
  EXPECT_THROW(s.fd.compute(s.model, data, z, z, z, Eigen::Vector4d(1, -1, 1, 1), Eigen::Vector2d(0, 0), out),
               std::invalid_argument);
  EXPECT_THROW(s.fd.compute(s.model, data, z, z, z, Eigen::Vector3d(1, 1, 1), Eigen::Vector2d(0, 0), out),
               std::invalid_argument);
  EXPECT_THROW(s.fd.compute(s.model, data, z, z, z, Eigen::Vector4d(1, 1, 1, 1), Eigen::Vector3d(0, 0, 0), out),
               std::invalid_argument);
  // A single point contact cannot balance a floating body (Omega has rank 3): reported, no NaN.
  const std::vector<Contact> one = {make_contact(s.model, "hand", "l_hand", {ContactPoint{}})};
  const ForceDistribution fd1(s.model, one);
  ForceDistributionData out1(fd1);
  EXPECT_FALSE(fd1.compute(s.model, data, z, z, z, Eigen::VectorXd::Ones(1), Eigen::VectorXd(0), out1));
  EXPECT_NE(out1.message.find("singular"), std::string::npos) << out1.message;
  EXPECT_TRUE(out1.forces[0].allFinite());
  EXPECT_GT(out1.omega_condition, 1e12);
}

TEST(Friction, SmoothConeIsTheSecondOrderConeShiftedByDelta) {
  const double mu = 0.8, delta = 1e-3;
  for (const Eigen::Vector3d& F :
       {Eigen::Vector3d(3, 4, 10), Eigen::Vector3d(6, 8, 10), Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(1, 0, -1)}) {
    const double exact = mu * F.z() - F.head<2>().norm();
    const double smooth = friction_cone_smooth<double>(F, mu, delta);
    EXPECT_LE(smooth, exact);  // conservative
    EXPECT_NEAR(smooth, exact, delta + 1e-15);
    if (std::abs(exact) > delta) EXPECT_EQ(smooth > 0, friction_cone<double>(F, mu) > 0 && F.z() > 0);
  }
  // Its gradient stays of order one at a vanishing force (the quadratic form's vanishes).
  using J = ceres::Jet<double, 3>;
  const Vector3Tpl<J> F(J(1e-9, 0), J(0.0, 1), J(1e-9, 2));
  const J c = friction_cone_smooth<J>(F, J(mu), J(delta));
  EXPECT_NEAR(c.v[2], mu, 1e-12);
  EXPECT_LT(friction_cone<J>(F, J(mu)).v.norm(), 1e-8);
}
