#pragma once
/// \file
/// \brief The Ipopt adapter: a thin TNLP that delegates to a MotionProblem (the only file including
/// Ipopt). MUMPS, limited-memory Hessian by default; user options pass through; warm start from any X;
/// one progress line per iteration (iteration, cost, infeasibility, time) through a callback that can
/// stop the solve.

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <map>
#include <set>
#include <tuple>
#include <string>

#include "mcmotion/nlp/motion_problem.hpp"

namespace mcmotion {
namespace nlp {

struct IterationInfo {
  int iteration;
  double cost, infeasibility, dual_infeasibility, seconds;
};

struct SolverOptions {
  int max_iterations = 500;
  double tolerance = 1e-6;
  double acceptable_tolerance = 1e-4;
  int print_level = 0;
  std::map<std::string, std::string> string_options;  ///< passed to Ipopt as is
  std::map<std::string, double> numeric_options;
  std::map<std::string, int> integer_options;
  /// Called every iteration; return false to stop the solve.
  std::function<bool(const IterationInfo&)> callback;
  /// Stalled-objective acceptance, off when 0. A feasible iterate has a primal infeasibility <=
  /// `stall_violation`; an improvement lowers the best feasible cost f* by more than
  /// `stall_relative_change` * max(1, |f*|). The solve stops, accepted, at a feasible iterate within that
  /// tolerance of f* once `stall_iterations` iterations have passed without an improvement (restoration
  /// phases start the count again). For problems where the limited-memory multipliers keep flapping
  /// around an optimum that no longer moves, so that Ipopt's own tests, which need a small dual
  /// infeasibility, are not met.
  int stall_iterations = 0;
  double stall_relative_change = 1e-6;
  double stall_violation = 1e-6;
};

struct SolveResult {
  std::string status;    ///< "converged", "acceptable", "stalled objective", or Ipopt's reason
  bool success = false;  ///< converged, acceptable or stalled objective
  int iterations = 0;
  double seconds = 0.0;
  double cost = 0.0;
  Eigen::Vector3d cost_terms = Eigen::Vector3d::Zero();
  double max_violation = 0.0;  ///< at the returned X on the optimization samples
  double max_truncation = 0.0; ///< interval mode: largest truncation of the interval rows at X (solve_refined)
  std::map<std::string, double> term_truncation;  ///< the same per interval term, in its rows' units
  int refinements = 0;         ///< interval mode: re-solves after splitting pieces (solve_refined)
  /// interval mode (solve_refined): empty when every piece's truncation is within the tolerance and every
  /// knot span where an interval row is nearly active has pieces; otherwise what is left uncovered (the
  /// refinement rounds ran out)
  std::string interval_gaps;
  Eigen::VectorXd x;
  Eigen::VectorXd z_lower, z_upper, lambda;  ///< multipliers (bounds, constraints), for warm starts
};

namespace detail {
inline std::string status_name(Ipopt::SolverReturn s) {
  switch (s) {
    case Ipopt::SUCCESS: return "converged";
    case Ipopt::STOP_AT_ACCEPTABLE_POINT: return "acceptable";
    case Ipopt::MAXITER_EXCEEDED: return "maximum iterations reached";
    case Ipopt::CPUTIME_EXCEEDED: return "time limit reached";
    case Ipopt::STOP_AT_TINY_STEP: return "stopped at a tiny step";
    case Ipopt::LOCAL_INFEASIBILITY: return "locally infeasible";
    case Ipopt::USER_REQUESTED_STOP: return "stopped by the callback";
    case Ipopt::DIVERGING_ITERATES: return "diverging iterates";
    case Ipopt::RESTORATION_FAILURE: return "restoration failed";
    case Ipopt::ERROR_IN_STEP_COMPUTATION: return "error in step computation";
    case Ipopt::INVALID_NUMBER_DETECTED: return "invalid number detected";
    case Ipopt::INTERNAL_ERROR: return "Ipopt internal error";
    default: return "Ipopt failure (" + std::to_string(static_cast<int>(s)) + ")";
  }
}

class MotionTNLP : public Ipopt::TNLP {
 public:
  MotionTNLP(MotionProblem& p, const Eigen::VectorXd& x0, const SolverOptions& o, const SolveResult* warm)
      : p_(p), x0_(x0), o_(o), warm_(warm) {
    start_ = std::chrono::steady_clock::now();
  }
  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac, Ipopt::Index& nnz_h, IndexStyleEnum& style) override {
    n = p_.n_variables();
    m = p_.n_constraints();
    nnz_jac = p_.jacobian_nnz();
    nnz_h = 0;
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* xl, Ipopt::Number* xu, Ipopt::Index m, Ipopt::Number* gl, Ipopt::Number* gu) override {
    Eigen::VectorXd lo, hi;
    p_.variable_bounds(lo, hi);
    Eigen::Map<Eigen::VectorXd>(xl, n) = lo;
    Eigen::Map<Eigen::VectorXd>(xu, n) = hi;
    p_.constraint_bounds(lo, hi);
    Eigen::Map<Eigen::VectorXd>(gl, m) = lo;
    Eigen::Map<Eigen::VectorXd>(gu, m) = hi;
    return true;
  }
  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z, Ipopt::Number* zl, Ipopt::Number* zu, Ipopt::Index m,
                          bool init_lambda, Ipopt::Number* lambda) override {
    if (init_x) Eigen::Map<Eigen::VectorXd>(x, n) = x0_;
    if (init_z || init_lambda) {
      if (!warm_ || warm_->z_lower.size() != n || warm_->lambda.size() != m) return false;
      if (init_z) {
        Eigen::Map<Eigen::VectorXd>(zl, n) = warm_->z_lower;
        Eigen::Map<Eigen::VectorXd>(zu, n) = warm_->z_upper;
      }
      if (init_lambda) Eigen::Map<Eigen::VectorXd>(lambda, m) = warm_->lambda;
    }
    return true;
  }
  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number& f) override {
    return guard([&] { f = p_.cost(Eigen::Map<const Eigen::VectorXd>(x, n)); });
  }
  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number* g) override {
    return guard([&] {
      Eigen::VectorXd grad;
      p_.cost_gradient(Eigen::Map<const Eigen::VectorXd>(x, n), grad);
      Eigen::Map<Eigen::VectorXd>(g, n) = grad;
    });
  }
  bool eval_g(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Index m, Ipopt::Number* g) override {
    return guard([&] {
      Eigen::VectorXd gv;
      p_.constraints(Eigen::Map<const Eigen::VectorXd>(x, n), gv);
      Eigen::Map<Eigen::VectorXd>(g, m) = gv;
    });
  }
  bool eval_jac_g(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Index nele, Ipopt::Index* iRow, Ipopt::Index* jCol,
                  Ipopt::Number* values) override {
    if (!values) {
      std::vector<int> r, c;
      p_.jacobian_structure(r, c);
      for (Ipopt::Index e = 0; e < nele; ++e) {
        iRow[e] = r[e];
        jCol[e] = c[e];
      }
      return true;
    }
    return guard([&] {
      Eigen::VectorXd v;
      p_.constraint_jacobian(Eigen::Map<const Eigen::VectorXd>(x, n), v);
      Eigen::Map<Eigen::VectorXd>(values, nele) = v;
    });
  }
  bool intermediate_callback(Ipopt::AlgorithmMode mode, Ipopt::Index iter, Ipopt::Number obj, Ipopt::Number inf_pr, Ipopt::Number inf_du,
                             Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Index,
                             const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    iterations_ = iter;
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    if (o_.callback && !o_.callback(IterationInfo{iter, obj, inf_pr, inf_du, t})) return false;
    if (o_.stall_iterations <= 0) return true;
    if (mode != Ipopt::RegularMode) {  // the restoration phase has its own objective
      stall_since_ = -1;
      return true;
    }
    const bool feasible = inf_pr <= o_.stall_violation;
    const auto tol = [&] { return o_.stall_relative_change * std::max(1.0, std::abs(stall_best_)); };
    if (feasible && (stall_since_ < 0 || obj < stall_best_ - tol())) {
      stall_best_ = obj;  // a feasible iterate lowered the cost by more than the tolerance
      stall_since_ = 0;
      return true;
    }
    if (stall_since_ < 0) return true;
    stalled_ = ++stall_since_ >= o_.stall_iterations && feasible && obj <= stall_best_ + tol();
    return !stalled_;
  }
  void finalize_solution(Ipopt::SolverReturn status, Ipopt::Index n, const Ipopt::Number* x, const Ipopt::Number* zl, const Ipopt::Number* zu,
                         Ipopt::Index m, const Ipopt::Number* g, const Ipopt::Number* lambda, Ipopt::Number obj, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    result_.z_lower = Eigen::Map<const Eigen::VectorXd>(zl, n);
    result_.z_upper = Eigen::Map<const Eigen::VectorXd>(zu, n);
    result_.lambda = Eigen::Map<const Eigen::VectorXd>(lambda, m);
    const bool stalled = stalled_ && status == Ipopt::USER_REQUESTED_STOP;
    result_.status = stalled ? "stalled objective" : status_name(status);
    result_.success = status == Ipopt::SUCCESS || status == Ipopt::STOP_AT_ACCEPTABLE_POINT || stalled;
    result_.x = Eigen::Map<const Eigen::VectorXd>(x, n);
    result_.cost = obj;
    Eigen::VectorXd lo, hi;
    p_.constraint_bounds(lo, hi);
    double viol = 0.0;
    for (Ipopt::Index i = 0; i < m; ++i) viol = std::max({viol, lo[i] - g[i], g[i] - hi[i]});
    result_.max_violation = viol;
  }
  SolveResult result_;
  int iterations_ = 0;
  bool stalled_ = false;  ///< the stall acceptance stopped the solve

 private:
  template <typename F>
  bool guard(F f) {
    try {
      f();
      return true;
    } catch (const MotionProblem::EvaluationError&) {
      return false;  // Ipopt cuts the step back
    }
  }
  MotionProblem& p_;
  Eigen::VectorXd x0_;
  SolverOptions o_;
  const SolveResult* warm_;
  std::chrono::steady_clock::time_point start_;
  double stall_best_ = 0.0;  ///< lowest cost of a feasible iterate (improvements above the tolerance only)
  int stall_since_ = -1;     ///< iterations since it was set; -1: none yet
};
}  // namespace detail

