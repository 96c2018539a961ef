#pragma once
// The whole sitting pivot transfer as a motion of three contact phases (docs/spt.md, "The whole
// transfer"): pre-lift (feet, hands and buttocks on the initial seat; from a seated upright posture at
// rest the trunk bends forward and the arms take the load), lift (feet and hands: the paper's problem)
// and post-lift (feet, hands and buttocks on the target seat; it ends seated upright at rest). The
// contacts of each phase come from the configuration (`phases`); a contact that a phase has and the next
// one lacks is released at zero load there (seat-off), one that the next phase adds touches down on its
// placement unloaded (seat-on), so forces are continuous across both switches (nlp/events.hpp), and q, q̇,
// q̈ and β are too (nlp/junction.hpp). The pelvis is at rest on the seat at both switches. All three
// durations are free within their bounds; the knee torque is the scenario's in every phase, or zero where
// a phase's knees are "passive".
#include <mcmotion/spt/problem.hpp>

namespace mcmotion::spt {

/// Where the back ("seat") frame sits on each seat: the seat placements of the transfer's seated phases.
struct SeatPlacements {
  mcmotion::SE3 initial, final;
  std::string from;  ///< "lift solution" or "initial guess"
};

/// The seats from a lift solution: the back frame at its start (s = 0) and its end (s = 1), where the lift's
/// optimum placed it along each seat's depth (so the lift solution seeds the lift phase as it is).
SeatPlacements seats_from_lift(const ScenarioProblem& lift, const Eigen::VectorXd& x);

/// The seats of the lift's initial guess: Table IV-A's back frames moved back by `ends.back_shift`.
SeatPlacements seats_from_guess(const Config& c, const EndPostures& ends);

/// The contacts of a seat (`seat` "initial_seat" or "final_seat"): one per patch (`phases.seat_patches`: each
/// buttock's four corners, and each posterior thigh's with "buttocks_and_thighs"), named "<seat>_<frame>"
/// (e.g. "initial_seat_l_buttock"), each on the placement its frame has in the posture `seated` (z up),
/// with the seat's friction and α.
std::vector<mcmotion::Contact> seat_contacts(const mcmotion::human::HumanModel& h, const Config& c,
                                             const std::string& seat, const Eigen::VectorXd& seated);

/// The seat a contact of the transfer belongs to: "initial_seat" or "final_seat" when its name starts with
/// one of them (seat_contacts names each patch so), else "".
std::string seat_of_contact(const std::string& contact_name);

/// Whether a contact of the transfer belongs to a seat (seat_of_contact is not empty).
inline bool is_seat_contact(const std::string& contact_name) { return !seat_of_contact(contact_name).empty(); }

/// Everything one whole-transfer scenario needs; `problem` refers to `human.model`, so this is not copyable.
struct TransferProblem {
  mcmotion::human::HumanModel human;
  std::vector<std::vector<mcmotion::Contact>> contacts;  ///< per phase, in the order of its β
  std::vector<std::string> phase_names;
  SeatPlacements seats;
  Eigen::VectorXd start, end;  ///< the fixed seated upright postures at rest (first and last phase)
  std::vector<ConstantTorqueSplit> splits;  ///< per phase: the constant-torque rows carried and held
  std::unique_ptr<mcmotion::nlp::MotionProblem> problem;
  TransferProblem() = default;
  TransferProblem(const TransferProblem&) = delete;
  TransferProblem& operator=(const TransferProblem&) = delete;
};

/// The seated upright posture on a seat at rest: hands and feet on their placements, the back frame on
/// `seat`, the trunk and arms as near the model's sitting posture with hands on the handles as they go.
/// Throws std::runtime_error when it is out of reach within the joint ranges.
/// \param q0 where the posture solver starts (nullptr: the reference itself)
Eigen::VectorXd seated_upright(const mcmotion::human::HumanModel& h, const Config& c, const mcmotion::SE3& seat,
                               const char* which, const Eigen::VectorXd* q0 = nullptr);

/// Builds the transfer of scenario `sc` with its seats on `seats`. Throws std::invalid_argument for a
/// configuration the library refuses (named by the phase), std::runtime_error for an unreachable posture.
std::unique_ptr<TransferProblem> build_transfer(const Config& c, const Scenario& sc, const SeatPlacements& seats);

/// The start point: the lift phase from `lift_x` (a solution of `lift`, with its multipliers by key when
/// `lift_solution` has them) or else from the lift's initial guess; the seated phases by postures from the
/// seated upright ones to the lift's ends (the trunk bending forward, then straightening), durations and β
/// from the configuration.
mcmotion::nlp::SolveResult transfer_guess(TransferProblem& tp, const Config& c, ScenarioProblem& lift,
                                          const mcmotion::nlp::SolveResult* lift_solution);

}  // namespace mcmotion::spt
