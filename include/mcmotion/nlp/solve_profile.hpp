#pragma once
/// \file
/// \brief Where a solve's time goes and how large the problem is: our evaluations (f, ∇f, g, Jacobian,
/// Hessian: calls and wall time per Ipopt callback), Ipopt's own work (the rest of the wall time, with
/// its search-direction, factorization and back-solve timers), iterations and the problem's size (rows
/// per term, Jacobian and Hessian nonzeros). Filled by nlp::solve; summed over re-solves by solve_refined.

#include <map>
#include <string>

namespace mcmotion {
namespace nlp {

/// One Ipopt callback: how often it ran and its wall time.
struct CallbackTime {
  int calls = 0;
  double seconds = 0.0;
  void add(const CallbackTime& o) { calls += o.calls, seconds += o.seconds; }
};

struct SolveProfile {
  // The problem (of the last solve)
  int variables = 0;
  int equality_rows = 0, inequality_rows = 0;
  long long jacobian_nonzeros = 0, hessian_nonzeros = 0;
  std::map<std::string, int> rows_per_term;  ///< constraint rows of each term by name; "linear": the velocity rows
  std::string hessian_approximation;         ///< Ipopt's: "exact" or "limited-memory"
  // Our evaluations
  CallbackTime f, gradient, constraints, jacobian, hessian;
  // The whole solve and Ipopt's timers (wall seconds)
  int iterations = 0;
  double total_seconds = 0.0;             ///< Ipopt's OptimizeTNLP, evaluations included
  double search_direction_seconds = 0.0;  ///< Ipopt: ComputeSearchDirection (its KKT solves, and the Hessian evaluated in it)
  double factorization_seconds = 0.0;     ///< Ipopt: linear-solver factorizations
  double backsolve_seconds = 0.0;         ///< Ipopt: linear-solver back-solves
  /// Every timer of Ipopt's TimingStatistics by its name (wall s): the algorithm's steps
  /// ("UpdateBarrierParameter", "ComputeSearchDirection", "ComputeAcceptableTrialPoint", ...), the
  /// primal-dual system ("PDSystemSolverTotal": every KKT factorization and solve, the adaptive barrier's
  /// oracle included) and the linear solver's parts. Nested: a step's time includes the evaluations and
  /// the KKT solves made inside it (kkt_seconds() and ipopt_other_seconds() split the total without overlap).
  std::map<std::string, double> ipopt_timers;
  /// Iterations whose KKT system needed a primal regularization (Ipopt's lg(rg) column not "-"): each
  /// factorized the system at least twice (inertia correction).
  int regularized_iterations = 0;
  /// Factorizations of the KKT system (the condensed solver counts them; 0 with MUMPS, which does not).
  long long factorizations = 0;

  double evaluation_seconds() const {
    return f.seconds + gradient.seconds + constraints.seconds + jacobian.seconds + hessian.seconds;
  }
  /// Ipopt's own work: the wall time outside our callbacks.
  double solver_seconds() const { return total_seconds - evaluation_seconds(); }

  /// A timer of ipopt_timers (0 when absent).
  double ipopt_timer(const std::string& name) const {
    const auto it = ipopt_timers.find(name);
    return it == ipopt_timers.end() ? 0.0 : it->second;
  }
  /// The KKT work: every factorization and solve of the primal-dual system (PDSystemSolverTotal), wherever
  /// Ipopt asked for it (search direction, adaptive barrier oracle, restoration, second-order correction).
  double kkt_seconds() const { return ipopt_timer("PDSystemSolverTotal"); }
  /// What is left of the total once our evaluations and the KKT work are taken out: Ipopt's vector
  /// algebra, line search and bookkeeping, and its start-up.
  double ipopt_other_seconds() const { return solver_seconds() - kkt_seconds(); }

  /// Adds another solve's times and counts (a re-solve of the same problem); the size becomes the other's.
  void add(const SolveProfile& o) {
    f.add(o.f), gradient.add(o.gradient), constraints.add(o.constraints), jacobian.add(o.jacobian),
        hessian.add(o.hessian);
    iterations += o.iterations;
    total_seconds += o.total_seconds;
    search_direction_seconds += o.search_direction_seconds;
    factorization_seconds += o.factorization_seconds;
    backsolve_seconds += o.backsolve_seconds;
    for (const auto& [k, v] : o.ipopt_timers) ipopt_timers[k] += v;
    regularized_iterations += o.regularized_iterations;
    factorizations += o.factorizations;
    variables = o.variables, equality_rows = o.equality_rows, inequality_rows = o.inequality_rows;
    jacobian_nonzeros = o.jacobian_nonzeros, hessian_nonzeros = o.hessian_nonzeros;
    rows_per_term = o.rows_per_term;
    hessian_approximation = o.hessian_approximation;
  }
};

}  // namespace nlp
}  // namespace mcmotion
