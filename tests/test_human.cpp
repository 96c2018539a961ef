// The Table II-A human model built from de Leva (1996).
#include "test_utils.hpp"

using namespace mcmotion;
using namespace mcmotion::human;

TEST(Anthropometry, MassFractionsSumToOneHundredPercent) {
  EXPECT_NEAR(total_mass_percent(Sex::Male), 100.0, 1e-9);
  EXPECT_NEAR(total_mass_percent(Sex::Female), 99.99, 1e-9);
  // Trunk subsegments add up to de Leva's whole trunk (mass and suprasternale -> mid-hip length).
  for (Sex s : {Sex::Male, Sex::Female}) {
    const auto& t = de_leva_table(s);
    EXPECT_NEAR(t[kUpperTrunk].mass_percent + t[kMidTrunk].mass_percent + t[kLowerTrunk].mass_percent,
                s == Sex::Male ? 43.46 : 42.57, 1e-9);
    EXPECT_NEAR(t[kUpperTrunk].length_mm + t[kMidTrunk].length_mm + t[kLowerTrunk].length_mm,
                s == Sex::Male ? 531.9 : 529.3, 1e-9);
  }
}

TEST(HumanModel, DegreesOfFreedomOfTableIIA) {
  const HumanModel h = build_model(Subject{});
  EXPECT_EQ(h.model.nv(), 6 + 32);
  int spherical = 0, revolute = 0;
  for (int b = 1; b < h.model.nbodies(); ++b) {
    spherical += h.model.joint(b).type == JointType::Spherical;
    revolute += h.model.joint(b).type == JointType::Revolute;
  }
  EXPECT_EQ(spherical, 1 + 1 + 2 + 2 + 2);  // torso, head, shoulders, hips, ankles
  EXPECT_EQ(revolute, 2 * 4);               // elbows, forearms, wrists, knees
  BuildOptions o;
  o.lock_head = true;
  const HumanModel locked = build_model(Subject{}, o);
  EXPECT_EQ(locked.model.nv(), 6 + 32 - 3);
  EXPECT_FALSE(locked.model.has_joint("neck"));
  EXPECT_TRUE(locked.model.has_frame("head_top"));
  EXPECT_NEAR(locked.model.total_mass(), 75.0, 1e-9);
  for (const char* n :
       {"l_palm", "r_palm", "l_sole", "r_sole", "seat", "l_sole_heel_lateral", "r_sole_toe_medial", "l_shoulder_center",
        "r_elbow_center", "l_wrist_center", "r_hip_center", "l_knee_center", "r_ankle_center"})
    EXPECT_TRUE(h.model.has_frame(n)) << n;
  for (const char* n : {"l_knee", "r_shoulder_flexion", "l_hip_abduction", "r_ankle_dorsiflexion", "lumbar_rotation",
                        "l_pronation", "r_wrist"})
    EXPECT_NO_THROW(h.model.idx_v(n)) << n;
}

