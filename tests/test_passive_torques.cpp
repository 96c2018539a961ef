// Passive joint moments (multibody/passive_torques.hpp, human/passive_moments.hpp) against the published
// formula evaluated independently in the source's own coordinates, their closed-form derivatives against
// Jets of the template and central differences; the rank analysis of the constant-torque rows
// (contact/constant_torque_rank.hpp) on a case built to be singular.
#include <gtest/gtest.h>

#include <cmath>
#include <mcmotion/contact/constant_torque_rank.hpp>
#include <mcmotion/human/passive_moments.hpp>
#include <mcmotion/math/jet.hpp>

#include "support/seated_humanoid.hpp"

using namespace mcmotion;

namespace {
const human::HumanModel& model() {
  static const human::HumanModel h = seated::model();
  return h;
}

/// Anderson & Pandy's form in the source's coordinate, written out again: k1 e^{k2 (θ − θ2)} + k3 e^{k4 (θ − θ1)}.
double source_moment(double k1, double k2, double k3, double k4, double lo, double up, double theta) {
  return k1 * std::exp(k2 * (theta - up)) + k3 * std::exp(k4 * (theta - lo));
}
constexpr double kDeg = M_PI / 180.0;
}  // namespace

TEST(PassiveMoments, KneeEqualsThePublishedCurveInTheSourceConvention) {
  const PassiveTorques p = human::published_passive_torques(model().model, {"l_knee"});
  // The source's knee_angle is flexion-negative: model flexion φ is source angle −φ, moment sign flips.
  for (double flexion_deg : {-10.0, 0.0, 30.0, 90.0, 120.0, 135.0}) {
    const double phi = flexion_deg * kDeg;
    const double expected = -source_moment(-6.09, 33.94, 11.03, -11.33, -2.4, 0.13, -phi);
    EXPECT_NEAR(p.moment<double>(0, phi, 0.0), expected, 1e-12 * std::max(1.0, std::abs(expected))) << flexion_deg;
  }
  // Hyperextended by 10°: the capsule flexes the knee (model moment > 0, flexion-positive), several N·m.
  EXPECT_GT(p.moment<double>(0, -10 * kDeg, 0.0), 5.0);
  // Mid-range the limit moment vanishes; near full flexion it extends (< 0).
  EXPECT_LT(std::abs(p.moment<double>(0, 60 * kDeg, 0.0)), 0.05);
  EXPECT_LT(p.moment<double>(0, 140 * kDeg, 0.0), -1.0);
  // Damping: −0.1 N·m·s/rad times the velocity.
  EXPECT_NEAR(p.moment<double>(0, 60 * kDeg, 2.0) - p.moment<double>(0, 60 * kDeg, 0.0), -0.2, 1e-12);
}

TEST(PassiveMoments, HipAnkleTrunkEqualThePublishedCurvesWithTheirSigns) {
  const Model& m = model().model;
  struct Case {
    const char* coordinate;
    double k1, k2, k3, k4, lo, up, sign;
  };
  const Case cases[] = {
      {"r_hip_flexion", -2.44, 5.05, 1.51, -21.88, -0.6981, 1.81, 1.0},
      {"r_hip_abduction", -0.03, 14.94, 0.03, -14.94, -0.5, 0.5, -1.0},
      {"l_ankle_dorsiflexion", -2.03, 38.11, 0.18, -12.12, -0.74, 0.52, 1.0},
      {"l_ankle_inversion", -60.21, 16.32, 60.21, -16.32, -0.65, 0.65, 1.0},
      {"lumbar_flexion", -0.35, 30.72, 0.25, -20.36, -0.5236, 0.17, -1.0},
  };
  for (const Case& c : cases) {
    const PassiveTorques p = human::published_passive_torques(m, {c.coordinate});
    for (double deg : {-40.0, -20.0, 0.0, 20.0, 60.0, 110.0}) {
      const double q = deg * kDeg;
      const double expected = c.sign * source_moment(c.k1, c.k2, c.k3, c.k4, c.lo, c.up, c.sign * q);
      EXPECT_NEAR(p.moment<double>(0, q, 0.0), expected, 1e-12 * std::max(1.0, std::abs(expected)))
          << c.coordinate << " at " << deg;
    }
  }
  // Physiology: a hip flexed to 120° is pulled back (extension, < 0); an ankle dorsiflexed 30° is pushed
  // into plantarflexion (< 0); a trunk flexed 40° forward is pulled back (< 0); each resists its limit.
  EXPECT_LT(human::published_passive_torques(m, {"r_hip_flexion"}).moment<double>(0, 120 * kDeg, 0.0), -2.0);
  EXPECT_LT(human::published_passive_torques(m, {"l_ankle_dorsiflexion"}).moment<double>(0, 30 * kDeg, 0.0), -1.5);
  EXPECT_LT(human::published_passive_torques(m, {"lumbar_flexion"}).moment<double>(0, 40 * kDeg, 0.0), -0.5);
  EXPECT_GT(human::published_passive_torques(m, {"r_hip_abduction"}).moment<double>(0, -40 * kDeg, 0.0), 0.1);
}

