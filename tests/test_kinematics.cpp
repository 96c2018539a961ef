// Kinematics against finite differences: frame Jacobians, J-dot v, accelerations, centre of mass.
#include "test_utils.hpp"

using namespace mcmotion;

namespace {
std::vector<Model> models() { return {test::human38(), sample_models::all_joints_tree(13, 5)}; }
std::vector<std::string> test_frames(const Model& m) {
  if (m.has_frame("r_hand")) return {"r_hand", "l_foot", "head", "pelvis", "torso"};
  return {"tool0", "tool1", "tip0", "body1_4", "base"};
}
}  // namespace

TEST(Kinematics, FrameJacobianMatchesFiniteDifferencesOfPlacement) {
  std::mt19937 rng(1);
  for (const Model& model : models()) {
    Data data(model);
    const Eigen::VectorXd q = test::random_vector(model.nv(), rng, 1.5), v = test::random_vector(model.nv(), rng);
    for (const auto& name : test_frames(model)) {
      const int f = model.frame_id(name);
      Eigen::MatrixXd Jw(6, model.nv()), Jl(6, model.nv()), Jlwa(6, model.nv());
      compute_joint_jacobians(model, data, q);
      frame_jacobian(model, data, f, ReferenceFrame::World, Jw);
      frame_jacobian(model, data, f, ReferenceFrame::Local, Jl);
      frame_jacobian(model, data, f, ReferenceFrame::LocalWorldAligned, Jlwa);
      const SE3 oMf = frame_placement(model, data, f);
      const double h = 1e-6;
      const Eigen::VectorXd qp = q + h * v, qm = q - h * v;
      forward_kinematics(model, data, qp);
      const SE3 Mp = frame_placement(model, data, f);
      forward_kinematics(model, data, qm);
      const SE3 Mm = frame_placement(model, data, f);
      const Eigen::Vector3d vel = (Mp.translation - Mm.translation) / (2 * h);
      const Eigen::Vector3d w = test::angular_from_rotations(Mp.rotation, Mm.rotation, h);
      EXPECT_LT(((Jlwa * v).head<3>() - vel).norm(), 1e-7) << name;
      EXPECT_LT(((Jlwa * v).tail<3>() - w).norm(), 1e-7) << name;
      EXPECT_LT(((Jl * v).head<3>() - oMf.rotation.transpose() * vel).norm(), 1e-7) << name;
      EXPECT_LT(((Jw * v) - oMf.act(Motion(Jl * v)).toVector()).norm(), 1e-10) << name;
      // frame_velocity agrees with J v in every reference frame
      forward_kinematics(model, data, q, v);
      for (auto rf : {ReferenceFrame::Local, ReferenceFrame::LocalWorldAligned, ReferenceFrame::World}) {
        Eigen::MatrixXd J(6, model.nv());
        frame_jacobian(model, data, f, rf, J);
        EXPECT_LT((frame_velocity(model, data, f, rf).toVector() - J * v).norm(), 1e-10) << name;
      }
    }
  }
}

TEST(Kinematics, JdotVMatchesFiniteDifferences) {
  std::mt19937 rng(2);
  for (const Model& model : models()) {
    Data data(model);
    const Eigen::VectorXd q = test::random_vector(model.nv(), rng, 1.5), v = test::random_vector(model.nv(), rng);
    for (const auto& name : test_frames(model)) {
      const int f = model.frame_id(name);
      for (auto rf : {ReferenceFrame::Local, ReferenceFrame::LocalWorldAligned, ReferenceFrame::World}) {
        // d/dt [J(q + t v) v] at t = 0
        const Eigen::VectorXd fd = test::central_difference([&](double t) {
          Eigen::MatrixXd J(6, model.nv());
          const Eigen::VectorXd qt = q + t * v;
          compute_frame_jacobian(model, data, qt, f, rf, J);
          return Eigen::VectorXd(J * v);
        });
        forward_kinematics(model, data, q, v);
        EXPECT_LT((frame_jdot_v(model, data, f, rf).toVector() - fd).norm(), 1e-6) << name << " rf " << int(rf);
      }
    }
  }
}