TEST(HumanModel, SegmentMassesAndLengthsFollowTheTable) {
  for (const Subject& s : {Subject{75.0, 1.75, Sex::Male, {}, {}, {}}, Subject{58.0, 1.62, Sex::Female, {}, {}, {}}}) {
    const HumanModel h = build_model(s);
    const auto& t = de_leva_table(s.sex);
    const double k = s.height / reference_subject(s.sex).height_m;
    EXPECT_NEAR(h.model.total_mass(), s.mass * total_mass_percent(s.sex) / 100.0, 1e-9);
    const Model& m = h.model;
    EXPECT_NEAR(m.inertia(m.body_id("l_thigh")).mass, t[kThigh].mass_percent / 100 * s.mass, 1e-12);
    EXPECT_NEAR(m.inertia(m.body_id("r_shank")).mass, t[kShank].mass_percent / 100 * s.mass, 1e-12);
    EXPECT_NEAR(m.inertia(m.body_id("head")).mass, t[kHead].mass_percent / 100 * s.mass, 1e-12);
    EXPECT_NEAR(m.inertia(m.body_id("torso")).mass,
                (t[kUpperTrunk].mass_percent + t[kMidTrunk].mass_percent) / 100 * s.mass, 1e-12);
    EXPECT_NEAR(m.inertia(m.body_id("pelvis")).mass, t[kLowerTrunk].mass_percent / 100 * s.mass, 1e-12);
    // Lengths: joint-to-joint distances scale with height.
    EXPECT_NEAR(m.joint_placement(m.joint_id("l_knee")).translation.norm(), t[kThigh].length_mm / 1000 * k, 1e-12);
    EXPECT_NEAR(m.joint_placement(m.joint_id("r_ankle")).translation.norm(), t[kShank].length_mm / 1000 * k, 1e-12);
    EXPECT_NEAR(m.joint_placement(m.joint_id("l_elbow")).translation.norm(), t[kUpperArm].length_mm / 1000 * k, 1e-12);
    EXPECT_NEAR(m.joint_placement(m.joint_id("r_wrist")).translation.norm(), t[kForearm].length_mm / 1000 * k, 1e-12);
    // Thigh inertia from the radii of gyration about its centre of mass.
    const Inertia& I = m.inertia(m.body_id("l_thigh"));
    const double Lt = t[kThigh].length_mm / 1000 * k, mt = I.mass;
    EXPECT_NEAR(I.inertia(2, 2), mt * std::pow(t[kThigh].r_longitudinal / 100 * Lt, 2), 1e-12);
    EXPECT_NEAR(I.inertia(0, 0), mt * std::pow(t[kThigh].r_sagittal / 100 * Lt, 2), 1e-12);
    EXPECT_NEAR(I.lever.z(), -t[kThigh].com_percent / 100 * Lt, 1e-12);
  }
}

TEST(HumanModel, StandingCentreOfMassAndPostures) {
  for (const Subject& s : {Subject{75.0, 1.75, Sex::Male, {}, {}, {}}, Subject{58.0, 1.62, Sex::Female, {}, {}, {}}}) {
    const HumanModel h = build_model(s);
    Data d(h.model);
    const Eigen::Vector3d c = center_of_mass(h.model, d, h.standing);
    EXPECT_GT(c.z() / s.height, 0.54);
    EXPECT_LT(c.z() / s.height, 0.58);
    EXPECT_NEAR(c.y(), 0.0, 1e-12);
    update_frame_placements(h.model, d);
    for (const char* f : {"l_sole", "r_sole", "l_sole_heel_lateral", "r_sole_toe_medial"})
      EXPECT_NEAR(d.oMf[h.model.frame_id(f)].translation.z(), 0.0, 1e-12) << f;
    EXPECT_NEAR(d.oMf[h.model.frame_id("head_top")].translation.z(), s.height, 1e-12);
    // Sitting: feet flat on the floor below the knees, thighs horizontal, seat frame horizontal.
    forward_kinematics(h.model, d, h.sitting);
    update_frame_placements(h.model, d);
    for (const char* f : {"l_sole", "r_sole"}) {
      const SE3& M = d.oMf[h.model.frame_id(f)];
      EXPECT_NEAR(M.translation.z(), 0.0, 1e-12);
      EXPECT_NEAR(M.translation.x(), 0.0, 1e-12);
      EXPECT_TRUE(M.rotation.isApprox(Eigen::Matrix3d::Identity(), 1e-12));
    }
    const SE3& seat = d.oMf[h.model.frame_id("seat")];
    EXPECT_NEAR(seat.translation.z(), h.seat_height, 1e-12);
    EXPECT_GT(h.seat_height, 0.3);
    EXPECT_LT(h.seat_height, 0.5);
    const Eigen::Vector3d knee = d.oMf[h.model.frame_id("l_knee_center")].translation,
                          hip = d.oMf[h.model.frame_id("l_hip_center")].translation;
    EXPECT_NEAR(knee.z(), hip.z(), 1e-12);
    EXPECT_GT(knee.x(), hip.x() + 0.3);
  }
}

