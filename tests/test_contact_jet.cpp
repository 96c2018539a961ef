// Jet derivatives of the distributed forces and torques with respect to q, v, a and beta.
#include "contact_fixtures.hpp"

using namespace mcmotion;
using test::Jet8;

TEST(ForceDistributionJet, DerivativesMatchCentralDifferences) {
  const Model model = test::human38();
  const auto contacts = test::humanoid_contacts(model);
  const ForceDistribution fd(model, contacts, {"l_knee", "r_knee"});
  const auto mj = model.cast<Jet8>();
  std::vector<ContactTpl<Jet8>> cj;
  for (const auto& c : contacts) cj.push_back(c.cast<Jet8>());
  const ForceDistributionTpl<Jet8> fdj(mj, cj, {"l_knee", "r_knee"});
  Data data(model);
  DataTpl<Jet8> dj(mj);
  ForceDistributionData out(fd);
  ForceDistributionDataTpl<Jet8> outj(fdj);
  const int nv = model.nv();
  std::mt19937 rng(1);
  Eigen::VectorXd x(3 * nv + 4);  // q, v, a, beta
  x << test::random_vector(nv, rng), test::random_vector(nv, rng), test::random_vector(nv, rng),
      (test::random_vector(4, rng).array() + 2.0).matrix();
  const Eigen::Vector2d targets(15.0, 25.0);
  auto eval = [&](const Eigen::VectorXd& y) {
    EXPECT_TRUE(
        fd.compute(model, data, y.segment(0, nv), y.segment(nv, nv), y.segment(2 * nv, nv), y.tail(4), targets, out));
    Eigen::VectorXd r(3 * fd.n_points() + nv);
    for (int i = 0; i < fd.n_points(); ++i) r.segment<3>(3 * i) = out.forces[i];
    r.tail(nv) = out.tau;
    return r;
  };
  const Eigen::VectorXd y0 = eval(x);
  const int m = static_cast<int>(y0.size());
  double worst = 0, scale = 1;
  // A sample of directions covering q, v, a and beta (all 118 would be slow in a unit test).
  std::vector<int> dirs;
  for (int k = 0; k < 3 * nv + 4; k += 5) dirs.push_back(k);
  for (int k = 3 * nv; k < 3 * nv + 4; ++k) dirs.push_back(k);
  for (std::size_t c0 = 0; c0 < dirs.size(); c0 += 8) {
    Eigen::Matrix<Jet8, Eigen::Dynamic, 1> xj = x.cast<Jet8>();
    for (std::size_t k = 0; k < 8 && c0 + k < dirs.size(); ++k) xj[dirs[c0 + k]].v[k] = 1.0;
    const Eigen::Matrix<Jet8, Eigen::Dynamic, 1> Tj = targets.cast<Jet8>();
    ASSERT_TRUE(
        fdj.compute(mj, dj, xj.segment(0, nv), xj.segment(nv, nv), xj.segment(2 * nv, nv), xj.tail(4), Tj, outj));
    for (std::size_t k = 0; k < 8 && c0 + k < dirs.size(); ++k) {
      const double h = 1e-6;
      Eigen::VectorXd xp = x, xm = x;
      xp[dirs[c0 + k]] += h;
      xm[dirs[c0 + k]] -= h;
      const Eigen::VectorXd fdiff = (eval(xp) - eval(xm)) / (2 * h);
      for (int i = 0; i < m; ++i) {
        const double jet =
            i < 3 * fd.n_points() ? outj.forces[i / 3][i % 3].v[k] : outj.tau[i - 3 * fd.n_points()].v[k];
        worst = std::max(worst, std::abs(jet - fdiff[i]));
        scale = std::max(scale, std::abs(fdiff[i]));
      }
    }
  }
  EXPECT_LT(worst, 1e-5 * scale);
  // The constant-torque rows are exact in the derivative parts too: d(Gamma_e) = 0.
  for (int k = 0; k < 8; ++k) EXPECT_NEAR(outj.tau[model.idx_v("l_knee")].v[k], 0.0, 1e-9);
}

TEST(ForceDistributionJet, SolveAlongDynamicsEqualsTheFullJetSolve) {
  // Directions that move D only: the affine shortcut (double factorization, N right-hand sides) and the
  // effects-reusing solve must give the Jet solve's values and derivative parts.
  const Model model = test::human38();
  const auto contacts = test::humanoid_contacts(model);
  const ForceDistribution fd(model, contacts, {"l_knee", "r_knee"});
  const auto mj = model.cast<Jet8>();
  const ForceDistributionTpl<Jet8> fdj(mj, cast_contacts<Jet8>(contacts), {"l_knee", "r_knee"});
  const int nv = model.nv();
  std::mt19937 rng(2);
  const Eigen::VectorXd q = test::random_vector(nv, rng), v = test::random_vector(nv, rng),
                        a = test::random_vector(nv, rng);
  const Eigen::VectorXd beta = (test::random_vector(4, rng).array() + 2.0).matrix();
  const Eigen::Vector2d targets(15.0, 25.0);
  Data data(model);
  ForceDistributionData base(fd);
  ASSERT_TRUE(fd.compute(model, data, q, v, a, beta, targets, base));
  Eigen::Matrix<Jet8, Eigen::Dynamic, 1> Dj = data.tau.cast<Jet8>();
  for (int i = 0; i < nv; ++i)
    for (int d = 0; d < 8; ++d) Dj[i].v[d] = std::sin(1.0 + i + 3.0 * d);  // arbitrary derivative parts
  const Eigen::Matrix<Jet8, Eigen::Dynamic, 1> bj = beta.cast<Jet8>(), tj = targets.cast<Jet8>();
  DataTpl<Jet8> dj(mj);
  compute_joint_jacobians<Jet8>(mj, dj, q.cast<Jet8>());
  ForceDistributionDataTpl<Jet8> full(fdj), along(fdj), reuse(fdj);
  ASSERT_TRUE(fdj.solve(mj, dj, Dj, bj, tj, full));
  fdj.compute_effects(mj, dj, along);
  fdj.compute_effects(mj, dj, reuse);
  ASSERT_TRUE(fdj.solve_along_dynamics(mj, dj, Dj, bj, base, along));
  ASSERT_TRUE(fdj.solve_from_effects(mj, dj, Dj, bj, tj, reuse, false));
  double worst = 0.0, scale = 1.0;
  auto compare = [&](const Jet8& x, const Jet8& y) {
    worst = std::max({worst, std::abs(x.a - y.a), (x.v - y.v).cwiseAbs().maxCoeff()});
    scale = std::max(scale, x.v.cwiseAbs().maxCoeff());
  };
  for (const auto* out : {&along, &reuse}) {
    for (int i = 0; i < fd.n_points(); ++i)
      for (int c = 0; c < 3; ++c)
        compare(full.forces[i][c], out->forces[i][c]), compare(full.world_forces[i][c], out->world_forces[i][c]);
    for (int k = 0; k < nv; ++k) compare(full.tau[k], out->tau[k]);
  }
  EXPECT_LT(worst, 1e-10 * scale);
  // A failed base solve is passed on, not hidden.
  ForceDistributionData failed(fd);
  failed.ok = false;
  failed.message = "Omega is singular";
  EXPECT_FALSE(fdj.solve_along_dynamics(mj, dj, Dj, bj, failed, along));
  EXPECT_EQ(along.message, "Omega is singular");
}

