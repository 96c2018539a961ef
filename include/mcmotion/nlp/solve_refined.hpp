#pragma once
/// \file
/// \brief Interval mode with a truncation check (docs/interval.md), phase by phase: solve; then put pieces on
/// the knot spans where the interval rows became nearly active (focus) and halve the pieces whose
/// truncation exceeds the tolerance, and re-solve warm from the last solution, until nothing changes or the
/// rounds run out. The solve is a callable (no solver here): ipopt_solver.hpp binds Ipopt's.

#include <functional>
#include <map>
#include <set>
#include <string>
#include <type_traits>

#include "mcmotion/nlp/motion_problem.hpp"
#include "mcmotion/nlp/multipliers.hpp"
#include "mcmotion/nlp/refine_options.hpp"

namespace mcmotion {
namespace nlp {

/// A solve: the problem, the start x and an optional warm start (multipliers of the same rows).
using SolveFunction = std::function<SolveResult(Problem&, const Eigen::VectorXd&, const SolveResult*)>;

/// \brief Solves, refines and re-solves (file comment). Each re-solve is warm-started with the previous
/// multipliers (carry_through_refinement, phase by phase; the junction rows keep theirs; without them
/// Ipopt's limited-memory steps wander far from the previous optimum). The result carries the final
/// truncation and what the pieces leave uncovered; a grid-only problem is solved once. A per-term override
/// naming no term of the problem throws std::invalid_argument (RefineOptions::check_term_names) before
/// any solve.
/// \param solve any callable SolveResult(Problem&, const Eigen::VectorXd& x0, const SolveResult* warm)
template <typename Solve, typename = std::enable_if_t<std::is_invocable_r_v<SolveResult, const Solve&, Problem&,
                                                                            const Eigen::VectorXd&, const SolveResult*>>>
SolveResult solve_refined(MotionProblem& problem, const Eigen::VectorXd& x0, const Solve& solve,
                          const RefineOptions& refine = {}, const SolveResult* warm = nullptr) {
  const int K = problem.n_phases();
  {
    std::vector<std::string> names;
    for (int k = 0; k < K; ++k)
      for (const auto& t : problem.phase(k).terms()) names.push_back(t->name());
    refine.check_term_names(names);
  }
  const auto phase_x = [&](const Eigen::VectorXd& x, int k) { return problem.phase_point(x, k); };
  SolveResult carried;
  if (problem.has_interval_terms() && refine.focus_margin >= 0.0) {
    // The warm start's multipliers belong to the rows before the focus: carry them by row key.
    const bool carry = warm && warm->lambda.size() == problem.n_constraints();
    const std::vector<std::string> before = carry ? problem.row_keys() : std::vector<std::string>();
    for (int k = 0; k < K; ++k)
      if (problem.phase(k).has_interval_terms())
        problem.phase(k).set_interval_spans(problem.phase(k).near_active_spans(phase_x(x0, k), refine.focus()));
    if (carry) {
      carried = carry_multipliers(*warm, before, problem.row_keys());
      warm = &carried;
    }
  }
  SolveResult r = solve(problem, x0, warm && warm->lambda.size() == problem.n_constraints() ? warm : nullptr);
  if (!problem.has_interval_terms()) return r;
  while (r.refinements < refine.max_rounds) {
    const bool have = r.lambda.size() == problem.n_constraints();
    std::vector<std::vector<RowInfo>> old_rows(K);
    std::vector<std::pair<int, int>> old_range(K);
    for (int k = 0; k < K; ++k) {
      old_rows[k] = problem.phase(k).row_info();
      old_range[k] = problem.phase_rows(k);
    }
    const int old_total = problem.n_constraints();
    // Per phase: new spans first (their pieces start unrefined), then halving by truncation; `parent`
    // composes both.
    std::vector<std::vector<int>> parent(K);
    std::vector<bool> changed_k(K, false);
    bool changed = false;
    for (int k = 0; k < K; ++k) {
      Phase& p = problem.phase(k);
      if (!p.has_interval_terms()) continue;
      const Eigen::VectorXd xk = phase_x(r.x, k);
      bool here = false;
      if (refine.focus_margin >= 0.0) {
        std::set<int> spans = p.interval_spans();
        for (int sp : p.near_active_spans(xk, refine.focus())) spans.insert(sp);
        if (spans != p.interval_spans()) {
          p.set_interval_spans(spans, &parent[k]);
          here = true;
        }
      }
      if (!here) here = p.refine_intervals(xk, refine.truncation(), 16, &parent[k]) > 0;
      changed_k[k] = here;
      changed = changed || here;
    }
    if (!changed) break;
    SolveResult start = r;
    if (have) {
      start.lambda.setZero(problem.n_constraints());
      for (int k = 0; k < K; ++k) {
        SolveResult slice = r;
        slice.lambda = r.lambda.segment(old_range[k].first, old_range[k].second);
        // A phase whose pieces did not change keeps its multipliers as they are.
        const SolveResult carried_k = !changed_k[k] ? slice
                                                    : carry_through_refinement(slice, old_rows[k],
                                                                               problem.phase(k).row_info(), parent[k],
                                                                               problem.phase(k).n_linear_rows());
        start.lambda.segment(problem.phase_rows(k).first, problem.phase_rows(k).second) = carried_k.lambda;
      }
      const int tail = old_total - (old_range[K - 1].first + old_range[K - 1].second);  // junction rows
      start.lambda.tail(tail) = r.lambda.tail(tail);
    }
    const int rounds = r.refinements + 1, iterations = r.iterations;
    const double seconds = r.seconds;
    SolveProfile profile = r.profile;
    r = solve(problem, r.x, have ? &start : nullptr);
    profile.add(r.profile);
    r.profile = profile;
    r.refinements = rounds;
    r.seconds += seconds;
    r.iterations += iterations;
  }
  int above = 0, missing = 0;
  for (int k = 0; k < K; ++k) {
    Phase& p = problem.phase(k);
    if (!p.has_interval_terms()) continue;
    const std::string name_prefix = K > 1 ? "phase " + std::to_string(k) + " | " : "";
    const Eigen::VectorXd xk = phase_x(r.x, k);
    for (const auto& t : p.interval_truncation(xk)) {
      r.max_truncation = std::max(r.max_truncation, t.error);
      for (std::size_t i = 0; i < t.term_error.size(); ++i)
        if (p.evaluation(static_cast<int>(i)) == Evaluation::Interval) {
          double& m = r.term_truncation[name_prefix + p.terms()[i]->name()];
          m = std::max(m, t.term_error[i]);
        }
      above += !p.within(t, refine.truncation());
    }
    if (refine.focus_margin >= 0.0)
      for (int sp : p.near_active_spans(xk, refine.focus())) missing += !p.interval_spans().count(sp);
  }
  if (above) r.interval_gaps = std::to_string(above) + " piece(s) with truncation above its tolerance";
  if (missing)
    r.interval_gaps += (above ? "; " : "") + std::to_string(missing) + " nearly active knot span(s) without pieces";
  return r;
}

}  // namespace nlp
}  // namespace mcmotion
