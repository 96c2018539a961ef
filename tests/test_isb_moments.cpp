// Shoulder and elbow moments in the ISB joint coordinate systems (human/isb_moments.hpp) and the contact
// forces as rnea's external forces (contact/external_forces.hpp): the components recompose the moment, the
// moment projected on the joint axes gives the model's joint torques (a second computation: the force
// distribution's Γ = ID − Jᵀ F), closed forms of a static arm, and the errors.
#include <Eigen/LU>

#include <mcmotion/contact/external_forces.hpp>
#include <mcmotion/human/isb_moments.hpp>

#include "test_utils.hpp"

using namespace mcmotion;
using namespace mcmotion::human;

namespace {

const std::vector<std::string>& sides() {
  static const std::vector<std::string> s = {"l_", "r_"};
  return s;
}

/// Feet (sole corners) and palms (palm corners) held where they are at q.
std::vector<Contact> feet_and_hands(const HumanModel& h, const Eigen::VectorXd& q) {
  Data d(h.model);
  forward_kinematics(h.model, d, q);
  update_frame_placements(h.model, d);
  std::vector<Contact> c;
  for (const auto& s : sides()) {
    c.push_back(make_contact(h.model, s + "foot", s + "sole", sole_corners(h, s, 0.8, 1.0),
                             d.oMf[h.model.frame_id(s + "sole")]));
    c.push_back(make_contact(h.model, s + "hand", s + "palm", palm_corners(h, s, 0.8, 1.0),
                             d.oMf[h.model.frame_id(s + "palm")]));
  }
  return c;
}

}  // namespace