TEST(HumanModel, LeftRightSymmetry) {
  const HumanModel h = build_model(Subject{});
  Data d(h.model);
  std::mt19937 rng(1);
  for (int k = 0; k < 5; ++k) {
    const Eigen::VectorXd q = test::random_vector(h.model.nv(), rng, 0.8), v = test::random_vector(h.model.nv(), rng),
                          a = test::random_vector(h.model.nv(), rng);
    const Eigen::VectorXd tau = rnea(h.model, d, q, v, a);
    const Eigen::VectorXd tau_m = rnea(h.model, d, mirror_configuration(h.model, q), mirror_configuration(h.model, v),
                                       mirror_configuration(h.model, a));
    EXPECT_LT((tau_m - mirror_configuration(h.model, tau)).norm(), 1e-9);
    // The mirrored posture puts the left palm where the right one was, reflected.
    forward_kinematics(h.model, d, q);
    const Eigen::Vector3d pr = frame_placement(h.model, d, h.model.frame_id("r_palm")).translation;
    forward_kinematics(h.model, d, mirror_configuration(h.model, q));
    const Eigen::Vector3d pl = frame_placement(h.model, d, h.model.frame_id("l_palm")).translation;
    EXPECT_LT((pl - Eigen::Vector3d(pr.x(), -pr.y(), pr.z())).norm(), 1e-12);
  }
}

TEST(HumanModel, UrdfExportLoadsBackWithTheSameDynamics) {
  const HumanModel h = build_model(Subject{80.0, 1.80, Sex::Male, {}, {}, {}});
  const Model back = urdf::load_from_string(urdf::to_string(h.model));
  ASSERT_EQ(back.nv(), h.model.nv());
  for (int k = 0; k < back.nv(); ++k) EXPECT_EQ(back.coordinate_name(k), h.model.coordinate_name(k));
  Data d1(h.model), d2(back);
  std::mt19937 rng(2);
  const Eigen::VectorXd q = test::random_vector(back.nv(), rng), v = test::random_vector(back.nv(), rng),
                        a = test::random_vector(back.nv(), rng);
  EXPECT_LT((rnea(h.model, d1, q, v, a) - rnea(back, d2, q, v, a)).norm(), 1e-9);
  EXPECT_EQ(back.upper_position_limit()[back.idx_v("l_knee")], h.model.upper_position_limit()[h.model.idx_v("l_knee")]);
}

TEST(HumanModel, LimitsAreAnatomical) {
  const HumanModel h = build_model(Subject{});
  const Model& m = h.model;
  EXPECT_NEAR(m.upper_position_limit()[m.idx_v("l_knee")], 135 * M_PI / 180, 1e-12);
  EXPECT_NEAR(m.lower_position_limit()[m.idx_v("r_elbow")], 0.0, 1e-12);
  EXPECT_NEAR(m.effort_limit()[m.idx_v("r_knee")], 250.0, 1e-9);
  EXPECT_TRUE(std::isinf(m.effort_limit()[0]));
  for (int k = 6; k < m.nv(); ++k) {
    EXPECT_LE(m.lower_position_limit()[k], 0.0) << m.coordinate_name(k);  // the standing posture is admissible
    EXPECT_GE(m.upper_position_limit()[k], 0.0) << m.coordinate_name(k);
    EXPECT_GT(m.effort_limit()[k], 0.0);
  }
  const HumanModel f = build_model(Subject{75.0, 1.75, Sex::Female, {}, {}, {}});
  EXPECT_NEAR(f.model.effort_limit()[f.model.idx_v("l_knee")], 250.0 * 0.66, 1e-9);
}

