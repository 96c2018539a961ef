// Static posture solver: hands, feet and seat exactly on their targets.
#include <mcmotion/nlp/posture.hpp>

#include "support/seated_humanoid.hpp"
#include "test_utils.hpp"

using namespace mcmotion;

TEST(Posture, HandsFeetAndSeatReachTheirTargets) {
  const human::HumanModel h = seated::model();
  std::vector<Contact> targets = seated::contacts(h);
  Data d(h.model);
  forward_kinematics(h.model, d, h.sitting);
  // The seat 3 cm forward and 1 cm lower, turned by 5 degrees: legs, trunk and arms must adapt.
  SE3 seat = frame_placement(h.model, d, h.model.frame_id("seat"));
  seat.translation += Eigen::Vector3d(0.03, 0.0, -0.01);
  seat.rotation = rpy_to_matrix(0.0, 0.0, 5 * M_PI / 180) * seat.rotation;
  targets.push_back(make_contact(h.model, "seat", "seat", {ContactPoint{}}, seat));
  std::mt19937 rng(1);
  const Eigen::VectorXd q0 = h.sitting + 0.05 * test::random_vector(h.model.nv(), rng);
  const nlp::PostureResult r = nlp::solve_posture(h.model, targets, q0, h.sitting);
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_LT(r.max_residual, 1e-8);
  EXPECT_TRUE((r.q.array() >= h.model.lower_position_limit().array() - 1e-12).all());
  EXPECT_TRUE((r.q.array() <= h.model.upper_position_limit().array() + 1e-12).all());
  forward_kinematics(h.model, d, r.q);
  for (const auto& t : targets) {
    const SE3& M = frame_placement(h.model, d, t.frame);
    EXPECT_LT((M.translation - t.world_T_environment.translation).norm(), 1e-8) << t.name;
    EXPECT_LT((M.rotation - t.world_T_environment.rotation).norm(), 1e-7) << t.name;
  }
}

TEST(Posture, UnreachableTargetsAreReported) {
  const human::HumanModel h = seated::model();
  std::vector<Contact> targets = seated::contacts(h);
  targets[1].world_T_environment.translation += Eigen::Vector3d(2.0, 0, 0);  // a hand two metres away
  nlp::PostureOptions o;
  o.max_iterations = 50;
  const nlp::PostureResult r = nlp::solve_posture(h.model, targets, h.sitting, h.sitting, o);
  EXPECT_FALSE(r.converged);
  EXPECT_NE(r.message.find("targets not reached"), std::string::npos);
  EXPECT_THROW(nlp::solve_posture(h.model, {}, h.sitting, h.sitting), std::invalid_argument);
  EXPECT_THROW(nlp::solve_posture(h.model, targets, Eigen::VectorXd::Zero(3), h.sitting), std::invalid_argument);
}

// Standing on both feet, bent 90 degrees at the hips and 45 at the lumbar joint, arms forward: the centre of mass is
// ahead of the toes, so the feet alone cannot hold the posture at rest. With the balance option the
// solver moves it back over the feet (independently checked with a fresh force distribution).
TEST(Posture, StaticBalanceMovesTheCentreOfMassOverTheFeet) {
  const human::HumanModel h = human::build_model(human::Subject{});
  const Model& m = h.model;
  Data d(m);
  forward_kinematics(m, d, h.standing);
  std::vector<Contact> feet;
  for (const char* s : {"l_", "r_"})
    feet.push_back(make_contact(m, std::string(s) + "foot", std::string(s) + "sole",
                                human::sole_corners(h, s, 0.8, 1.0),
                                frame_placement(m, d, m.frame_id(std::string(s) + "sole"))));
  Eigen::VectorXd bent = h.standing;
  bent[m.idx_v("lumbar_flexion")] = 45 * M_PI / 180;
  for (const char* s : {"l_", "r_"}) bent[m.idx_v(std::string(s) + "hip_flexion")] = 90 * M_PI / 180;
  for (const char* s : {"l_", "r_"}) bent[m.idx_v(std::string(s) + "shoulder_flexion")] = 90 * M_PI / 180;
  const double weight = m.total_mass() * 9.81;
  auto balanced = [&](const Eigen::VectorXd& q, double tol) {
    const ForceDistribution fd(m, feet);
    ForceDistributionData out(fd);
    Data dd(m);
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(m.nv());
    if (!fd.compute(m, dd, q, zero, zero, Eigen::Vector2d(1, 1), Eigen::VectorXd(0), out)) return false;
    bool ok = true;
    for (const auto& F : out.forces)
      ok = ok && F.z() >= 1.0 - tol * weight && 0.8 * F.z() - F.head<2>().norm() >= -tol * weight;
    return ok;
  };
  ASSERT_FALSE(balanced(bent, 0.0));  // the heels would have to pull on the floor
  nlp::PostureOptions o;
  o.balance = nlp::StaticBalance{feet, {}, Eigen::VectorXd(), Eigen::VectorXd(), 1.0, 0.0, false};
  const nlp::PostureResult r = nlp::solve_posture(m, feet, bent, bent, o);
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_TRUE(balanced(r.q, 1e-8));
  forward_kinematics(m, d, r.q);
  for (const auto& t : feet)
    EXPECT_LT((frame_placement(m, d, t.frame).translation - t.world_T_environment.translation).norm(), 1e-8) << t.name;
  // Without the option the same start is returned as it is: on its targets, not balanced.
  const nlp::PostureResult plain = nlp::solve_posture(m, feet, bent, bent);
  ASSERT_TRUE(plain.converged);
  EXPECT_FALSE(balanced(plain.q, 0.0));
  // A wrong number of repartition weights is an error.
  o.balance->beta = Eigen::VectorXd::Ones(3);
  EXPECT_THROW(nlp::solve_posture(m, feet, bent, bent, o), std::invalid_argument);
}