TEST(IsbMoments, ComponentsRecomposeTheMomentAndItsProjectionsAreTheJointTorques) {
  const HumanModel h = build_model(Subject{});
  const Model& m = h.model;
  std::mt19937 rng(7);
  for (int trial = 0; trial < 8; ++trial) {
    const Eigen::VectorXd q = h.sitting + test::random_vector(m.nv(), rng, 0.4);
    const Eigen::VectorXd v = test::random_vector(m.nv(), rng), a = test::random_vector(m.nv(), rng);
    const ForceDistribution fd(m, feet_and_hands(h, q), {"l_knee", "r_knee"});
    ForceDistributionData out(fd);
    Data d(m);
    ASSERT_TRUE(fd.compute(m, d, q, v, a, Eigen::VectorXd::Ones(4), Eigen::Vector2d(-20, -20), out));
    // The distribution's torques Γ = ID − Jᵀ F against rnea with the forces as external wrenches.
    Data d2(m);
    compute_joint_jacobians(m, d2, q);  // and the body placements
    const Eigen::VectorXd tau = rnea(m, d2, q, v, a, contact_external_forces(m, d2, fd, out.world_forces));
    ASSERT_EQ(out.tau.size(), m.nv());
    EXPECT_LT((tau - out.tau).cwiseAbs().maxCoeff(), 1e-9 * (1 + out.tau.cwiseAbs().maxCoeff())) << trial;
    EXPECT_NEAR(tau[m.idx_v("l_knee")], -20.0, 1e-8);
    for (const auto& s : sides()) {
      const JcsMoment sh = shoulder_moment_isb(h, d2, s), el = elbow_moment_isb(h, d2, s);
      for (const JcsMoment* j : {&sh, &el}) {
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(j->axes.col(k).norm(), 1.0, 1e-12);
        EXPECT_NEAR(j->axes.col(1).dot(j->axes.col(0)), 0.0, 1e-12);
        EXPECT_NEAR(j->axes.col(1).dot(j->axes.col(2)), 0.0, 1e-12);
        EXPECT_NEAR(j->sin_e1_e3, j->axes.col(2).cross(j->axes.col(0)).norm(), 1e-12);
        const double sign = s == "r_" ? 1.0 : -1.0;
        EXPECT_EQ(j->anatomical[0], j->projections[0]);
        EXPECT_EQ(j->anatomical[1], sign * j->projections[1]);
        EXPECT_EQ(j->anatomical[2], sign * j->projections[2]);
      }
      // Recomposition with the reciprocal basis: the shoulder's moment is the humerus joint's transmitted
      // moment; and the joint power of any JCS angle rates is Σ m_i θ̇_i.
      const Eigen::Vector3d Msh = joint_moment_world(d2, m.body_id(s + "upper_arm"));
      const Eigen::Vector3d back = sh.axes.transpose().fullPivLu().solve(sh.projections);
      EXPECT_LT((back - Msh).norm(), 1e-9 * (1 + Msh.norm()) / sh.sin_e1_e3);
      const Eigen::Vector3d rates = test::random_vector(3, rng);
      EXPECT_NEAR(Msh.dot(sh.axes * rates), sh.projections.dot(rates), 1e-9 * (1 + Msh.norm()));
      // Its projections on the three shoulder axes (the Jacobian's angular rows) are the Euler-coordinate
      // torques; the elbow moment's on the hinge and the pronation axis are those joints' torques.
      for (const char* c : {"shoulder_flexion", "shoulder_abduction", "shoulder_rotation"}) {
        const int k = m.idx_v(s + c);
        EXPECT_NEAR(d2.J.col(k).tail<3>().dot(Msh), out.tau[k], 1e-8 * (1 + Msh.norm())) << s + c;
      }
      const Eigen::Vector3d Mel = joint_moment_world(d2, m.body_id(s + "forearm"));
      for (const char* c : {"elbow", "pronation"}) {
        const int k = m.idx_v(s + c);
        EXPECT_NEAR(d2.J.col(k).tail<3>().dot(Mel), out.tau[k], 1e-8 * (1 + Mel.norm())) << s + c;
      }
      // The elbow's JCS is orthonormal here (hinge = humerus Z, forearm axis perpendicular to it): flexion is
      // the elbow coordinate's torque (flexion-positive) and pronation the pronation coordinate's torque.
      EXPECT_NEAR(el.axes.col(0).dot(el.axes.col(2)), 0.0, 1e-12);
      EXPECT_NEAR(el.anatomical[0], out.tau[m.idx_v(s + "elbow")], 1e-8 * (1 + Mel.norm())) << s;
      EXPECT_NEAR(el.anatomical[2], out.tau[m.idx_v(s + "pronation")], 1e-8 * (1 + Mel.norm())) << s;
    }
  }
}

TEST(IsbMoments, ArmsHeldForwardStaticallyNeedFlexionMomentsOfTheArmsWeightEqualOnBothSides) {
  const HumanModel h = build_model(Subject{});
  const Model& m = h.model;
  Eigen::VectorXd q = h.standing;
  for (const auto& s : sides()) q[m.idx_v(s + "shoulder_flexion")] = M_PI / 2;  // arms horizontal, forward
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(m.nv());
  Data d(m);
  forward_kinematics(m, d, q);
  rnea(m, d, q, zero, zero, std::vector<Force>(m.nbodies(), Force::Zero()));
  const double g = -m.gravity().linear.z();
  for (const auto& s : sides()) {
    // Closed form: the weight of the segments beyond the joint times their centres' lever arms.
    auto moment_of = [&](const std::vector<std::string>& bodies, const Eigen::Vector3d& centre) {
      double M = 0;
      for (const auto& b : bodies) {
        const int i = m.body_id(b);
        M += m.inertia(i).mass * g * (d.oMi[i].act(m.inertia(i).lever).x() - centre.x());
      }
      return M;
    };
    const Eigen::Vector3d shoulder = d.oMi[m.body_id(s + "upper_arm")].translation,
                          elbow = d.oMi[m.body_id(s + "forearm")].translation;
    const double Msh = moment_of({s + "upper_arm", s + "forearm", s + "hand"}, shoulder),
                 Mel = moment_of({s + "forearm", s + "hand"}, elbow);
    ASSERT_GT(Msh, 5.0);
    const JcsMoment sh = shoulder_moment_isb(h, d, s), el = elbow_moment_isb(h, d, s);
    EXPECT_NEAR(sh.anatomical[0], Msh, 1e-9) << s;  // flexion holds the arm up
    EXPECT_NEAR(sh.anatomical[1], 0.0, 1e-9) << s;
    EXPECT_NEAR(sh.anatomical[2], 0.0, 1e-9) << s;
    EXPECT_NEAR(el.anatomical[0], Mel, 1e-9) << s;
    EXPECT_NEAR(el.anatomical[1], 0.0, 1e-9) << s;
    EXPECT_NEAR(el.anatomical[2], 0.0, 1e-9) << s;
  }
  // Hanging arms: no shoulder or elbow moment.
  forward_kinematics(m, d, h.standing);
  rnea(m, d, h.standing, zero, zero, std::vector<Force>(m.nbodies(), Force::Zero()));
  for (const auto& s : sides()) {
    EXPECT_LT(shoulder_moment_isb(h, d, s).anatomical.norm(), 1e-9) << s;
    EXPECT_LT(elbow_moment_isb(h, d, s).anatomical.norm(), 1e-9) << s;
  }
}

