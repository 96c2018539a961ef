// Injury levels in the SPT study (apps/spt injury.{hpp,cpp}, docs/injury.md) on the lift and on the whole
// transfer: every phase's constant-torque rows split by Ω's rank, the hip rotations held in each phase,
// the passive moments in every phase, and the problem's rows finite with derivatives matching central
// differences at the transfer's start point; the conditional terms over pieces where a phase has them.
#include <gtest/gtest.h>

#include <algorithm>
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

TEST(SptInjury, ThePeakObjectiveAndThePlacementsAreParametersOfTheLiftAndThePeakOneOfTheTransfer) {
  spt::Config c = spt::load_config(MCMOTION_SPT_DIR "/environment_placements.json");
  ASSERT_EQ(c.environment.size(), 5u);
  ASSERT_GT(c.peak_hand_force_weight, 0.0);
  // The configuration round-trips through JSON.
  const spt::Config again = spt::config_from_json(spt::config_to_json(c));
  EXPECT_EQ(spt::config_to_json(again).dump(), spt::config_to_json(c).dump());
  const mcmotion::human::HumanModel h = spt::build_human(c);
  const spt::EndPostures ends = spt::solve_end_postures(h, spt::build_contacts(h, c), c);
  const auto lift = spt::build_scenario(c, c.scenarios[0], &ends);
  mcmotion::nlp::MotionProblem& p = *lift->problem;
  ASSERT_EQ(p.n_parameters(), 6);  // the five placements (alphabetical), then z
  EXPECT_EQ(p.parameters().back().name, spt::kPeakParameter);
  EXPECT_EQ(p.rows_per_group().at(spt::kPeakTerm), 2 * p.phase(0).n_samples());
  // The start: z above the guess's peak; every placement at its configured value.
  const Eigen::VectorXd x = spt::initial_guess(*lift, c);
  const Eigen::VectorXd theta = p.parameter_values(x);
  EXPECT_EQ(theta.head(5), Eigen::VectorXd::Zero(5));
  EXPECT_GT(theta[5], 0.01);
  Eigen::VectorXd g0, g1, lo, hi;
  p.constraints(x, g0);
  p.constraint_bounds(lo, hi);
  const std::vector<std::string> keys = p.row_keys();
  for (int r = 0; r < p.n_constraints(); ++r)
    if (keys[r].find(spt::kPeakTerm) != std::string::npos) {
      EXPECT_LE(g0[r], hi[r]) << keys[r];
    }
  // Each placement moves exactly its rows by the offset: handles_y the right hand's y by +θ (the handle
  // moved by −θ) and the left's by −θ; final_seat_z the final back frame's z by −θ.
  Eigen::VectorXd y = x;
  const int hy = p.parameter_index("handles_y"), sz = p.parameter_index("final_seat_z");
  y[p.parameter_column(hy)] = 0.03;
  y[p.parameter_column(sz)] = -0.02;
  p.constraints(y, g1);
  int moved = 0;
  for (int r = 0; r < p.n_constraints(); ++r) {
    const std::string& k = keys[r];
    double expected = 0.0;
    if (k.find("contact_placement") != std::string::npos && k.find("right_hand row 1") != std::string::npos)
      expected = 0.03;
    if (k.find("contact_placement") != std::string::npos && k.find("left_hand row 1") != std::string::npos)
      expected = -0.03;
    if (k.find("final_back") != std::string::npos && k.substr(k.size() - 2) == " z") expected = 0.02;
    if (expected != 0.0) ++moved;
    EXPECT_NEAR(g1[r] - g0[r], expected, 1e-15) << k;
  }
  EXPECT_GT(moved, 2 * p.phase(0).n_samples() / 3);
  // The whole transfer refuses the placements (its end postures are fixed) and takes the epigraph in every
  // phase, one column.
  EXPECT_THROW(spt::transfer_problem(c, c.scenarios[0], ends, Eigen::VectorXd()), std::invalid_argument);
  c.environment.clear();
  std::unique_ptr<spt::ScenarioProblem> l;
  const auto tp = spt::transfer_problem(c, c.scenarios[0], ends, Eigen::VectorXd(), &l);
  mcmotion::nlp::MotionProblem& t = *tp->problem;
  ASSERT_EQ(t.n_parameters(), 1);
  const mcmotion::nlp::SolveResult start = spt::transfer_guess(*tp, c, *l, nullptr);
  const Eigen::MatrixXd J = mcmotion::test::dense_jacobian(t, start.x);
  for (int k = 0; k < t.n_phases(); ++k) {
    const auto [r0, n] = t.phase_rows(k);
    EXPECT_EQ(J.block(r0, t.parameter_column(0), n, 1).sum(), -2.0 * t.phase(k).n_samples()) << "phase " << k;
  }
  EXPECT_GT(spt::parameters_json(t, start.x).at("peak_hand_force_bound_N").get<double>(), 50.0);
}