TEST(HumanModel, BadInputIsRejected) {
  EXPECT_THROW(build_model(Subject{0.0, 1.75, Sex::Male, {}, {}, {}}), std::invalid_argument);
  EXPECT_THROW(build_model(Subject{-70.0, 1.75, Sex::Male, {}, {}, {}}), std::invalid_argument);
  EXPECT_THROW(build_model(Subject{70.0, 0.0, Sex::Male, {}, {}, {}}), std::invalid_argument);
  EXPECT_THROW(build_model(Subject{std::nan(""), 1.75, Sex::Male, {}, {}, {}}), std::invalid_argument);
  EXPECT_THROW(build_model(Subject{70.0, std::nan(""), Sex::Male, {}, {}, {}}), std::invalid_argument);
  // Beyond every human (issue 20: --mass 3e9 was undefined behaviour in the model's name): clear errors.
  EXPECT_THROW(build_model(Subject{3e9, 1.75, Sex::Male, {}, {}, {}}), std::invalid_argument);
  EXPECT_THROW(build_model(Subject{INFINITY, 1.75, Sex::Male, {}, {}, {}}), std::invalid_argument);
  EXPECT_THROW(build_model(Subject{75.0, 30.0, Sex::Male, {}, {}, {}}), std::invalid_argument);
  EXPECT_NO_THROW(build_model(Subject{kMaxSubjectMass, kMaxSubjectHeight, Sex::Male, {}, {}, {}}));
  Subject s;
  s.length_override["tail"] = 0.3;
  try {
    build_model(s);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("unknown segment 'tail'"), std::string::npos);
  }
  Subject t;
  t.mass_override["thigh"] = std::nan("");
  EXPECT_THROW(build_model(t), std::invalid_argument);
  Subject u;
  u.length_override["thigh"] = 0.5;
  const HumanModel h = build_model(u);
  EXPECT_NEAR(h.model.joint_placement(h.model.joint_id("l_knee")).translation.norm(), 0.5, 1e-12);
  Subject w;
  w.mass_override["head"] = 6.0;
  EXPECT_NEAR(build_model(w).model.total_mass(), 75.0 - 0.0694 * 75.0 + 6.0, 1e-9);
}

// Four corners on their frame's xy plane, left = right mirrored through the xz plane, with mu and alpha.
TEST(HumanModel, EffortOverridesReplaceTheTableStrength) {
  Subject s;
  s.effort_override["lumbar_rotation"] = 120.0;
  const HumanModel h = build_model(s), ref = build_model(Subject{});
  const int k = h.model.idx_v("lumbar_rotation");
  EXPECT_EQ(h.model.effort_limit()[k], 120.0);
  EXPECT_EQ(ref.model.effort_limit()[k], 80.0);
  EXPECT_EQ((h.model.effort_limit().array() != ref.model.effort_limit().array()).count(), 1);  // the base's are +inf
  Subject unknown;
  unknown.effort_override["lumbar_twist"] = 100.0;
  EXPECT_THROW(build_model(unknown), std::invalid_argument);
  Subject negative;
  negative.effort_override["l_elbow"] = -5.0;
  EXPECT_THROW(build_model(negative), std::invalid_argument);
  Subject whole_joint;
  whole_joint.effort_override["l_shoulder"] = 60.0;  // three coordinates: name one
  EXPECT_THROW(build_model(whole_joint), std::invalid_argument);
}

static void expect_mirrored_corners(const std::vector<ContactPoint>& l, const std::vector<ContactPoint>& r, double mu,
                                    double alpha) {
  ASSERT_EQ(l.size(), 4u);
  ASSERT_EQ(r.size(), 4u);
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(l[k].offset.z(), 0.0, 1e-12);
    EXPECT_NEAR(l[k].offset.x(), r[k].offset.x(), 1e-12);
    EXPECT_NEAR(l[k].offset.y(), -r[k].offset.y(), 1e-12);
    EXPECT_EQ(l[k].mu, mu);
    EXPECT_EQ(l[k].alpha, alpha);
  }
}

TEST(HumanModel, SoleCornersLieOnTheSoleMirroredLeftRight) {
  const HumanModel h = build_model(Subject{});
  const auto l = sole_corners(h, "l_", 0.8, 1.5), r = sole_corners(h, "r_", 0.8, 1.5);
  expect_mirrored_corners(l, r, 0.8, 1.5);
  EXPECT_LT(l[0].offset.x(), l[2].offset.x());                   // heel behind toe
  EXPECT_GT(std::abs(l[0].offset.y() - l[1].offset.y()), 0.03);  // lateral and medial apart
  EXPECT_THROW(sole_corners(h, "x_", 0.8, 1.0), std::invalid_argument);
}

