#pragma once
// Injury levels of the SPT study (docs/injury.md): which joints a scenario leaves without voluntary
// control (the knees at their FES torque, ankles, hips, trunk at zero), the published passive moments the
// configuration switches on, and the split of the constant-torque rows into those the closed form carries
// and those the NLP holds by trajectory constraints (or refuses), decided from the rank of Ω before solving.
#include <string>
#include <vector>

#include <mcmotion/contact/constant_torque_rank.hpp>
#include <mcmotion/human/human_model.hpp>
#include <mcmotion/multibody/passive_torques.hpp>
#include <mcmotion/nlp/phase.hpp>

#include <mcmotion/spt/config.hpp>

namespace mcmotion::spt {

/// \brief The model coordinates of a joint group or coordinate name: "knees", "ankles" (dorsiflexion,
/// inversion, rotation), "hips" (flexion, abduction, rotation), "trunk" (the lumbar joint's three), or one
/// coordinate of the model. Throws std::invalid_argument naming `where` for an unknown name.
std::vector<std::string> joint_coordinates(const mcmotion::Model& model, const std::string& name,
                                           const std::string& where);

/// \brief The constant-torque coordinates of a scenario in a phase and their targets (N·m, the model's
/// sign): the knees at −knee_torque (or 0 when the phase's knees are "passive"), then every coordinate of
/// `sc.passive` at 0. Throws std::invalid_argument for an unknown name or a coordinate named twice.
struct ConstantTorqueSet {
  std::vector<std::string> names;
  Eigen::VectorXd targets = Eigen::VectorXd(0);
};
ConstantTorqueSet constant_torque_set(const mcmotion::Model& model, const Scenario& sc, std::size_t index,
                                      const std::string& knees = "fes");

/// \brief The rows the force distribution carries and those held by trajectory constraints.
struct ConstantTorqueSplit {
  ConstantTorqueSet carried, held;
  mcmotion::ConstantTorqueRank rank;
};

/// \brief Splits `set` by analyze_constant_torque_rows along `configurations` (e.g. the initial guess's
/// postures). With `injury.uncarried` = "refuse", rows the contacts cannot carry throw std::invalid_argument
/// naming them (`where` says which scenario and phase); so does a base the contacts cannot balance.
ConstantTorqueSplit split_constant_torque(const mcmotion::Model& model, const std::vector<mcmotion::Contact>& contacts,
                                          const ConstantTorqueSet& set,
                                          const std::vector<Eigen::VectorXd>& configurations, const Config& c,
                                          const std::string& where);

/// \brief The published passive moments of `injury.passive_moments` (human/passive_moments.hpp) with
/// `injury.damping`; empty when none is listed. A group's coordinates without a published moment (the
/// ankle's axial rotation) are skipped; a coordinate named alone must have one.
mcmotion::PassiveTorques study_passive_torques(const mcmotion::Model& model, const Config& c);

/// \brief Applies the injury to a phase built with `split.carried`: the passive moments and the held rows
/// (Phase::hold_torques with `injury.held_tolerance`). Call before the paper's terms.
void apply_injury(mcmotion::nlp::Phase& phase, const ConstantTorqueSplit& split,
                  const mcmotion::PassiveTorques& passive, const Config& c);

/// \brief The checks of the injury settings that need the model (spt::check_config): every name in
/// `injury.passive_moments` and each scenario's `passive` known; with "refuse", every scenario's rows
/// carried by the lift's contacts at the model's sitting posture. Throws std::invalid_argument naming the key.
void check_injury(const mcmotion::human::HumanModel& h, const std::vector<mcmotion::Contact>& lift_contacts,
                  const Config& c);

/// \brief The postures along which Ω's rank is checked: `from`, `to` and three blends between them.
std::vector<Eigen::VectorXd> blended_postures(const Eigen::VectorXd& from, const Eigen::VectorXd& to);

/// \brief The constant-torque rows of a result for the summary: carried, held, Ω's rank and condition.
nlohmann::json split_json(const ConstantTorqueSplit& s);

}  // namespace mcmotion::spt
