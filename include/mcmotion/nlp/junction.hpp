#pragma once
/// \file
/// \brief The rows of a junction between phase k and phase k+1 (docs/nlp.md, "Phases"), in physical time:
///   position      q_k(1) − q_{k+1}(0) = 0                                   (linear in the control points)
///   velocity      T_{k+1} q'_k(1) − T_k q'_{k+1}(0) = 0                      (bilinear in P and T)
///   acceleration  T_{k+1}² q''_k(1) − T_k² q''_{k+1}(0) = 0                  (C2 only)
///   β             β^k_c(1) − β^{k+1}_c(0) = 0 for each contact c in both phases (forces continuous)
/// i.e. q'_k(1)/T_k = q'_{k+1}(0)/T_{k+1} and q''_k(1)/T_k² = q''_{k+1}(0)/T_{k+1}² multiplied out, so the
/// rows are polynomials in (P, T) with exact first and second derivatives. Each row is
///   r = T_R^o d_L − T_L^o d_R,  d_L = Σ w_i x_i + c_L (phase k at s = 1),  d_R likewise (phase k+1 at s = 0),
/// o the derivative order (0 for the position and β rows), w the spline's (or β spline's) basis
/// derivatives at that end, c the contribution of fixed control points.

#include <algorithm>
#include <map>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "mcmotion/nlp/decision_vector.hpp"
#include "mcmotion/trajectory/basis.hpp"

namespace mcmotion {
namespace nlp {

/// How smooth the motion is across a junction: C1 (q and q̇ continuous; q̈, hence torques and forces, may
/// jump) or C2 (also q̈: the default).
enum class Continuity { C1 = 1, C2 = 2 };

/// \brief The junction between a phase and the next one, with its events.
struct Junction {
  Continuity continuity = Continuity::C2;
  /// Contacts of the earlier phase (absent from the later one) that carry zero force at its end: a
  /// release at zero load (seat-off).
  std::vector<std::string> release;
  /// Contacts of the later phase (absent from the earlier one) that start on their placement (seat-on).
  std::vector<std::string> touch_down;
  /// The touch-down contacts also start with zero force (the forces are then continuous across a landing).
  bool touch_down_unloaded = false;
  /// β of every contact in both phases continuous at the junction (else the shared contacts' forces jump
  /// where the weights do, even with q̈ continuous).
  bool beta_continuity = true;
  double force_scale = 0.0;  ///< N, the zero-force rows are divided by it (0: the model's weight)
  /// N, a released (or unloaded touch-down) contact's force within ±this along each held axis (0: exactly
  /// zero). Under the least-squares distribution an exact zero needs the multipliers of eqs. 8–13 to be
  /// orthogonal to the contact's force directions (docs/nlp.md, "Phases"); a small tolerance with a β
  /// spline (beta_control_points > 1) lets the weights unload the contact instead.
  double release_tolerance = 0.0;
  /// Every contact of the earlier phase on its placement at the junction (the released ones at their
  /// release, the others where they go on). Leave off when the phases' own terms already hold the contacts
  /// at their ends (e.g. PaperTerms::placement_at_ends), which would repeat these rows.
  bool hold_contacts = true;
};

/// \brief One row of a junction as r = T_R^o d_L − T_L^o d_R (file comment), with global columns.
struct JunctionRow {
  std::string key;
  int order = 0;                               ///< power of the durations: 0, 1 or 2
  std::vector<std::pair<int, double>> left, right;  ///< (column, weight) of d_L, d_R, one per column
  double left_constant = 0.0, right_constant = 0.0;
  int T_left = -1, T_right = -1;  ///< columns of T_k and T_{k+1} (used when order > 0)

  /// \return r at x (global)
  double value(const Eigen::VectorXd& x) const {
    const double dL = side(left, left_constant, x), dR = side(right, right_constant, x);
    if (order == 0) return dL - dR;
    return power(x[T_right]) * dL - power(x[T_left]) * dR;
  }
  /// \brief ∂r/∂x as (column, value), sorted by column, one per column.
  std::vector<std::pair<int, double>> gradient(const Eigen::VectorXd& x) const {
    std::map<int, double> g;
    const double pR = order ? power(x[T_right]) : 1.0, pL = order ? power(x[T_left]) : 1.0;
    for (const auto& [c, w] : left) g[c] += pR * w;
    for (const auto& [c, w] : right) g[c] -= pL * w;
    if (order) {
      g[T_right] += order * dpower(x[T_right]) * side(left, left_constant, x);
      g[T_left] -= order * dpower(x[T_left]) * side(right, right_constant, x);
    }
    return {g.begin(), g.end()};
  }
  /// \brief The columns of the gradient (its structure), sorted.
  std::vector<int> columns() const {
    std::map<int, double> g;
    for (const auto& e : left) g[e.first];
    for (const auto& e : right) g[e.first];
    if (order) g[T_left], g[T_right];
    std::vector<int> out;
    for (const auto& e : g) out.push_back(e.first);
    return out;
  }
  /// \brief ∇²r as (row, column, value) with row ≥ column; zero for order 0.
  std::vector<std::tuple<int, int, double>> hessian(const Eigen::VectorXd& x) const {
    std::vector<std::tuple<int, int, double>> h;
    if (!order) return h;
    const double tR = x[T_right], tL = x[T_left];
    const double d1R = order == 1 ? 1.0 : 2.0 * tR, d1L = order == 1 ? 1.0 : 2.0 * tL;  // d(T^o)/dT
    for (const auto& [c, w] : left) h.emplace_back(std::max(c, T_right), std::min(c, T_right), d1R * w);
    for (const auto& [c, w] : right) h.emplace_back(std::max(c, T_left), std::min(c, T_left), -d1L * w);
    if (order == 2) {
      h.emplace_back(T_right, T_right, 2.0 * side(left, left_constant, x));
      h.emplace_back(T_left, T_left, -2.0 * side(right, right_constant, x));
    }
    return h;
  }

 private:
  double power(double T) const { return order == 1 ? T : T * T; }
  double dpower(double T) const { return order == 1 ? 1.0 : T; }  // d(T^o)/dT / o
  static double side(const std::vector<std::pair<int, double>>& s, double constant, const Eigen::VectorXd& x) {
    double d = constant;
    for (const auto& [c, w] : s) d += w * x[c];
    return d;
  }
};

/// \brief d^o q_j/ds^o at s of a phase as (column, weight) of its free control points plus a constant from
/// the fixed ones (tied points share a column: their weights add up). `col0`: the phase's first column.
inline void spline_end_weights(const DecisionVector& X, const Eigen::MatrixXd& fixed_P, int j, double s, int order,
                               int col0, std::vector<std::pair<int, double>>& weights, double& constant) {
  BasisValues<double> b;
  basis_derivatives(X.knots(), s, order, b);
  std::map<int, double> w;
  constant = 0.0;
  for (int i = 0; i < static_cast<int>(b.d.cols()); ++i) {
    const double c = b.d(order, i);
    if (c == 0.0) continue;
    const int v = X.parameterization().variable(j, b.first + i);
    if (v >= 0) w[col0 + v] += c;
    else constant += c * fixed_P(j, b.first + i);
  }
  weights.assign(w.begin(), w.end());
}

}  // namespace nlp
}  // namespace mcmotion
