#pragma once
/// \file
/// \brief What a solve is asked (SolverOptions) and what it returns (SolveResult), without Ipopt.

#include <Eigen/Core>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "mcmotion/nlp/kkt_solver.hpp"
#include "mcmotion/nlp/solve_profile.hpp"
#include "mcmotion/nlp/term_set.hpp"

namespace mcmotion {
namespace nlp {

struct IterationInfo {
  int iteration;
  double cost, infeasibility, dual_infeasibility, seconds;
};

/// The Hessian of the Lagrangian Ipopt works with.
enum class HessianMode {
  Auto,  ///< Exact where the problem has second derivatives, else LimitedMemory (SolveResult::hessian says why)
  LimitedMemory,  ///< Ipopt's L-BFGS approximation (no second derivatives needed)
  Exact           ///< MotionProblem::lagrangian_hessian (eval_h); std::invalid_argument where a term has none
};

struct SolverOptions {
  int max_iterations = 500;
  /// Default Auto, i.e. exact for grid rows and templated terms: on the SPT it converges in 40 iterations
  /// where the limited-memory Hessian stalls after 515 (docs/nlp.md, "Exact Hessian").
  HessianMode hessian = HessianMode::Auto;
  /// Ipopt's μ at a warm start (with multipliers); unset: 1e-2 with the exact Hessian, 1e-6 with the
  /// limited-memory one. Measured on SPT Sc7 warm-started from Sc1 (exact Hessian): 1e-6 → 76 iterations,
  /// 1e-4 → 46, 1e-2 → 26, all to the same optimum (1e-7 relative); a cold start takes 48.
  std::optional<double> warm_start_mu;
  double tolerance = 1e-6;
  double acceptable_tolerance = 1e-4;
  int print_level = 0;
  /// Default Mumps. Condensed: same iterates up to rounding, far cheaper factorizations when the problem
  /// has many inequality rows and few variables (benchmarks/README.md, "KKT solver").
  KktSolver kkt_solver = KktSolver::Mumps;
  std::map<std::string, std::string> string_options;  ///< passed to Ipopt as is
  std::map<std::string, double> numeric_options;
  std::map<std::string, int> integer_options;
  /// Called every iteration; return false to stop the solve.
  std::function<bool(const IterationInfo&)> callback;
  /// Stalled-objective acceptance (stall_rule.hpp), off when 0: the solve stops, accepted, at a feasible
  /// iterate (infeasibility <= stall_violation) once `stall_iterations` iterations have not lowered the
  /// best feasible cost by more than stall_relative_change (relative).
  int stall_iterations = 0;
  double stall_relative_change = 1e-6;
  double stall_violation = 1e-6;
};

struct SolveResult {
  std::string status;    ///< "converged", "acceptable", "stalled objective", or Ipopt's reason
  bool success = false;  ///< converged, acceptable or stalled objective
  int iterations = 0;
  double seconds = 0.0;
  /// "exact" or "limited-memory": the Hessian the solve used; with Auto's fallback, why (e.g. "limited-memory:
  /// exact Hessian: rows over pieces ...")
  std::string hessian;
  double cost = 0.0;
  std::vector<NamedValue> cost_terms;  ///< MotionProblem::cost_terms at x
  double max_violation = 0.0;          ///< at the returned X on the optimization samples
  double max_truncation = 0.0;         ///< interval mode: largest truncation of the interval rows at X (solve_refined)
  std::map<std::string, double> term_truncation;  ///< the same per interval term, in its rows' units
  int refinements = 0;                            ///< interval mode: re-solves after splitting pieces (solve_refined)
  /// interval mode (solve_refined): empty when every piece's truncation is within the tolerance and every
  /// knot span where an interval row is nearly active has pieces; otherwise what is left uncovered (the
  /// refinement rounds ran out)
  std::string interval_gaps;
  Eigen::VectorXd x;
  Eigen::VectorXd z_lower, z_upper, lambda;  ///< multipliers (bounds, constraints), for warm starts
  SolveProfile profile;                      ///< where the time went, the problem's size
};

/// The value of the cost term called `name` (0 when there is none).
inline double cost_term(const std::vector<NamedValue>& terms, const std::string& name) {
  for (const auto& [n, v] : terms)
    if (n == name) return v;
  return 0.0;
}

}  // namespace nlp
}  // namespace mcmotion