TEST(IsbMoments, AnatomicalSignsAreTheSameOnBothSidesAndSingularSystemsAreRefused) {
  // Arm hanging, thorax upright: e1 = right, e3 = up, e2 = forward. A moment about the forward axis turns a
  // hanging right arm towards the midline (adduction) and a left one away from it (abduction).
  const Eigen::Vector3d right(0, -1, 0), up(0, 0, 1);
  const JcsMoment r = jcs_moment<double>(right, up, Eigen::Vector3d(3, -5, 2), 1.0, "r"),
                  l = jcs_moment<double>(right, up, Eigen::Vector3d(3, -5, 2), -1.0, "l");
  EXPECT_TRUE(r.anatomical.isApprox(Eigen::Vector3d(5, 3, 2), 1e-14));
  EXPECT_TRUE(l.anatomical.isApprox(Eigen::Vector3d(5, -3, -2), 1e-14));
  EXPECT_TRUE(r.axes.col(1).isApprox(Eigen::Vector3d(1, 0, 0), 1e-14));
  // Non-orthogonal axes: the components are the moment about each axis (projections), bounded by |M| however
  // close e3 comes to e1, and the reciprocal basis recomposes the moment.
  const Eigen::Vector3d M(1, 2, 3);
  for (const double angle : {0.6, 1e-3, 1e-7}) {  // e3 tilted `angle` rad from e1 (a 90° abduction)
    const Eigen::Vector3d e3 = std::cos(angle) * right + std::sin(angle) * up;
    const JcsMoment n = jcs_moment<double>(right, e3, M, 1.0, "n");
    EXPECT_NEAR(n.sin_e1_e3, std::sin(angle), 1e-15);
    EXPECT_NEAR(n.projections[0], right.dot(M), 1e-14);
    EXPECT_NEAR(n.projections[2], e3.dot(M), 1e-14);
    EXPECT_LE(n.projections.cwiseAbs().maxCoeff(), M.norm());
    if (angle > 1e-4) {
      EXPECT_LT((n.axes.transpose().fullPivLu().solve(n.projections) - M).norm(), 1e-12 / std::sin(angle));
    }
  }
  EXPECT_THROW(jcs_moment<double>(right, -right, Eigen::Vector3d(1, 2, 3), 1.0, "x"), std::domain_error);
  const HumanModel h = build_model(Subject{});
  Data d(h.model);
  EXPECT_THROW(shoulder_moment_isb(h, d, "left"), std::invalid_argument);
  EXPECT_THROW(elbow_moment_isb(h, d, "R_"), std::invalid_argument);
  const ForceDistribution fd(h.model, feet_and_hands(h, h.sitting));
  EXPECT_THROW(contact_external_forces(h.model, d, fd, std::vector<Eigen::Vector3d>(3)), std::invalid_argument);
}
