#pragma once
/// \file
/// \brief Which constant-torque rows the contacts can carry in the closed form of eqs. 8–13, decided
/// before solving from the rank and conditioning of Ω along a set of configurations (e.g. the initial
/// guess).
///
/// Ω = C W⁻¹ Cᵀ is regular exactly when the rows of C (the effects of the point forces on the base and
/// constant-torque coordinates) are independent; W only scales, so the test is on C with unit weights:
/// Ω(unit) = C Cᵀ. A constant-torque coordinate's row reads only the contacts in its joint's subtree,
/// so a leg whose foot carries a wrench (6 independent components with three or more non-collinear points)
/// holds at most 6 constant-torque rows: the paper's condition J_{1,e} ≠ 0 is the one-row case. The base
/// rows are taken first (all must be carried, or the contacts cannot balance the base at all), then the
/// constant-torque rows in the given order: a row is carried if, with the rows carried before it, Ω's
/// condition number stays within `max_condition` at every configuration. The others are left for the
/// caller: hold them by trajectory constraints (Phase::hold_torques) or refuse the problem.

#include <Eigen/SVD>
#include <limits>
#include <string>
#include <vector>

#include "mcmotion/algorithm/jacobian.hpp"
#include "mcmotion/contact/force_distribution.hpp"

namespace mcmotion {

/// \brief The outcome of analyze_constant_torque_rows.
struct ConstantTorqueRank {
  std::vector<std::string> carried;    ///< constant-torque coordinates the closed form holds
  std::vector<std::string> uncarried;  ///< those it cannot (their rows would make Ω singular)
  bool base_ok = true;                 ///< the contacts balance the base (all base rows carried)
  /// Largest condition number of Ω (unit weights) over the configurations, with the carried rows.
  double condition = 0.0;
  /// Numerical rank of the full set of rows (base and constant torque) at its worst configuration.
  int rank = 0;
  int rows = 0;  ///< base + constant-torque rows
  std::string message;  ///< empty if every row is carried; else names the rows left out and why

  bool all_carried() const { return base_ok && uncarried.empty(); }
};

namespace detail {
/// Condition number of C_S C_Sᵀ (rows S of C): (σ_max/σ_min)², infinity for a zero σ_min.
inline double rows_condition(const Eigen::MatrixXd& C, const std::vector<int>& rows) {
  if (rows.empty()) return 1.0;
  Eigen::MatrixXd S(static_cast<Eigen::Index>(rows.size()), C.cols());
  for (std::size_t i = 0; i < rows.size(); ++i) S.row(static_cast<Eigen::Index>(i)) = C.row(rows[i]);
  if (S.rows() > S.cols()) return std::numeric_limits<double>::infinity();
  const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(S).singularValues();
  const double lo = sv[sv.size() - 1], hi = sv[0];
  return lo > 0.0 ? (hi / lo) * (hi / lo) : std::numeric_limits<double>::infinity();
}
}  // namespace detail

/// \brief Which of `constant_torque` the contacts can carry along `configurations`.
/// \param constant_torque coordinate names, in the order of preference (earlier rows are kept first)
/// \param configurations at least one q (size nv each)
/// \param max_condition Ω's condition number above which a row counts as dependent (default 1e10, below
///        the ForceDistribution's 1e12 failure threshold so that the solve never meets the edge)
/// Throws std::invalid_argument for what ForceDistribution rejects (unknown coordinates, open chains).
inline ConstantTorqueRank analyze_constant_torque_rows(const Model& model, const std::vector<Contact>& contacts,
                                                       const std::vector<std::string>& constant_torque,
                                                       const std::vector<Eigen::VectorXd>& configurations,
                                                       double max_condition = 1e10) {
  if (configurations.empty()) throw std::invalid_argument("constant-torque rank: no configuration");
  const ForceDistribution fd(model, contacts, constant_torque);
  ForceDistributionData fdd(fd);
  Data data(model);
  std::vector<Eigen::MatrixXd> C;
  for (const auto& q : configurations) {
    if (q.size() != model.nv() || !q.allFinite())
      throw std::invalid_argument("constant-torque rank: a configuration has the wrong size or is not finite");
    compute_joint_jacobians(model, data, q);
    fd.compute_effects(model, data, fdd);
    C.push_back(fdd.C);
  }
  auto worst = [&](const std::vector<int>& rows) {
    double w = 0.0;
    for (const auto& c : C) w = std::max(w, detail::rows_condition(c, rows));
    return w;
  };
  ConstantTorqueRank r;
  r.rows = fd.n_rows();
  std::vector<int> kept;
  for (int i = 0; i < fd.n_base_rows(); ++i) kept.push_back(i);
  const double base_condition = worst(kept);
  r.base_ok = base_condition <= max_condition;
  for (int i = 0; i < fd.n_constant_torque(); ++i) {
    std::vector<int> trial = kept;
    trial.push_back(fd.n_base_rows() + i);
    if (r.base_ok && worst(trial) <= max_condition) {
      kept = trial;
      r.carried.push_back(constant_torque[static_cast<std::size_t>(i)]);
    } else {
      r.uncarried.push_back(constant_torque[static_cast<std::size_t>(i)]);
    }
  }
  r.condition = worst(kept);
  r.rank = static_cast<int>(C.size() ? fd.n_rows() : 0);
  for (const auto& c : C) {
    const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(c).singularValues();
    int rank = 0;
    for (int k = 0; k < sv.size(); ++k)
      if (sv[k] > sv[0] / std::sqrt(max_condition)) ++rank;
    r.rank = std::min(r.rank, rank);
  }
  if (!r.base_ok) {
    r.message = "the contacts cannot balance the floating base (Omega's base block has condition " +
                std::to_string(base_condition) + ")";
  } else if (!r.uncarried.empty()) {
    std::string names;
    for (const auto& n : r.uncarried) names += (names.empty() ? "'" : ", '") + n + "'";
    r.message = "the contacts cannot carry the constant-torque rows of " + names + ": Omega has rank " +
                std::to_string(r.rank) + " of " + std::to_string(r.rows) +
                " rows along the configurations (a contact wrench below a joint has at most 6 independent "
                "components)";
  }
  return r;
}

}  // namespace mcmotion
