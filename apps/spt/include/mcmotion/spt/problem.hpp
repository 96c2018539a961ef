#pragma once
// One SPT scenario as a motion problem (paper §IV): the human model of the subject, both feet (four sole
// corners each) and both palms held on their Table IV-A placements during the lift phase, the back
// frame on the initial seat at t = 0 and on the final seat at t = T_f (rest to rest), knees passive at a
// constant torque (Sc2–Sc7) or actuated (Sc1). End postures come from the static posture solver; the
// initial guess from postures along a lifted path of the back frame, fitted by the spline.
#include <memory>
#include <tuple>

#include <mcmotion/mcmotion.hpp>
#include <mcmotion/nlp/paper_terms.hpp>
#include <mcmotion/nlp/posture.hpp>
#include <mcmotion/trajectory/fit.hpp>

#include <mcmotion/spt/config.hpp>
#include <mcmotion/spt/injury.hpp>
#include <mcmotion/spt/objectives.hpp>

namespace mcmotion::spt {

mcmotion::SE3 placement_se3(const Placement& p);

mcmotion::human::HumanModel build_human(const Config& c);

/// Names of the contacts, in the order of the problem (also the order of β).
const std::vector<std::string>& contact_names();

/// Feet: the four sole corners; hands: the four palm-patch corners or one point at the palm centre
/// (`hand_points`). Palms face down on the handles: the handle pushes up along the palm's z axis; with
/// `hand_grip` = "handle" the hand may turn about the handle (the palm's y axis).
std::vector<mcmotion::Contact> build_contacts(const mcmotion::human::HumanModel& h, const Config& c);

/// The back ("seat") frame on a placement, as a posture target (full orientation: the pelvis level).
mcmotion::Contact back_target(const mcmotion::Model& m, const std::string& name, const mcmotion::SE3& where);

/// The sitting posture moved rigidly so that the back frame lands on `where` (the posture solver's start).
Eigen::VectorXd sitting_on(const mcmotion::human::HumanModel& h, const mcmotion::SE3& where);

/// Arms set for palms down on handles beside the hips (upper arm down, elbow slightly bent, forearm
/// pronated, wrist extended): the posture solver's reference, so it picks this branch of the arm IK.
Eigen::VectorXd hands_on_handles(const mcmotion::human::HumanModel& h, Eigen::VectorXd q);

struct EndPostures {
  Eigen::VectorXd start, end;
  double back_shift = 0.0;  ///< m, how far behind the Table IV-A point the back sits (see solve_end_postures)
};

/// Static postures with hands and feet on their placements and the back on each seat, within the joint
/// ranges: the initial guess's end postures (the optimizer moves them). A seat is a surface: the back sits
/// `back_shift_guess` behind the configured back points (world −x), or at the nearest multiple of 5 mm
/// within [0, seat_depth] where both postures are reachable; the shift is reported. The final posture
/// starts from the mirror image of the initial one (Table IV-A is symmetric).
EndPostures solve_end_postures(const mcmotion::human::HumanModel& h, const std::vector<mcmotion::Contact>& contacts,
                               const Config& c);

/// Everything one scenario needs; the problem refers to `human.model`, so this is not copyable.
struct ScenarioProblem {
  mcmotion::human::HumanModel human;
  std::vector<mcmotion::Contact> contacts;
  EndPostures ends;
  ConstantTorqueSplit split;  ///< the constant-torque rows: carried by the distribution, held by the NLP
  std::unique_ptr<mcmotion::nlp::MotionProblem> problem;
  ScenarioProblem() = default;
  ScenarioProblem(const ScenarioProblem&) = delete;
  ScenarioProblem& operator=(const ScenarioProblem&) = delete;
};

/// The paper's terms `terms` (nlp::add_paper_terms) and, with cost.hand_force > 0, ∫ Σ_hands |F_hand / BW|² dt.
void add_study_terms(mcmotion::nlp::Phase& phase, const mcmotion::nlp::PaperTerms& terms, const Config& c);

/// With constraints.evaluation "interval": puts each term of constraints.interval_terms that some phase of
/// `problem` has over pieces, in every phase that has it. The conditional terms (held_torque where a
/// scenario holds rows, hand_peak with cost.peak_hand_force) are left out where a phase lacks them. Call it
/// after every term is added.
void set_interval_terms(mcmotion::nlp::MotionProblem& problem, const Config& c);

/// Position of `sc` in c.scenarios (by name; 0 if absent), for messages that name the scenario's keys.
std::size_t scenario_index(const Config& c, const Scenario& sc);

/// Builds the scenario's problem. `ends` may be passed in (they do not depend on the knee torque).
std::unique_ptr<ScenarioProblem> build_scenario(const Config& c, const Scenario& sc, const EndPostures* ends = nullptr);

/// Initial guess: postures with hands and feet on their placements along a path of the back frame from
/// the initial to the final seat (straight line lifted by `lift_height`·sin(πs), yaw interpolated),
/// fitted by the spline under the boundary conditions; β = beta_initial; T = duration_initial.
Eigen::VectorXd initial_guess(const ScenarioProblem& sp, const Config& c);

}  // namespace mcmotion::spt