TEST(PassiveMoments, ClosedFormDerivativesEqualJetsAndCentralDifferences) {
  const Model& m = model().model;
  const PassiveTorques p = human::published_passive_torques(
      m, {"l_hip_flexion", "l_hip_abduction", "l_knee", "l_ankle_dorsiflexion", "l_ankle_inversion", "lumbar_flexion"});
  using J2 = ceres::Jet<double, 2>;
  for (int e = 0; e < p.size(); ++e)
    for (double q : {-0.6, -0.1, 0.3, 1.2}) {
      const J2 j = p.moment<J2>(e, J2(q, 0), J2(0.4, 1));
      EXPECT_NEAR(j.v[0], p.dq(e, q), 1e-10 * std::max(1.0, std::abs(j.v[0])));
      EXPECT_NEAR(j.v[1], -human::kPassiveDamping, 1e-15);
      const double h = 1e-5;
      const double fd2 = (p.dq(e, q + h) - p.dq(e, q - h)) / (2 * h);
      EXPECT_NEAR(p.dqq(e, q), fd2, 1e-6 * std::max(1.0, std::abs(fd2)));
    }
  // subtract / subtract_derivatives act on the moment's own coordinate only.
  Eigen::VectorXd q = model().sitting, v = Eigen::VectorXd::LinSpaced(m.nv(), -1, 1), D = Eigen::VectorXd::Zero(m.nv());
  p.subtract<double>(q, v, D);
  EXPECT_TRUE(D.isApprox(-p.torques(q, v)));
  Eigen::MatrixXd dq = Eigen::MatrixXd::Zero(m.nv(), m.nv()), dv = dq;
  p.subtract_derivatives(q, dq, dv);
  EXPECT_EQ((dq.array() != 0).count(), p.size());
  EXPECT_EQ((dv.array() != 0).count(), p.size());
}