/// \brief Solves the problem from x0. Warm start: pass a previous result as `warm` (its multipliers are
/// used and Ipopt starts with a small barrier parameter), x0 may then be its x.
inline SolveResult solve(MotionProblem& problem, const Eigen::VectorXd& x0, const SolverOptions& options = {},
                         const SolveResult* warm = nullptr) {
  if (x0.size() != problem.n_variables()) throw std::invalid_argument("solve: x0 has the wrong size");
  if (options.stall_iterations < 0 || !(options.stall_relative_change >= 0.0) || !(options.stall_violation >= 0.0))
    throw std::invalid_argument("solve: stall_iterations, stall_relative_change and stall_violation must be >= 0");
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetIntegerValue("print_level", options.print_level);
  app->Options()->SetStringValue("linear_solver", "mumps");
  app->Options()->SetStringValue("hessian_approximation", "limited-memory");
  app->Options()->SetIntegerValue("max_iter", options.max_iterations);
  app->Options()->SetNumericValue("tol", options.tolerance);
  app->Options()->SetNumericValue("acceptable_tol", options.acceptable_tolerance);
  app->Options()->SetStringValue("mu_strategy", "adaptive");
  if (warm && warm->lambda.size() == problem.n_constraints()) {
    app->Options()->SetStringValue("warm_start_init_point", "yes");
    app->Options()->SetNumericValue("mu_init", 1e-6);
    app->Options()->SetNumericValue("warm_start_bound_push", 1e-9);
    app->Options()->SetNumericValue("warm_start_mult_bound_push", 1e-9);
    app->Options()->SetStringValue("mu_strategy", "monotone");
  }
  auto set = [](bool ok, const std::string& k) {
    if (!ok) throw std::invalid_argument("solve: Ipopt rejected option '" + k + "' (unknown name, wrong type or out of range)");
  };
  for (const auto& [k, v] : options.string_options) set(app->Options()->SetStringValue(k, v), k);
  for (const auto& [k, v] : options.numeric_options) set(app->Options()->SetNumericValue(k, v), k);
  for (const auto& [k, v] : options.integer_options) {  // an integer for a real option (e.g. "bound_push": 1) is that real
    const Ipopt::SmartPtr<const Ipopt::RegisteredOption> reg = app->RegOptions()->GetOption(k);
    const bool real = Ipopt::IsValid(reg) && reg->Type() == Ipopt::OT_Number;
    set(real ? app->Options()->SetNumericValue(k, static_cast<double>(v)) : app->Options()->SetIntegerValue(k, v), k);
  }
  if (app->Initialize() != Ipopt::Solve_Succeeded) throw std::runtime_error("solve: Ipopt failed to initialize (bad option?)");
  detail::MotionTNLP* raw = new detail::MotionTNLP(problem, x0, options, warm);
  Ipopt::SmartPtr<Ipopt::TNLP> nlp = raw;
  const auto t0 = std::chrono::steady_clock::now();
  const Ipopt::ApplicationReturnStatus st = app->OptimizeTNLP(nlp);
  SolveResult r = raw->result_;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.iterations = raw->iterations_;
  if (r.x.size() == 0) {  // Ipopt stopped before finalize (e.g. invalid option or failing start)
    r.x = x0;
    r.status = "Ipopt returned " + std::to_string(static_cast<int>(st));
    r.success = false;
  }
  try {
    r.cost = problem.cost(r.x);
    r.cost_terms = problem.cost_terms();
  } catch (const MotionProblem::EvaluationError& e) {
    r.status += std::string(" (final point not evaluable: ") + e.what() + ")";
    r.success = false;
  }
  return r;
}