TEST(SptInjury, TheConditionalTermsGoOverPiecesWhereAPhaseHasThemAndTheirOverridesOnlyThere) {
  spt::Config c = spt::load_config(MCMOTION_SPT_DIR "/injury_levels.json");
  c.evaluation = "interval";
  c.interval_terms = {"torque_limit", "held_torque", "hand_peak"};
  c.refine.term_truncation_tolerance["held_torque"] = 0.05;
  c.peak_hand_force_weight = 1000.0;
  const spt::Config again = spt::config_from_json(spt::config_to_json(c));  // the check accepts the names
  EXPECT_EQ(again.interval_terms, c.interval_terms);
  const mcmotion::human::HumanModel h = spt::build_human(c);
  const spt::EndPostures ends = spt::solve_end_postures(h, spt::build_contacts(h, c), c);
  using mcmotion::nlp::Evaluation;
  for (const char* name : {"KAH30", "K30"}) {
    const auto it = std::find_if(c.scenarios.begin(), c.scenarios.end(), [&](const auto& s) { return s.name == name; });
    ASSERT_NE(it, c.scenarios.end()) << name;
    const auto lift = spt::build_scenario(c, *it, &ends);
    const mcmotion::nlp::Phase& ph = lift->problem->phase(0);
    const bool holds = std::string(name) == "KAH30";
    const int held = ph.term_index("held_torque"), peak = ph.term_index(spt::kPeakTerm);
    ASSERT_EQ(held >= 0, holds) << name;
    if (holds) {
      EXPECT_EQ(ph.evaluation(held), Evaluation::Interval);
    }
    ASSERT_GE(peak, 0) << name;
    EXPECT_EQ(ph.evaluation(peak), Evaluation::Interval) << name;
    EXPECT_EQ(ph.evaluation(ph.term_index("torque_limit")), Evaluation::Interval) << name;
    EXPECT_EQ(ph.evaluation(ph.term_index("friction")), Evaluation::Grid) << name;
    // The override of held_torque stays where the term is, and goes where it is not (the library would
    // refuse an override naming no term of the problem).
    const mcmotion::nlp::RefineOptions r = spt::refine_options(c, *lift->problem);
    EXPECT_EQ(r.term_truncation_tolerance.count("held_torque"), holds ? 1u : 0u) << name;
    EXPECT_EQ(r.term_truncation_tolerance.count("contact_placement_band"), 1u) << name;
  }
  // The shipped study of the hips without control asks for the held rows over pieces (docs/injury.md).
  const spt::Config hips = spt::load_config(MCMOTION_SPT_DIR "/hips_without_control.json");
  EXPECT_EQ(hips.injury.held_tolerance, 5.0);
  EXPECT_EQ(std::count(hips.interval_terms.begin(), hips.interval_terms.end(), "held_torque"), 1);
  ASSERT_EQ(hips.scenarios.size(), 3u);
  for (const auto& s : hips.scenarios) EXPECT_EQ(s.passive, (std::vector<std::string>{"ankles", "hips"})) << s.name;
  // The whole transfer: the held rows and the peak rows over pieces in every phase.
  const auto kah = std::find_if(c.scenarios.begin(), c.scenarios.end(), [](const auto& s) { return s.name == "KAH30"; });
  const auto tp = spt::transfer_problem(c, *kah, ends, Eigen::VectorXd());
  for (int k = 0; k < tp->problem->n_phases(); ++k) {
    const mcmotion::nlp::Phase& ph = tp->problem->phase(k);
    const int held = ph.term_index("held_torque"), peak = ph.term_index(spt::kPeakTerm);
    ASSERT_GE(held, 0) << k;
    ASSERT_GE(peak, 0) << k;
    EXPECT_EQ(ph.evaluation(held), Evaluation::Interval) << k;
    EXPECT_EQ(ph.evaluation(peak), Evaluation::Interval) << k;
  }
}
