// Injury levels in the SPT study (apps/spt injury.{hpp,cpp}, docs/injury.md) on the lift and on the whole
// transfer: every phase's constant-torque rows split by Ω's rank, the hip rotations held in each phase,
// the passive moments in every phase, and the problem's rows finite with derivatives matching central
// differences at the transfer's start point.
#include <gtest/gtest.h>

#include <mcmotion/spt/study.hpp>
#include <mcmotion/spt/transfer_study.hpp>

#include "nlp_checks.hpp"

namespace spt = mcmotion::spt;

TEST(SptInjury, TheLiftAndEveryPhaseOfTheTransferHoldTheRowsTheirContactsCannotCarry) {
  const spt::Config c = spt::load_config(MCMOTION_SPT_DIR "/injury_levels.json");
  const spt::Scenario& kah = c.scenarios[15];  // KAH30: knees at 30 N·m, ankles and hips without control
  ASSERT_EQ(kah.name, "KAH30");
  const mcmotion::human::HumanModel h = spt::build_human(c);
  const spt::EndPostures ends = spt::solve_end_postures(h, spt::build_contacts(h, c), c);
  // The lift: 14 rows, the two hip rotations held at zero by rows of the NLP.
  const auto lift = spt::build_scenario(c, kah, &ends);
  EXPECT_EQ(lift->split.held.names, (std::vector<std::string>{"l_hip_rotation", "r_hip_rotation"}));
  EXPECT_EQ(lift->problem->phase(0).held_coordinates().size(), 2u);
  EXPECT_EQ(lift->problem->phase(0).passive_torques().size(), 12);
  EXPECT_EQ(lift->problem->rows_per_group().at("held_torque"), 2 * lift->problem->phase(0).n_samples());
  // The whole transfer: the seats' patches sit on the pelvis, outside every leg's subtree, so each
  // phase splits its rows the same way.
  const auto tp = spt::transfer_problem(c, kah, ends, Eigen::VectorXd());
  ASSERT_EQ(tp->splits.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(tp->splits[k].held.names, (std::vector<std::string>{"l_hip_rotation", "r_hip_rotation"})) << k;
    EXPECT_EQ(tp->splits[k].carried.names.size(), 12u) << k;
    EXPECT_EQ(tp->problem->phase(k).held_coordinates().size(), 2u) << k;
    EXPECT_EQ(tp->problem->phase(k).passive_torques().size(), 12) << k;
  }
  // Its rows at the start point are finite, and their derivatives match central differences.
  std::unique_ptr<spt::ScenarioProblem> l;
  const auto tp2 = spt::transfer_problem(c, kah, ends, Eigen::VectorXd(), &l);
  const mcmotion::nlp::SolveResult start = spt::transfer_guess(*tp2, c, *l, nullptr);
  Eigen::VectorXd g;
  tp2->problem->constraints(start.x, g);
  EXPECT_TRUE(g.allFinite());
  // The lift's first-order derivatives with the held rows and the passive moments (the whole transfer's
  // are the same code per phase, checked on the planar phases in test_phases).
  const Eigen::VectorXd x = spt::initial_guess(*lift, c);
  const auto err = mcmotion::test::first_order_errors(*lift->problem, x);
  EXPECT_LT(err.jacobian, 1e-4) << "worst row " << err.worst_row;
  EXPECT_LT(err.gradient, 1e-4);
  EXPECT_LT(err.outside, 1e-6);
}