TEST(PassiveMoments, BadParametersAreRefusedNamingTheCoordinate) {
  const Model& m = model().model;
  auto expect_error = [&](PassiveCoordinateMoment pm, const char* what) {
    try {
      PassiveTorques(m, {pm});
      ADD_FAILURE() << "accepted: " << what;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(pm.coordinate), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  PassiveCoordinateMoment ok = human::published_passive_moment("l_knee");
  auto bad = ok;
  bad.coordinate = "l_kneee";
  expect_error(bad, "no such coordinate");
  bad = ok, bad.k2 = std::nan("");
  expect_error(bad, "not finite");
  bad = ok, bad.sign = 0.5;
  expect_error(bad, "sign");
  bad = ok, bad.damping = -1;
  expect_error(bad, "damping");
  bad = ok, bad.theta_lower = 1.0, bad.theta_upper = 0.0;
  expect_error(bad, "theta_lower");
  bad = ok, bad.coordinate = "pelvis_tx";
  expect_error(bad, "floating-base");
  EXPECT_THROW(PassiveTorques(m, {ok, ok}), std::invalid_argument);
  EXPECT_THROW(human::published_passive_moment("l_ankle_rotation"), std::invalid_argument);
  EXPECT_THROW(human::published_passive_moment("knee"), std::invalid_argument);  // needs a side
}

TEST(ConstantTorqueRank, SevenPassiveRowsPerLegLeaveOneUncarriedAndFourAreCarried) {
  const human::HumanModel& h = model();
  const std::vector<Contact> contacts = seated::contacts(h);
  std::vector<Eigen::VectorXd> qs;
  for (double s : {0.0, 0.5, 1.0}) {
    Eigen::VectorXd q = h.sitting;
    q[h.model.idx_v("l_hip_flexion")] += 0.1 * s, q[h.model.idx_v("r_knee")] -= 0.1 * s;
    qs.push_back(q);
  }
  std::vector<std::string> knees_ankles, legs;
  for (const char* s : {"l_", "r_"}) {
    const std::string p(s);
    for (const char* c : {"knee", "ankle_dorsiflexion", "ankle_inversion", "ankle_rotation"})
      knees_ankles.push_back(p + c);
  }
  legs = knees_ankles;
  for (const char* s : {"l_", "r_"})
    for (const char* c : {"hip_flexion", "hip_abduction", "hip_rotation"}) legs.push_back(std::string(s) + c);
  // Knees and ankles: 4 rows per leg on a 4-corner foot (6 wrench components): all carried.
  const ConstantTorqueRank a = analyze_constant_torque_rows(h.model, contacts, knees_ankles, qs);
  EXPECT_TRUE(a.all_carried()) << a.message;
  EXPECT_EQ(a.rank, a.rows);
  EXPECT_LT(a.condition, 1e10);
  // Whole legs with the hands on single points: 7 rows per leg, 6 independent, and once both feet's
  // wrenches are spent on the legs the two hand points cannot turn the base about the line through them
  // (rank 5 of the base's 6): the left leg's hip rotation and the right leg's hip flexion and rotation
  // are left out (rank 17 of 20).
  const ConstantTorqueRank c = analyze_constant_torque_rows(h.model, contacts, legs, qs);
  EXPECT_EQ(c.uncarried, (std::vector<std::string>{"l_hip_rotation", "r_hip_flexion", "r_hip_rotation"}))
      << c.message;
  EXPECT_EQ(c.rank, c.rows - 3);
  // With the palms on four corners (a grip carries a couple) exactly the last row of each leg is left out.
  std::vector<Contact> gripped = contacts;
  for (auto& ct : gripped)
    if (ct.name.find("hand") != std::string::npos)
      ct.points = human::palm_corners(h, ct.name.substr(0, 2), 0.7, 1.0);
  const ConstantTorqueRank b = analyze_constant_torque_rows(h.model, gripped, legs, qs);
  EXPECT_FALSE(b.all_carried());
  EXPECT_TRUE(b.base_ok);
  EXPECT_EQ(b.uncarried, (std::vector<std::string>{"l_hip_rotation", "r_hip_rotation"})) << b.message;
  EXPECT_EQ(b.rank, b.rows - 2);
  EXPECT_NE(b.message.find("l_hip_rotation"), std::string::npos);
  // The carried set alone gives a regular Ω: the force distribution solves along the configurations.
  const ForceDistribution fd(h.model, gripped, b.carried);
  ForceDistributionData out(fd);
  Data d(h.model);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(h.model.nv());
  EXPECT_TRUE(fd.compute(h.model, d, qs[1], zero, zero, Eigen::VectorXd::Ones(4),
                         Eigen::VectorXd::Zero(fd.n_constant_torque()), out))
      << out.message;
  // With every row the same solve meets a singular Ω and says so, without NaN.
  const ForceDistribution all(h.model, gripped, legs);
  ForceDistributionData out_all(all);
  EXPECT_FALSE(all.compute(h.model, d, qs[1], zero, zero, Eigen::VectorXd::Ones(4),
                           Eigen::VectorXd::Zero(all.n_constant_torque()), out_all));
  EXPECT_NE(out_all.message.find("singular"), std::string::npos);
  for (const auto& f : out_all.forces) EXPECT_TRUE(f.allFinite());
}

TEST(ConstantTorqueRank, ContactsThatCannotBalanceTheBaseAreReported) {
  const human::HumanModel& h = model();
  // One hand on a single point cannot carry the base's six rows.
  std::vector<Contact> one = {seated::contacts(h)[1]};
  const ConstantTorqueRank r = analyze_constant_torque_rows(h.model, one, {}, {h.sitting});
  EXPECT_FALSE(r.base_ok);
  EXPECT_NE(r.message.find("floating base"), std::string::npos);
  EXPECT_THROW(analyze_constant_torque_rows(h.model, one, {}, {}), std::invalid_argument);
  EXPECT_THROW(analyze_constant_torque_rows(h.model, one, {}, {Eigen::VectorXd::Zero(3)}), std::invalid_argument);
}
