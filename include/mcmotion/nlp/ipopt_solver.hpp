#pragma once
/// \file
/// \brief The Ipopt adapter: a thin TNLP that delegates to any Problem (problem.hpp: a Phase, a
/// MotionProblem of several phases, …), and `solve` (the only file
/// including Ipopt, and the one place where ±inf bounds become Ipopt's ±2e19). MUMPS; user options pass
/// through; warm start from any X and multipliers; one callback per iteration
/// (iteration, cost, infeasibilities, time) that can stop the solve; optional stalled-objective
/// acceptance (stall_rule.hpp). Hessian: Ipopt's limited-memory approximation or the exact one
/// (SolverOptions::hessian, Problem::lagrangian_hessian). `solve_refined` with Ipopt: the overload at the end.

#include <IpIpoptApplication.hpp>
#include <IpIpoptData.hpp>
#include <IpTNLP.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <string>

#include "mcmotion/nlp/ipopt_condensed_solver.hpp"
#include "mcmotion/nlp/problem.hpp"
#include "mcmotion/nlp/solve_refined.hpp"
#include "mcmotion/nlp/solve_result.hpp"
#include "mcmotion/nlp/stall_rule.hpp"

namespace mcmotion {
namespace nlp {

/// Ipopt's infinity for bounds (nlp_lower_bound_inf / nlp_upper_bound_inf are ±1e19 by default).
constexpr double kIpoptInfinity = 2e19;

namespace detail {
inline std::string status_name(Ipopt::SolverReturn s) {
  switch (s) {
    case Ipopt::SUCCESS:
      return "converged";
    case Ipopt::STOP_AT_ACCEPTABLE_POINT:
      return "acceptable";
    case Ipopt::MAXITER_EXCEEDED:
      return "maximum iterations reached";
    case Ipopt::CPUTIME_EXCEEDED:
      return "time limit reached";
    case Ipopt::STOP_AT_TINY_STEP:
      return "stopped at a tiny step";
    case Ipopt::LOCAL_INFEASIBILITY:
      return "locally infeasible";
    case Ipopt::USER_REQUESTED_STOP:
      return "stopped by the callback";
    case Ipopt::DIVERGING_ITERATES:
      return "diverging iterates";
    case Ipopt::RESTORATION_FAILURE:
      return "restoration failed";
    case Ipopt::ERROR_IN_STEP_COMPUTATION:
      return "error in step computation";
    case Ipopt::INVALID_NUMBER_DETECTED:
      return "invalid number detected";
    case Ipopt::INTERNAL_ERROR:
      return "Ipopt internal error";
    default:
      return "Ipopt failure (" + std::to_string(static_cast<int>(s)) + ")";
  }
}

class MotionTNLP : public Ipopt::TNLP {
 public:
  MotionTNLP(Problem& p, const Eigen::VectorXd& x0, const SolverOptions& o, const SolveResult* warm)
      : p_(p), x0_(x0), o_(o), warm_(warm), stall_(o.stall_iterations, o.stall_relative_change, o.stall_violation) {
    start_ = std::chrono::steady_clock::now();
  }
  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac, Ipopt::Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = p_.n_variables();
    m = p_.n_constraints();
    nnz_jac = p_.jacobian_nnz();
    nnz_h = o_.hessian == HessianMode::Exact ? p_.hessian_nnz() : 0;
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* xl, Ipopt::Number* xu, Ipopt::Index m, Ipopt::Number* gl,
                       Ipopt::Number* gu) override {
    Eigen::VectorXd lo, hi;
    p_.variable_bounds(lo, hi);
    Eigen::Map<Eigen::VectorXd>(xl, n) = lo.cwiseMax(-kIpoptInfinity);
    Eigen::Map<Eigen::VectorXd>(xu, n) = hi.cwiseMin(kIpoptInfinity);
    p_.constraint_bounds(lo, hi);
    Eigen::Map<Eigen::VectorXd>(gl, m) = lo.cwiseMax(-kIpoptInfinity);
    Eigen::Map<Eigen::VectorXd>(gu, m) = hi.cwiseMin(kIpoptInfinity);
    return true;
  }
  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z, Ipopt::Number* zl,
                          Ipopt::Number* zu, Ipopt::Index m, bool init_lambda, Ipopt::Number* lambda) override {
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
    return guard(result_.profile.f, [&] { f = p_.cost(Eigen::Map<const Eigen::VectorXd>(x, n)); });
  }
  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number* g) override {
    return guard(result_.profile.gradient, [&] {
      Eigen::VectorXd grad;
      p_.cost_gradient(Eigen::Map<const Eigen::VectorXd>(x, n), grad);
      Eigen::Map<Eigen::VectorXd>(g, n) = grad;
    });
  }
  bool eval_g(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Index m, Ipopt::Number* g) override {
    return guard(result_.profile.constraints, [&] {
      Eigen::VectorXd gv;
      p_.constraints(Eigen::Map<const Eigen::VectorXd>(x, n), gv);
      Eigen::Map<Eigen::VectorXd>(g, m) = gv;
    });
  }
  bool eval_jac_g(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Index nele, Ipopt::Index* iRow,
                  Ipopt::Index* jCol, Ipopt::Number* values) override {
    if (!values) {
      std::vector<int> r, c;
      p_.jacobian_structure(r, c);
      return copy_structure(r, c, nele, iRow, jCol);
    }
    return guard(result_.profile.jacobian, [&] {
      Eigen::VectorXd v;
      p_.constraint_jacobian(Eigen::Map<const Eigen::VectorXd>(x, n), v);
      Eigen::Map<Eigen::VectorXd>(values, nele) = v;
    });
  }
  bool eval_h(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number obj_factor, Ipopt::Index m,
              const Ipopt::Number* lambda, bool, Ipopt::Index nele, Ipopt::Index* iRow, Ipopt::Index* jCol,
              Ipopt::Number* values) override {
    if (o_.hessian != HessianMode::Exact) return false;
    if (!values) {
      std::vector<int> r, c;
      p_.hessian_structure(r, c);
      return copy_structure(r, c, nele, iRow, jCol);
    }
    if (!x || !lambda) return false;
    return guard(result_.profile.hessian, [&] {
      Eigen::VectorXd v;
      p_.lagrangian_hessian(Eigen::Map<const Eigen::VectorXd>(x, n), obj_factor,
                            Eigen::Map<const Eigen::VectorXd>(lambda, m), v);
      Eigen::Map<Eigen::VectorXd>(values, nele) = v;
    });
  }
  bool intermediate_callback(Ipopt::AlgorithmMode mode, Ipopt::Index iter, Ipopt::Number obj, Ipopt::Number inf_pr,
                             Ipopt::Number inf_du, Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number,
                             Ipopt::Number, Ipopt::Index, const Ipopt::IpoptData* ip_data,
                             Ipopt::IpoptCalculatedQuantities*) override {
    iterations_ = iter;
    if (ip_data && iter > 0 && ip_data->info_regu_x() > 0.0) ++result_.profile.regularized_iterations;
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    if (o_.callback && !o_.callback(IterationInfo{iter, obj, inf_pr, inf_du, t})) return false;
    return !stall_.update(mode == Ipopt::RegularMode, obj, inf_pr);
  }
  void finalize_solution(Ipopt::SolverReturn status, Ipopt::Index n, const Ipopt::Number* x, const Ipopt::Number* zl,
                         const Ipopt::Number* zu, Ipopt::Index m, const Ipopt::Number* g, const Ipopt::Number* lambda,
                         Ipopt::Number obj, const Ipopt::IpoptData* ip_data,
                         Ipopt::IpoptCalculatedQuantities*) override {
    if (ip_data) {  // Ipopt's own timers (TimingStats has no const accessor)
      Ipopt::TimingStatistics& ts = const_cast<Ipopt::IpoptData*>(ip_data)->TimingStats();
      result_.profile.search_direction_seconds = ts.ComputeSearchDirection().TotalWallclockTime();
      result_.profile.factorization_seconds = ts.LinearSystemFactorization().TotalWallclockTime();
      result_.profile.backsolve_seconds = ts.LinearSystemBackSolve().TotalWallclockTime();
      const std::pair<const char*, Ipopt::TimedTask&> timers[] = {
          {"OverallAlgorithm", ts.OverallAlgorithm()},
          {"PrintProblemStatistics", ts.PrintProblemStatistics()},
          {"InitializeIterates", ts.InitializeIterates()},
          {"UpdateHessian", ts.UpdateHessian()},
          {"OutputIteration", ts.OutputIteration()},
          {"UpdateBarrierParameter", ts.UpdateBarrierParameter()},
          {"ComputeSearchDirection", ts.ComputeSearchDirection()},
          {"ComputeAcceptableTrialPoint", ts.ComputeAcceptableTrialPoint()},
          {"AcceptTrialPoint", ts.AcceptTrialPoint()},
          {"CheckConvergence", ts.CheckConvergence()},
          {"PDSystemSolverTotal", ts.PDSystemSolverTotal()},
          {"PDSystemSolverSolveOnce", ts.PDSystemSolverSolveOnce()},
          {"ComputeResiduals", ts.ComputeResiduals()},
          {"StdAugSystemSolverMultiSolve", ts.StdAugSystemSolverMultiSolve()},
          {"LinearSystemScaling", ts.LinearSystemScaling()},
          {"LinearSystemSymbolicFactorization", ts.LinearSystemSymbolicFactorization()},
          {"LinearSystemFactorization", ts.LinearSystemFactorization()},
          {"LinearSystemBackSolve", ts.LinearSystemBackSolve()},
          {"LinearSystemStructureConverter", ts.LinearSystemStructureConverter()},
          {"LinearSystemStructureConverterInit", ts.LinearSystemStructureConverterInit()},
          {"QualityFunctionSearch", ts.QualityFunctionSearch()},
          {"TryCorrector", ts.TryCorrector()}};
      for (const auto& [name, task] : timers) result_.profile.ipopt_timers[name] = task.TotalWallclockTime();
    }
    result_.z_lower = Eigen::Map<const Eigen::VectorXd>(zl, n);
    result_.z_upper = Eigen::Map<const Eigen::VectorXd>(zu, n);
    result_.lambda = Eigen::Map<const Eigen::VectorXd>(lambda, m);
    const bool stalled = stall_.fired() && status == Ipopt::USER_REQUESTED_STOP;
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

 private:
  static bool copy_structure(const std::vector<int>& r, const std::vector<int>& c, Ipopt::Index nele,
                             Ipopt::Index* iRow, Ipopt::Index* jCol) {
    for (Ipopt::Index e = 0; e < nele; ++e) {
      iRow[e] = r[e];
      jCol[e] = c[e];
    }
    return true;
  }
  /// Runs an evaluation, timed into `time`; an EvaluationError makes Ipopt cut the step back.
  template <typename F>
  bool guard(CallbackTime& time, F f) {
    const auto t0 = std::chrono::steady_clock::now();
    bool ok = true;
    try {
      f();
    } catch (const EvaluationError&) {
      ok = false;
    }
    ++time.calls;
    time.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return ok;
  }
  Problem& p_;
  Eigen::VectorXd x0_;
  SolverOptions o_;
  const SolveResult* warm_;
  std::chrono::steady_clock::time_point start_;
  StallRule stall_;
};
}  // namespace detail

