#pragma once
/// \file
/// \brief The paper's formulation added to a generic MotionProblem (docs/nlp.md, "The paper's terms"):
/// - eq. 5: every contact frame on its placement (ContactPlacementConstraint, at the middle Gauss node of
///   each span or at every node, optionally at the ends; with placement_band > 0 a ±band at the other
///   nodes, ContactPlacementBand), friction cones and unilaterality of every point force
///   (FrictionConstraint, rows divided by the body weight);
/// - joint torque limits of every actuated coordinate (TorqueLimitConstraint);
/// - eq. 14: torque_weight · ∫ Σ Γ² dt over the actuated coordinates (TorqueSquaredIntegrand)
///   + jerk_weight · ∫ Σ q⃛² dt (JerkCost) + duration_weight · T (DurationCost).

#include "mcmotion/nlp/motion_problem.hpp"

namespace mcmotion {
namespace nlp {

struct PaperTerms {
  double torque_weight = 1e-2, jerk_weight = 1e-5, duration_weight = 4.0;  ///< eq. 14's a, b, c
  double unilateral_epsilon = 1.0;                                         ///< N, minimum normal force
  double friction_scale = 0.0;       ///< N, scale of the friction rows (0: the model's weight)
  double torque_limit_margin = 0.0;  ///< samples keep |Γ| ≤ (1 − margin) · limit (between samples: see the report)
  bool placement_every_node = false;  ///< contact placement at every Gauss node (else the middle one of each span)
  bool placement_at_ends = false;     ///< also at s = 0 and s = 1 (leave off when the end postures are fixed)
  /// > 0: at the other Gauss nodes the placement residuals stay within ±this (m, rad): ContactPlacementBand
  double placement_band = 0.0;
  Evaluation evaluation = Evaluation::Grid;  ///< how the friction and torque-limit terms are imposed
};

/// \brief Throws std::invalid_argument naming the first setting out of its range (weights and ε >= 0,
/// margin in [0, 1), band >= 0, all finite).
inline void check_paper_terms(const PaperTerms& s) {
  auto need = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("motion problem: ") + what);
  };
  auto nonneg = [](double x) { return x >= 0.0 && std::isfinite(x); };
  need(nonneg(s.torque_weight) && nonneg(s.jerk_weight) && nonneg(s.duration_weight),
       "cost weights must be >= 0 and finite");
  need(nonneg(s.unilateral_epsilon), "unilateral_epsilon (minimum normal force) must be >= 0 and finite");
  need(nonneg(s.friction_scale), "friction_scale must be >= 0 and finite");
  need(s.torque_limit_margin >= 0.0 && s.torque_limit_margin < 1.0, "torque_limit_margin must be in [0, 1)");
  need(nonneg(s.placement_band), "placement_band must be >= 0 and finite");
}

/// \brief The settings of a problem with the paper's terms: the generic problem's and the terms'.
struct PaperProblemSettings : MotionProblemSettings, PaperTerms {};

/// \brief Adds the paper's constraint and cost terms to one phase (once, before solving).
inline void add_paper_terms(Phase& p, const PaperTerms& s) {
  check_paper_terms(s);
  const Model& model = p.model();
  const ForceDistribution& fd = p.distribution();
  // Cost coordinates: those the force distribution does not fix and the phase does not hold (the floating
  // base, the constant-torque and the held joints are not actuated).
  const std::vector<int> fixed = p.unactuated_coordinates();
  std::vector<int> actuated_coordinates;
  for (int k = 0; k < model.nv(); ++k)
    if (std::find(fixed.begin(), fixed.end(), k) == fixed.end()) actuated_coordinates.push_back(k);
  p.add_integrand(std::make_shared<TorqueSquaredIntegrand>(actuated_coordinates, s.torque_weight));
  p.add_trajectory_cost(std::make_shared<JerkCost>(p.knots(), s.jerk_weight));
  p.add_trajectory_cost(std::make_shared<DurationCost>(s.duration_weight));
  p.add_constraint(
      std::make_shared<ContactPlacementConstraint>(p.contacts(), s.placement_every_node, s.placement_at_ends));
  if (s.placement_band > 0.0 && !s.placement_every_node && p.settings().nodes_per_span > 1)
    p.add_constraint(std::make_shared<ContactPlacementBand>(p.contacts(), s.placement_band));
  const double weight = scalar_value(model.weight());
  p.add_constraint(std::make_shared<FrictionConstraint>(
                       fd, s.unilateral_epsilon, s.friction_scale > 0.0 ? s.friction_scale : std::max(weight, 1e-12)),
                   s.evaluation);
  std::vector<int> limited;
  for (int k : fd.torque_limited_coordinates(model))
    if (std::find(fixed.begin(), fixed.end(), k) == fixed.end()) limited.push_back(k);
  if (!limited.empty())
    p.add_constraint(std::make_shared<TorqueLimitConstraint>(model, limited, s.torque_limit_margin), s.evaluation);
}

/// \brief Adds the paper's terms to every phase of `p`.
inline void add_paper_terms(MotionProblem& p, const PaperTerms& s) {
  for (int k = 0; k < p.n_phases(); ++k) add_paper_terms(p.phase(k), s);
}

/// \brief A MotionProblem with the paper's terms (arguments as MotionProblem's).
inline MotionProblem make_paper_problem(const Model& model, std::vector<Contact> contacts,
                                        std::vector<std::string> constant_torque, Eigen::VectorXd targets,
                                        const PaperProblemSettings& settings,
                                        std::vector<CoordinateConditions> boundary = {}) {
  MotionProblem p(model, std::move(contacts), std::move(constant_torque), std::move(targets), settings,
                  std::move(boundary));
  add_paper_terms(p, settings);
  return p;
}

}  // namespace nlp
}  // namespace mcmotion