TEST(HumanModel, SeatPatchesLieInTheSeatPlaneWhenSittingUnderTheIschiaAndTheProximalThighs) {
  for (const double height : {1.55, 1.75, 1.95}) {
    Subject sub;
    sub.height = height;
    const HumanModel h = build_model(sub);
    const double H = height;
    const auto bl = buttock_corners(h, "l_", 0.6, 1.2), br = buttock_corners(h, "r_", 0.6, 1.2);
    const auto tl = thigh_seat_corners(h, "l_", 0.5, 0.7), tr = thigh_seat_corners(h, "r_", 0.5, 0.7);
    expect_mirrored_corners(bl, br, 0.6, 1.2);
    expect_mirrored_corners(tl, tr, 0.5, 0.7);
    // Each patch spans a plane (non-collinear corners: it carries a couple, and the closed form stays regular).
    for (const auto* c : {&bl, &tl}) {
      Eigen::Matrix<double, 3, 3> D;
      for (int k = 1; k < 4; ++k) D.col(k - 1) = (*c)[k].offset - (*c)[0].offset;
      EXPECT_EQ(Eigen::FullPivLU<Eigen::Matrix3d>(D).rank(), 2);
    }
    EXPECT_NEAR(bl[2].offset.x() - bl[0].offset.x(), 0.04 * H, 1e-12);  // 0.04 H square
    EXPECT_NEAR(std::abs(bl[0].offset.y() - bl[1].offset.y()), 0.04 * H, 1e-12);
    const double Lt = h.length[kThigh];
    EXPECT_NEAR(tl[2].offset.x() - tl[0].offset.x(), 0.40 * Lt, 1e-12);  // 20 % to 60 % of the thigh
    Data d(h.model);
    forward_kinematics(h.model, d, h.sitting);
    update_frame_placements(h.model, d);
    auto frame = [&](const std::string& n) -> const SE3& { return d.oMf[h.model.frame_id(n)]; };
    const SE3& seat = frame("seat");
    for (const char* s : {"l_", "r_"}) {
      const std::string p = s;
      for (const char* f : {"buttock", "thigh_seat"}) {
        const SE3& M = frame(p + f);
        EXPECT_NEAR(M.translation.z(), h.seat_height, 1e-12) << p + f;
        EXPECT_TRUE(M.rotation.isApprox(Eigen::Matrix3d::Identity(), 1e-12)) << p + f;  // z up, x forward
      }
      for (const char* c : {"buttock_posterior_lateral", "buttock_anterior_medial", "thigh_seat_proximal_medial",
                            "thigh_seat_distal_lateral"})
        EXPECT_NEAR(frame(p + c).translation.z(), h.seat_height, 1e-12) << p + c;
      // The ischium is the seat point moved sideways by 0.035 H; the thigh patch lies between hip and knee.
      const Eigen::Vector3d ischium = frame(p + "buttock").translation;
      EXPECT_NEAR(ischium.x(), seat.translation.x(), 1e-12);
      EXPECT_NEAR(std::abs(ischium.y() - seat.translation.y()), 0.035 * H, 1e-12);
      const double hip = frame(p + "hip_center").translation.x(), knee = frame(p + "knee_center").translation.x();
      EXPECT_NEAR(frame(p + "thigh_seat_proximal_lateral").translation.x(), hip + 0.2 * (knee - hip), 1e-12);
      EXPECT_NEAR(frame(p + "thigh_seat_distal_lateral").translation.x(), hip + 0.6 * (knee - hip), 1e-12);
      EXPECT_NEAR(frame(p + "thigh_seat").translation.y(), frame(p + "hip_center").translation.y(), 1e-12);
    }
    EXPECT_GT(frame("l_buttock").translation.y(), frame("r_buttock").translation.y());  // left is +y
  }
  const HumanModel h = build_model(Subject{});
  EXPECT_THROW(buttock_corners(h, "left", 1.0, 1.0), std::invalid_argument);
  EXPECT_THROW(thigh_seat_corners(h, "", 1.0, 1.0), std::invalid_argument);
}

