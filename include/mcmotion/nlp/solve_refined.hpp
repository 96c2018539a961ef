#pragma once
/// \file
/// \brief Interval mode with a truncation check (docs/interval.md): solve; then put pieces on the knot
/// spans where the interval rows became nearly active (focus) and halve the pieces whose truncation
/// exceeds the tolerance, and re-solve warm from the last solution, until nothing changes or the rounds
/// run out.

#include <map>
#include <set>
#include <string>

#include "mcmotion/nlp/ipopt_solver.hpp"
#include "mcmotion/nlp/multipliers.hpp"
#include "mcmotion/nlp/refine_options.hpp"

namespace mcmotion {
namespace nlp {

/// \brief Solves, refines and re-solves (file comment). Each re-solve is warm-started with the previous
/// multipliers (carry_through_refinement; without them Ipopt's limited-memory steps wander far from the
/// previous optimum). The result carries the final truncation and what the pieces leave uncovered; a
/// grid-only problem is solved once. A per-term override naming no term of the problem throws
/// std::invalid_argument (RefineOptions::check_term_names) before any solve.
inline SolveResult solve_refined(MotionProblem& problem, const Eigen::VectorXd& x0, const SolverOptions& options,
                                 const RefineOptions& refine = {}, const SolveResult* warm = nullptr) {
  {
    std::vector<std::string> names;
    for (const auto& t : problem.terms()) names.push_back(t->name());
    refine.check_term_names(names);
  }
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
    const std::vector<RowInfo> old_rows = problem.row_info();
    const bool have = r.lambda.size() == problem.n_constraints();
    // New spans first (their pieces start unrefined), then halving by truncation; `parent` composes both.
    std::vector<int> parent;
    bool changed = false;
    if (refine.focus_margin >= 0.0) {
      std::set<int> spans = problem.interval_spans();
      for (int sp : problem.near_active_spans(r.x, refine.focus())) spans.insert(sp);
      if (spans != problem.interval_spans()) {
        problem.set_interval_spans(spans, &parent);
        changed = true;
      }
    }
    if (!changed) changed = problem.refine_intervals(r.x, refine.truncation(), 16, &parent) > 0;
    if (!changed) break;
    const SolveResult start =
        carry_through_refinement(r, old_rows, problem.row_info(), parent, problem.n_linear_rows());
    const int rounds = r.refinements + 1, iterations = r.iterations;
    const double seconds = r.seconds;
    SolveProfile profile = r.profile;
    r = solve(problem, r.x, options, have ? &start : nullptr);
    profile.add(r.profile);
    r.profile = profile;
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
    if (missing)
      r.interval_gaps += (above ? "; " : "") + std::to_string(missing) + " nearly active knot span(s) without pieces";
  }
  return r;
}

}  // namespace nlp
}  // namespace mcmotion
