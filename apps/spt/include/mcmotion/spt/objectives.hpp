#pragma once
// The clinical objectives and the environment as unknowns (docs/injury.md), as static parameters of the
// motion problem (nlp/parameters.hpp): the peak-hand-force epigraph (cost.peak_hand_force) and the
// placements the optimizer chooses (environment.parameters).
#include <string>

#include <Eigen/Core>
#include <mcmotion/nlp/motion_problem.hpp>
#include <nlohmann/json.hpp>

#include <mcmotion/spt/config.hpp>

namespace mcmotion::spt {

/// The epigraph parameter z (BW²) and the term of its rows.
inline const std::string kPeakParameter = "peak_hand_force";
inline const std::string kPeakTerm = "hand_peak";
/// z's upper bound: a hand load of 5 body weights.
inline constexpr double kMaxPeakBodyWeights = 5.0;

/// \brief With cost.peak_hand_force > 0: the parameter z ∈ [0, 25] BW² with the cost w z, and in every
/// phase with hands the rows |F_hand / BW|² − z <= 0 of each hand (nlp::ContactResultantConstraint coupled
/// to z with −1), at the samples and checked everywhere. Call once every phase is built.
void add_peak_hand_force(mcmotion::nlp::MotionProblem& p, const Config& c);

/// \brief The placements of `c.environment` as parameters of a one-phase lift problem (offsets in m from the
/// configured placements, cost regularization · θ²), coupled with −1 to the rows they move: the hands'
/// world x, y, z rows of contact_placement and contact_placement_band ("handles_y" moves the right hand by
/// −θ and the left by +θ), the final back frame's y and z rows (final_back). Throws std::invalid_argument
/// for a problem of several phases or without those rows.
void add_environment_parameters(mcmotion::nlp::MotionProblem& p, const Config& c);

/// \brief Sets z in x (when the problem has the epigraph) to 1.05 × the largest |F_hand / BW|² of the motion
/// at x on 10 points per sample of every phase, within z's bounds, so that its rows hold at the start. Points
/// where the forces cannot be computed are skipped.
void start_peak_bound(const mcmotion::nlp::MotionProblem& p, Eigen::VectorXd& x);

/// \return the parameters at x for a summary: {name: value} (m for placements, BW² for z), with
/// "peak_hand_force_bound_N" = BW √z when the epigraph is there; an empty object without parameters
nlohmann::json parameters_json(const mcmotion::nlp::MotionProblem& p, const Eigen::VectorXd& x);

}  // namespace mcmotion::spt