/// \brief A warm start for another problem from a solution `from` of a problem with rows `from_keys`
/// (MotionProblem::row_keys): x and the bound multipliers as they are, each constraint multiplier of the
/// row with the same key in `to_keys`, 0 for a row `from` did not have.
inline SolveResult carry_multipliers(const SolveResult& from, const std::vector<std::string>& from_keys, const std::vector<std::string>& to_keys) {
  if (from.lambda.size() != static_cast<Eigen::Index>(from_keys.size()))
    throw std::invalid_argument("carry_multipliers: the keys do not match the solution's constraint multipliers");
  std::map<std::string, double> by_key;
  for (std::size_t i = 0; i < from_keys.size(); ++i) by_key[from_keys[i]] = from.lambda[static_cast<Eigen::Index>(i)];
  SolveResult warm = from;
  warm.lambda.setZero(static_cast<Eigen::Index>(to_keys.size()));
  for (std::size_t i = 0; i < to_keys.size(); ++i) {
    const auto it = by_key.find(to_keys[i]);
    if (it != by_key.end()) warm.lambda[static_cast<Eigen::Index>(i)] = it->second;
  }
  return warm;
}

struct RefineOptions {
  double truncation_tolerance = 1e-3;  ///< pieces whose truncation is above (in the rows' units) are halved
  int max_rounds = 3;                  ///< re-solves after halving pieces or adding spans
  /// >= 0: pieces only on the knot spans where an interval row comes within this distance of its bounds
  /// (checked at the start and after every solve; the other spans keep grid rows); < 0: every span
  double focus_margin = -1.0;
  /// Per-term overrides (term name -> value) for terms in other units, e.g. placement rows in m and rad
  /// beside torques in N·m. A negative focus margin for a term: its rows never call for pieces.
  std::map<std::string, double> term_truncation_tolerance, term_focus_margin;