// The pre-lift phase's support: seated at rest with the feet on the floor and the buttock and thigh patches
// on the seat, knees passive at zero torque (eq. 7), hands free. The closed form (eqs. 8-13) balances the
// body with every point pushing (no pull), the seat carrying most of the weight.
TEST(HumanModel, SittingAtRestTheSeatPatchesAndTheFeetHoldTheBodyWithPushingForcesOnly) {
  const HumanModel h = build_model(Subject{});
  const Model& m = h.model;
  Data d(m);
  forward_kinematics(m, d, h.sitting);
  update_frame_placements(m, d);
  std::vector<Contact> contacts;
  for (const char* s : {"l_", "r_"}) {
    const std::string p = s;
    contacts.push_back(
        make_contact(m, p + "foot", p + "sole", sole_corners(h, p, 0.8, 1.0), d.oMf[m.frame_id(p + "sole")]));
    contacts.push_back(make_contact(m, p + "buttock", p + "buttock", buttock_corners(h, p, 0.6, 1.0),
                                    d.oMf[m.frame_id(p + "buttock")]));
    contacts.push_back(make_contact(m, p + "thigh", p + "thigh_seat", thigh_seat_corners(h, p, 0.6, 1.0),
                                    d.oMf[m.frame_id(p + "thigh_seat")]));
  }
  const ForceDistribution fd(m, contacts, {"l_knee", "r_knee"});
  ForceDistributionData out(fd);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(m.nv());
  ASSERT_TRUE(fd.compute(m, d, h.sitting, zero, zero, Eigen::VectorXd::Ones(6), Eigen::VectorXd::Zero(2), out));
  double total = 0, seat = 0;
  for (int c = 0; c < fd.n_contacts(); ++c) {
    const Eigen::Vector3d F = fd.resultant(out.world_forces, c);
    total += F.z();
    if (c % 3 != 0) seat += F.z();
  }
  const double weight = -m.total_mass() * m.gravity().linear.z();
  EXPECT_NEAR(total, weight, 1e-8 * weight);
  EXPECT_GT(seat, 0.7 * weight);
  for (int i = 0; i < fd.n_points(); ++i) EXPECT_GT(out.forces[i].z(), 0.0) << i;  // contact frame z: normal
  EXPECT_LT(out.omega_condition_number(), 1e8);
}

TEST(HumanModel, PalmCornersSpanTheHeelOfTheHandToTheKnucklesMirroredLeftRight) {
  const HumanModel h = build_model(Subject{});
  const auto l = palm_corners(h, "l_", 1.0, 2.0), r = palm_corners(h, "r_", 1.0, 2.0);
  expect_mirrored_corners(l, r, 1.0, 2.0);
  ASSERT_EQ(l.size(), 4u);
  // Along the hand (palm frame x, towards the fingers, from the palm centre at half the hand length): from
  // the heel of the hand (20 %) to the metacarpal heads (95 %); 0.04 H across; thumb points forward (+x
  // world) in the zero posture (palms facing the thighs).
  const double L = h.length[kHand];
  for (int k : {0, 1}) EXPECT_NEAR(0.5 * L + l[k].offset.x(), 0.20 * L, 1e-12);
  for (int k : {2, 3}) EXPECT_NEAR(0.5 * L + l[k].offset.x(), 0.95 * L, 1e-12);
  EXPECT_NEAR(std::abs(l[0].offset.y() - l[1].offset.y()), 0.04 * h.subject.height, 1e-12);
  Data d(h.model);
  forward_kinematics(h.model, d, h.standing);
  update_frame_placements(h.model, d);
  for (const char* s : {"l_", "r_"}) {
    auto at = [&](const std::string& n) { return d.oMf[h.model.frame_id(std::string(s) + n)].translation; };
    EXPECT_NEAR(at("palm_heel_thumb").x() - at("palm_heel_little").x(), 0.04 * h.subject.height, 1e-12) << s;
    EXPECT_LT(at("palm_knuckles_thumb").z(), at("palm_heel_thumb").z()) << s;  // arms hanging: the knuckles are lower
  }
  EXPECT_THROW(palm_corners(h, "left", 1.0, 1.0), std::invalid_argument);
}