TEST(Kinematics, AccelerationsMatchFiniteDifferencesOfVelocities) {
  std::mt19937 rng(3);
  for (const Model& model : models()) {
    Data data(model);
    const Eigen::VectorXd q = test::random_vector(model.nv(), rng, 1.5), v = test::random_vector(model.nv(), rng),
                          a = test::random_vector(model.nv(), rng);
    for (const auto& name : test_frames(model)) {
      const int f = model.frame_id(name);
      for (auto rf : {ReferenceFrame::Local, ReferenceFrame::LocalWorldAligned}) {
        // velocity of the frame origin (and angular velocity) along q(t) = q + t v + t^2/2 a, v(t) = v + t a
        const Eigen::VectorXd fd = test::central_difference([&](double t) {
          const Eigen::VectorXd qt = q + t * v + 0.5 * t * t * a, vt = v + t * a;
          forward_kinematics(model, data, qt, vt);
          return Eigen::VectorXd(frame_velocity(model, data, f, rf).toVector());
        });
        forward_kinematics(model, data, q, v, a);
        if (rf == ReferenceFrame::Local) {
          EXPECT_LT((frame_acceleration(model, data, f, rf).toVector() - fd).norm(), 1e-6) << name;
        } else {
          EXPECT_LT((frame_classical_acceleration(model, data, f, rf).toVector() - fd).norm(), 1e-6) << name;
        }
        // a = J a + Jdot v
        Eigen::MatrixXd J(6, model.nv());
        compute_joint_jacobians(model, data, q);
        frame_jacobian(model, data, f, rf, J);
        forward_kinematics(model, data, q, v, a);
        const Motion jdv = frame_jdot_v(model, data, f, rf);
        const Motion acc = rf == ReferenceFrame::Local ? frame_acceleration(model, data, f, rf)
                                                       : frame_classical_acceleration(model, data, f, rf);
        EXPECT_LT((acc.toVector() - J * a - jdv.toVector()).norm(), 1e-10) << name;
      }
      // Local classical acceleration is the world-aligned one rotated into the frame.
      forward_kinematics(model, data, q, v, a);
      const Matrix3Tpl<double> R = frame_placement(model, data, f).rotation;
      EXPECT_LT((frame_classical_acceleration(model, data, f, ReferenceFrame::Local).linear -
                 R.transpose() * frame_classical_acceleration(model, data, f, ReferenceFrame::LocalWorldAligned).linear)
                    .norm(),
                1e-10);
    }
  }
}

TEST(Kinematics, CenterOfMassJacobianAndVelocity) {
  std::mt19937 rng(4);
  for (const Model& model : models()) {
    Data data(model);
    const Eigen::VectorXd q = test::random_vector(model.nv(), rng, 1.5), v = test::random_vector(model.nv(), rng);
    const Eigen::MatrixXd Jcom = jacobian_center_of_mass(model, data, q);
    const Eigen::VectorXd fd = test::central_difference([&](double t) {
      const Eigen::VectorXd qt = q + t * v;
      return Eigen::VectorXd(center_of_mass(model, data, qt));
    });
    EXPECT_LT((Jcom * v - fd).norm(), 1e-8);
    center_of_mass(model, data, q, v);
    EXPECT_LT((data.vcom - Jcom * v).norm(), 1e-10);
    // Independent sum over bodies
    forward_kinematics(model, data, q);
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int b = 1; b < model.nbodies(); ++b) c += model.inertia(b).mass * data.oMi[b].act(model.inertia(b).lever);
    EXPECT_LT((c / model.total_mass() - center_of_mass(model, data, q)).norm(), 1e-12);
  }
}

TEST(Kinematics, RneaAndJacobiansInOnePassEqualsTheTwoAlgorithms) {
  std::mt19937 rng(5);
  for (const Model& model : models()) {
    Data d1(model), d2(model);
    const Eigen::VectorXd q = test::random_vector(model.nv(), rng, 1.5), v = test::random_vector(model.nv(), rng),
                          a = test::random_vector(model.nv(), rng);
    const Eigen::VectorXd tau = rnea(model, d1, q, v, a);
    compute_joint_jacobians(model, d1, q);
    EXPECT_LT((rnea_and_jacobians(model, d2, q, v, a) - tau).norm(), 1e-12);
    EXPECT_LT((d2.J - d1.J).norm(), 1e-12);
    for (int b = 1; b < model.nbodies(); ++b) EXPECT_TRUE(d2.oMi[b].isApprox(d1.oMi[b], 1e-12));
  }
}

TEST(Kinematics, SizeErrorsAreReported) {
  const Model model = sample_models::double_pendulum();
  Data data(model);
  const Eigen::VectorXd q3 = Eigen::VectorXd::Zero(3), q2 = Eigen::VectorXd::Zero(2);
  EXPECT_THROW(forward_kinematics(model, data, q3), std::invalid_argument);
  EXPECT_THROW(rnea(model, data, q2, q2, q3), std::invalid_argument);
  EXPECT_THROW(crba(model, data, q3), std::invalid_argument);
  EXPECT_THROW(rnea_and_jacobians(model, data, q2, q3, q2), std::invalid_argument);
  EXPECT_THROW(frame_velocity(model, data, 99), std::invalid_argument);
  Eigen::MatrixXd J(6, 3);
  compute_joint_jacobians(model, data, q2);
  EXPECT_THROW(frame_jacobian(model, data, 1, ReferenceFrame::Local, J), std::invalid_argument);
  const Model other = sample_models::pendulum();
  Data wrong(other);
  EXPECT_THROW(rnea(model, wrong, q2, q2, q2), std::invalid_argument);
  std::vector<Force> fext(2, Force::Zero());
  EXPECT_THROW(rnea(model, data, q2, q2, q2, fext), std::invalid_argument);
  try {
    rnea(model, data, q2, q2, q3);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("a has size 3, expected 2"), std::string::npos) << e.what();
  }
}