  double truncation_for(const std::string& term) const { return lookup(term_truncation_tolerance, term, truncation_tolerance); }
  double focus_for(const std::string& term) const { return lookup(term_focus_margin, term, focus_margin); }
  /// The two as callables for MotionProblem (they refer to these options: use them while the options live).
  MotionProblem::TermValue truncation() const {
    return [this](const std::string& t) { return truncation_for(t); };
  }
  MotionProblem::TermValue focus() const {
    return [this](const std::string& t) { return focus_for(t); };
  }

 private:
  static double lookup(const std::map<std::string, double>& m, const std::string& k, double fallback) {
    const auto it = m.find(k);
    return it == m.end() ? fallback : it->second;
  }
};

/// \brief Interval mode with a truncation check (issue 8): solves; then adds pieces on the spans where the
/// interval rows became nearly active (with `focus_margin`) and halves the pieces whose Taylor truncation
/// exceeds the tolerance, and re-solves from the last solution, until nothing changes or `max_rounds`
/// re-solves have run. Each re-solve is warm-started with the previous multipliers: unchanged rows keep
/// theirs, the rows of a halved piece start from half of their parent's, new rows from 0 (without them
/// Ipopt's limited-memory steps wander far from the previous optimum). The result carries the final
/// truncation; a grid-only problem is solved once.
inline SolveResult solve_refined(MotionProblem& problem, const Eigen::VectorXd& x0, const SolverOptions& options,
                                 const RefineOptions& refine = {}, const SolveResult* warm = nullptr) {
  SolveResult carried;
  if (problem.has_interval_terms() && refine.focus_margin >= 0.0) {
    // The warm start's multipliers belong to the rows before the focus: carry them by row key.
    const bool carry = warm && warm->lambda.size() == problem.n_constraints();
    const std::vector<std::string> before = carry ? problem.row_keys() : std::vector<std::string>();
    problem.set_interval_spans(problem.near_active_spans(x0, refine.focus()));
    if (carry) {
      carried = carry_multipliers(*warm, before, problem.row_keys());
      warm = &carried;
    }
  }
  SolveResult r = solve(problem, x0, options, warm && warm->lambda.size() == problem.n_constraints() ? warm : nullptr);
  if (!problem.has_interval_terms()) return r;
  while (r.refinements < refine.max_rounds) {
    using Key = std::tuple<int, int, int, int, int>;  // term, sample, row, piece, coefficient
    std::map<Key, double> old;
    const auto old_rows = problem.row_info();
    const bool have = r.lambda.size() == problem.n_constraints();
    for (std::size_t k = 0; have && k < old_rows.size(); ++k) {
      const auto& ri = old_rows[k];
      old[Key{ri.term, ri.sample, ri.row, ri.piece, ri.coefficient}] = r.lambda[static_cast<Eigen::Index>(k)];
    }
    const Eigen::VectorXd old_linear = have ? Eigen::VectorXd(r.lambda.tail(problem.n_linear_rows())) : Eigen::VectorXd();
    // New spans first (their pieces start unrefined), then halving by truncation; `parent` composes both.
    std::vector<int> parent, halving;
    bool changed = false;
    if (refine.focus_margin >= 0.0) {
      std::set<int> spans = problem.interval_spans();
      for (int sp : problem.near_active_spans(r.x, refine.focus())) spans.insert(sp);
      if (spans != problem.interval_spans()) {
        problem.set_interval_spans(spans, &parent);
        changed = true;
      }
    }
    if (!changed) {
      changed = problem.refine_intervals(r.x, refine.truncation(), 16, &halving) > 0;
      parent = halving;
    }
    if (!changed) break;
    SolveResult start = r;
    start.lambda.setZero(problem.n_constraints());
    const auto& rows = problem.row_info();
    for (std::size_t k = 0; have && k < rows.size(); ++k) {
      const auto& ri = rows[k];
      const int from = ri.piece >= 0 ? parent[ri.piece] : -1;
      if (ri.piece >= 0 && from < 0) continue;  // a new piece
      const bool halved = ri.piece >= 0 && std::count(parent.begin(), parent.end(), from) == 2;
      const auto it = old.find(Key{ri.term, ri.sample, ri.row, from, ri.coefficient});
      if (it != old.end()) start.lambda[static_cast<Eigen::Index>(k)] = halved ? 0.5 * it->second : it->second;
    }
    if (have) start.lambda.tail(problem.n_linear_rows()) = old_linear;
    const int rounds = r.refinements + 1, iterations = r.iterations;
    const double seconds = r.seconds;
    r = solve(problem, r.x, options, have ? &start : nullptr);
    r.refinements = rounds;
    r.seconds += seconds;
    r.iterations += iterations;
  }
  int above = 0;
  for (const auto& t : problem.interval_truncation(r.x)) {
    r.max_truncation = std::max(r.max_truncation, t.error);
    for (std::size_t k = 0; k < t.term_error.size(); ++k)
      if (problem.evaluation(static_cast<int>(k)) == Evaluation::Interval) {
        double& m = r.term_truncation[problem.terms()[k]->name()];
        m = std::max(m, t.term_error[k]);
      }
    above += !problem.within(t, refine.truncation());
  }
  if (above) r.interval_gaps = std::to_string(above) + " piece(s) with truncation above its tolerance";
  if (refine.focus_margin >= 0.0) {
    int missing = 0;
    for (int sp : problem.near_active_spans(r.x, refine.focus())) missing += !problem.interval_spans().count(sp);
    if (missing) r.interval_gaps += (above ? "; " : "") + std::to_string(missing) + " nearly active knot span(s) without pieces";
  }
  return r;
}

}  // namespace nlp
}  // namespace mcmotion
