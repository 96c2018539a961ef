#pragma once
/// \file
/// \brief Static parameters of a motion problem (docs/nlp.md, "Static parameters"): scalar decision
/// variables θ that do not depend on time. Every phase of the motion shares them, and they sit after the
/// phases' variables: X = [X_0, X_1, …, θ]. Examples are an epigraph bound z on a peak, a handle's height or
/// a target seat's lateral position.
///
/// How θ enters the problem:
/// - Constraint rows: any row of any term of any phase may depend on θ affinely,
///     g_r(X, θ) = c_r(q, q̇, q̈, β) + Σ_p a_{r,p} θ_p   (a coupling (term, row, p, a_{r,p})).
///   This holds at the samples and on the pieces (the Bernstein coefficients of a constant are that
///   constant). A placement row is a world-axis difference `p_frame(q) − p_target`, so moving the target
///   along an axis by θ is the coupling a = −1 on that row. An epigraph row `h(q, …) − z ≤ 0` is a = −1.
/// - Cost: w θ + r (θ − θ_ref)² for each parameter.
/// The derivatives are exact, and so is the Hessian: the Jacobian entries of θ are the constants a, the
/// rows' curvature in θ is zero, and the cost's is 2r on the diagonal.
///
/// Parameters that change the dynamics (a segment's mass, a spring's stiffness) are not of this kind.
/// They would need θ among the Jet directions of the sample pipeline (docs/nlp.md says why they are not).

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace mcmotion {
namespace nlp {

/// \brief One static parameter: its name, bounds, initial value and cost w θ + r (θ − θ_ref)².
struct Parameter {
  std::string name;
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  double initial = 0.0;         ///< the value in an initial guess (MotionProblem::join, initial_parameters)
  double weight = 0.0;          ///< w (cost per unit of θ)
  double regularization = 0.0;  ///< r >= 0 (cost per unit of (θ − θ_ref)²)
  double reference = 0.0;       ///< θ_ref

  /// \return w θ + r (θ − θ_ref)²
  double cost(double theta) const { return weight * theta + regularization * (theta - reference) * (theta - reference); }
  /// \return d cost / dθ
  double cost_slope(double theta) const { return weight + 2.0 * regularization * (theta - reference); }
};

/// \brief Throws std::invalid_argument naming the parameter for an empty name, empty or NaN bounds, a
/// non-finite initial value outside the bounds, or a weight, regularization or reference that is not finite
/// (regularization must also be >= 0).
inline void check_parameter(const Parameter& p) {
  const std::string where = "parameter '" + p.name + "': ";
  if (p.name.empty()) throw std::invalid_argument("parameter: empty name");
  if (std::isnan(p.lower) || std::isnan(p.upper) || !(p.lower <= p.upper) || p.lower == std::numeric_limits<double>::infinity() ||
      p.upper == -std::numeric_limits<double>::infinity())
    throw std::invalid_argument(where + "empty bounds [" + std::to_string(p.lower) + ", " + std::to_string(p.upper) +
                                "]: need lower <= upper, not NaN");
  if (!std::isfinite(p.initial) || p.initial < p.lower || p.initial > p.upper)
    throw std::invalid_argument(where + "initial value " + std::to_string(p.initial) + " is not finite or not within [" +
                                std::to_string(p.lower) + ", " + std::to_string(p.upper) + "]");
  if (!std::isfinite(p.weight)) throw std::invalid_argument(where + "weight is not finite");
  if (!std::isfinite(p.regularization) || p.regularization < 0.0)
    throw std::invalid_argument(where + "regularization must be >= 0 and finite");
  if (!std::isfinite(p.reference)) throw std::invalid_argument(where + "reference is not finite");
}

/// \brief One coupled row of a phase: its row in the phase's layout, the parameter and the coefficient a.
struct ParameterEntry {
  int row, parameter;
  double coefficient;
};

/// \brief A coupling of a term's row to a parameter: row `row` of term `term` (its index in the phase)
/// gets + coefficient · θ_parameter.
struct ParameterCoupling {
  int term, row, parameter;
  double coefficient;
};

}  // namespace nlp
}  // namespace mcmotion