/// \brief The problem's size into a profile: variables, equality and inequality rows, rows per term, nonzeros.
inline void describe(Problem& problem, SolveProfile& profile, bool exact_hessian = false) {
  Eigen::VectorXd lo, hi;
  problem.constraint_bounds(lo, hi);
  profile.variables = problem.n_variables();
  profile.equality_rows = static_cast<int>((lo.array() == hi.array()).count());
  profile.inequality_rows = static_cast<int>(lo.size()) - profile.equality_rows;
  profile.jacobian_nonzeros = problem.jacobian_nnz();
  profile.hessian_nonzeros = exact_hessian ? problem.hessian_nnz() : 0;
  profile.hessian_approximation = exact_hessian ? "exact" : "limited-memory";
  profile.rows_per_term = problem.rows_per_group();
}

namespace detail {
/// Every option onto Ipopt, each Set checked (Ipopt answers false for an unknown name, a wrong type or a
/// value out of its range; unchecked, `tolerance: -1` silently ran with Ipopt's default).
inline void apply_options(Ipopt::IpoptApplication& app, const SolverOptions& options, bool exact, bool warm) {
  auto set = [](bool ok, const std::string& k, const std::string& value) {
    if (!ok)
      throw std::invalid_argument("solve: Ipopt rejected option '" + k + "' = " + value +
                                  " (unknown name, wrong type or out of range)");
  };
  auto str = [&](const std::string& k, const std::string& v) { set(app.Options()->SetStringValue(k, v), k, v); };
  auto real = [&](const std::string& k, double v) {
    std::ostringstream os;
    os << v;
    set(std::isfinite(v) && app.Options()->SetNumericValue(k, v), k, os.str());
  };
  auto integer = [&](const std::string& k, int v) { set(app.Options()->SetIntegerValue(k, v), k, std::to_string(v)); };
  str("sb", "yes");
  integer("print_level", options.print_level);
  if (options.kkt_solver == KktSolver::Condensed && !MCMOTION_HAVE_CONDENSED_KKT)
    throw std::invalid_argument(
        "solve: kkt_solver Condensed is not built here (Ipopt's internal headers were not found at configure "
        "time: run scripts/install_deps.sh, then configure again)");
  str("linear_solver", options.kkt_solver == KktSolver::Condensed ? "custom" : "mumps");
  str("hessian_approximation", exact ? "exact" : "limited-memory");
  integer("max_iter", options.max_iterations);
  real("tol", options.tolerance);
  real("acceptable_tol", options.acceptable_tolerance);
  str("mu_strategy", "adaptive");
  if (warm) {
    str("warm_start_init_point", "yes");
    real("mu_init", options.warm_start_mu.value_or(exact ? 1e-2 : 1e-6));
    real("warm_start_bound_push", 1e-9);
    real("warm_start_mult_bound_push", 1e-9);
    str("mu_strategy", "monotone");
  }
  for (const auto& [k, v] : options.string_options) {
    // Only MUMPS is built here (ma97 aborts the process); SolverOptions::kkt_solver chooses the condensed solver.
    if (k == "linear_solver" && (v != "mumps" || options.kkt_solver != KktSolver::Mumps))
      throw std::invalid_argument("solve: linear_solver '" + v +
                                  "' is not available (only mumps; kkt_solver chooses the condensed solver)");
    str(k, v);
  }
  for (const auto& [k, v] : options.numeric_options) real(k, v);
  for (const auto& [k, v] : options.integer_options) {  // an integer for a real option (e.g. "bound_push": 1)
    const Ipopt::SmartPtr<const Ipopt::RegisteredOption> reg = app.RegOptions()->GetOption(k);
    if (Ipopt::IsValid(reg) && reg->Type() == Ipopt::OT_Number) real(k, static_cast<double>(v));
    else integer(k, v);
  }
}
}  // namespace detail