// Contact placement residual (every orientation mode): zero on target; a turn about the hinge axis (y) is
// free for Hinge and not for Yaw/Normal; a turn about x is not free for Hinge; Jet rows match central
// differences in q.
TEST(ContactPlacementResidual, OrientationModesOnTargetOffTargetAndDerivatives) {
  const Model model = test::human38();
  const auto mj = model.cast<Jet8>();
  Data data(model);
  DataTpl<Jet8> dj(mj);
  std::mt19937 rng(7);
  const int nv = model.nv();
  const Eigen::VectorXd q = test::random_vector(nv, rng, 0.5);
  forward_kinematics(model, data, q);
  const auto& fr = model.frame(model.frame_id("l_hand"));
  const SE3 oMc = data.oMi[fr.body] * fr.body_T_frame;
  auto turned = [&](const Eigen::Vector3d& axis, double angle) {
    return SE3(oMc.rotation * Eigen::AngleAxisd(angle, axis).toRotationMatrix(), oMc.translation);
  };
  auto residual = [&](const Contact& c, const Eigen::VectorXd& y) {
    forward_kinematics(model, data, y);
    Eigen::VectorXd r(contact_placement_dim(c));
    contact_placement_residual(model, data, c, r);
    return r;
  };
  for (OrientationMatch o :
       {OrientationMatch::None, OrientationMatch::Normal, OrientationMatch::Yaw, OrientationMatch::Hinge}) {
    SCOPED_TRACE(static_cast<int>(o));
    const Contact on = make_contact(model, "hand", "l_hand", {ContactPoint{}}, oMc, o);
    EXPECT_EQ(contact_placement_dim(on), o == OrientationMatch::None ? 3 : (o == OrientationMatch::Yaw ? 6 : 5));
    EXPECT_LT(residual(on, q).norm(), 1e-12);
    const double about_y =
        residual(make_contact(model, "hand", "l_hand", {ContactPoint{}}, turned(Eigen::Vector3d::UnitY(), 0.3), o), q)
            .norm();
    const double about_x =
        residual(make_contact(model, "hand", "l_hand", {ContactPoint{}}, turned(Eigen::Vector3d::UnitX(), 0.3), o), q)
            .norm();
    if (o == OrientationMatch::None || o == OrientationMatch::Hinge) {
      EXPECT_LT(about_y, 1e-12);
    } else {
      EXPECT_NEAR(about_y, std::sin(0.3), 1e-12);
    }
    if (o == OrientationMatch::None) {
      EXPECT_LT(about_x, 1e-12);
    } else {
      EXPECT_NEAR(about_x, std::sin(0.3), 1e-12);
    }
    // Derivatives off target (a generic placement) against central differences.
    const Contact c =
        make_contact(model, "hand", "l_hand", {ContactPoint{}}, turned(Eigen::Vector3d(1, 2, 3).normalized(), 0.4), o);
    const ContactTpl<Jet8> cj = c.cast<Jet8>();
    double worst = 0;
    for (int c0 = 0; c0 < nv; c0 += 8) {
      Eigen::Matrix<Jet8, Eigen::Dynamic, 1> qj = q.cast<Jet8>();
      for (int k = 0; k < 8 && c0 + k < nv; ++k) qj[c0 + k].v[k] = 1.0;
      forward_kinematics(mj, dj, qj);
      Eigen::Matrix<Jet8, Eigen::Dynamic, 1> rj(contact_placement_dim(c));
      contact_placement_residual(mj, dj, cj, rj);
      for (int k = 0; k < 8 && c0 + k < nv; ++k) {
        const double h = 1e-6;
        Eigen::VectorXd qp = q, qm = q;
        qp[c0 + k] += h;
        qm[c0 + k] -= h;
        const Eigen::VectorXd fdiff = (residual(c, qp) - residual(c, qm)) / (2 * h);
        for (int i = 0; i < rj.size(); ++i) worst = std::max(worst, std::abs(rj[i].v[k] - fdiff[i]));
      }
    }
    EXPECT_LT(worst, 1e-7);
  }
}
