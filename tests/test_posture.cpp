// Static posture solver: hands, feet and seat exactly on their targets.
#include <mcmotion/nlp/posture.hpp>

#include "../examples/seated_humanoid.hpp"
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