/// \brief Checks solver options without solving: the stall rule's and warm-start values, and every Ipopt
/// option (names, types, ranges) on a scratch Ipopt application. Throws std::invalid_argument naming
/// the option; solve() makes the same checks.
inline void check_solver_options(const SolverOptions& options) {
  if (options.max_iterations < 0) throw std::invalid_argument("solve: max_iterations must be >= 0");
  static_cast<void>(StallRule(options.stall_iterations, options.stall_relative_change,
                              options.stall_violation));  // throws on bad values
  if (options.warm_start_mu && !(*options.warm_start_mu > 0.0 && std::isfinite(*options.warm_start_mu)))
    throw std::invalid_argument("solve: warm_start_mu must be positive and finite");
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", 0);
  for (const bool exact : {false, true}) detail::apply_options(*app, options, exact, true);
}

/// \brief Solves the problem from x0. Warm start: pass a previous result as `warm` (its multipliers are
/// used and Ipopt starts with a small barrier parameter), x0 may then be its x.
inline SolveResult solve(Problem& problem, const Eigen::VectorXd& x0, const SolverOptions& options = {},
                         const SolveResult* warm = nullptr) {
  if (x0.size() != problem.n_variables()) throw std::invalid_argument("solve: x0 has the wrong size");
  check_solver_options(options);
  // Second derivatives everywhere? Exact says which term has none before Ipopt starts; Auto falls back.
  const std::string unavailable =
      options.hessian == HessianMode::LimitedMemory ? std::string() : problem.exact_hessian_unavailable(x0);
  if (options.hessian == HessianMode::Exact && !unavailable.empty()) throw std::invalid_argument(unavailable);
  const bool exact = options.hessian != HessianMode::LimitedMemory && unavailable.empty();
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  detail::apply_options(*app, options, exact, warm && warm->lambda.size() == problem.n_constraints());
  if (app->Initialize() != Ipopt::Solve_Succeeded)
    throw std::runtime_error("solve: Ipopt failed to initialize (bad option?)");
  SolverOptions used = options;
  used.hessian = exact ? HessianMode::Exact : HessianMode::LimitedMemory;
  detail::MotionTNLP* raw = new detail::MotionTNLP(problem, x0, used, warm);
  Ipopt::SmartPtr<Ipopt::TNLP> nlp = raw;
  const auto t0 = std::chrono::steady_clock::now();
  Ipopt::ApplicationReturnStatus st;
#if MCMOTION_HAVE_CONDENSED_KKT
  Ipopt::SmartPtr<detail::CondensedAugSystemSolver> condensed;
  if (options.kkt_solver == KktSolver::Condensed) {
    condensed = new detail::CondensedAugSystemSolver;
    Ipopt::SmartPtr<Ipopt::NLP> adapter = new Ipopt::TNLPAdapter(nlp, Ipopt::ConstPtr(app->Jnlst()));
    Ipopt::SmartPtr<Ipopt::AlgorithmBuilder> builder = new Ipopt::AlgorithmBuilder(Ipopt::GetRawPtr(condensed));
    st = app->OptimizeNLP(adapter, builder);
  } else {
    st = app->OptimizeTNLP(nlp);
  }
#else
  st = app->OptimizeTNLP(nlp);
#endif
  SolveResult r = raw->result_;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.iterations = raw->iterations_;
  r.hessian = exact ? "exact" : unavailable.empty() ? "limited-memory" : "limited-memory: " + unavailable;
  r.profile.iterations = r.iterations;
  r.profile.total_seconds = r.seconds;
  describe(problem, r.profile, exact);
#if MCMOTION_HAVE_CONDENSED_KKT
  if (Ipopt::IsValid(condensed)) r.profile.factorizations = condensed->factorizations();
#endif
  if (r.x.size() == 0) {  // Ipopt stopped before finalize (e.g. invalid option or failing start)
    r.x = x0;
    r.status = "Ipopt returned " + std::to_string(static_cast<int>(st));
    r.success = false;
  }
  try {
    r.cost = problem.cost(r.x);
    r.cost_terms = problem.cost_parts();
  } catch (const EvaluationError& e) {
    r.status += std::string(" (final point not evaluable: ") + e.what() + ")";
    r.success = false;
  }
  return r;
}

/// \brief solve_refined (solve_refined.hpp) with Ipopt's `solve` and these options.
inline SolveResult solve_refined(MotionProblem& problem, const Eigen::VectorXd& x0, const SolverOptions& options,
                                 const RefineOptions& refine = {}, const SolveResult* warm = nullptr) {
  return solve_refined(
      problem, x0,
      [&options](Problem& p, const Eigen::VectorXd& x, const SolveResult* w) { return solve(p, x, options, w); },
      refine, warm);
}

}  // namespace nlp
}  // namespace mcmotion
