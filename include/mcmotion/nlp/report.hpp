#pragma once
/// \file
/// \brief Constraint report of a solution on a fine grid (default 10x the optimization samples): every
/// term's worst row — which term, which time, which contact/joint, by how much — and the rows that are
/// active (at a bound within `active_tolerance`). A motion of several phases is checked phase by phase
/// over the whole motion; each row is named by its phase ("phase k | friction").

#include <functional>
#include <sstream>

#include "mcmotion/nlp/motion_problem.hpp"

namespace mcmotion {
namespace nlp {

struct ConstraintEntry {
  std::string term, row;
  double s = 0.0;  ///< normalized time
  double value = 0.0, lower = 0.0, upper = 0.0;
  double violation = 0.0;  ///< > 0 when outside the bounds
};

struct ConstraintReport {
  std::vector<ConstraintEntry> worst;   ///< per term, its most violated (or closest to violation) row
  std::vector<ConstraintEntry> active;  ///< rows at a bound (first occurrence per term and row)
  double max_violation = 0.0;
  std::string worst_term;
  int grid_points = 0;
  std::vector<std::string> failures;  ///< times where the force distribution failed

  std::string summary() const {
    std::ostringstream os;
    os << "max violation " << max_violation << " on " << grid_points << " points";
    if (!worst_term.empty()) os << " (" << worst_term << ")";
    for (const auto& e : worst)
      os << "\n  " << e.term << ": worst " << e.row << " at s = " << e.s << ": value " << e.value << " in [" << e.lower
         << ", " << e.upper << "], violation " << e.violation;
    for (const auto& f : failures) os << "\n  failure: " << f;
    return os.str();
  }
};

/// `visit`, if given, sees every fine-grid point's values (e.g. to measure peaks in the same pass).
inline ConstraintReport check_constraints(const Phase& p, const Eigen::VectorXd& x, int factor = 10,
                                          double active_tolerance = 1e-6,
                                          const std::function<void(double, const PointValues&)>& visit = {}) {
  ConstraintReport rep;
  const int n = factor * p.n_samples();
  rep.grid_points = n + 1;
  std::vector<ConstraintEntry> worst(p.terms().size());
  std::vector<bool> seen(p.terms().size(), false);
  std::set<std::pair<int, int>> active_seen;
  for (int i = 0; i <= n; ++i) {
    const double s = double(i) / n;
    const auto pv = p.evaluate_at(x, s);
    if (visit) visit(s, pv);
    if (!pv.ok) {
      rep.failures.push_back("s = " + std::to_string(s) + ": " + pv.message);
      rep.max_violation = std::numeric_limits<double>::infinity();
      continue;
    }
    for (std::size_t t = 0; t < p.terms().size(); ++t) {
      const auto& val = pv.terms[t];
      if (val.size() == 0) continue;
      Eigen::VectorXd lo, hi;
      p.terms()[t]->check_bounds(lo, hi);
      for (int r = 0; r < val.size(); ++r) {
        const double v = std::max(lo[r] - val[r], val[r] - hi[r]);
        if (!seen[t] || v > worst[t].violation) {
          worst[t] = ConstraintEntry{p.terms()[t]->name(), p.terms()[t]->row_label(r), s, val[r], lo[r], hi[r], v};
          seen[t] = true;
        }
        if (v > -active_tolerance && active_seen.insert({static_cast<int>(t), r}).second)
          rep.active.push_back(ConstraintEntry{p.terms()[t]->name(), p.terms()[t]->row_label(r), s, val[r], lo[r],
                                               hi[r], std::max(v, 0.0)});
      }
    }
  }
  for (std::size_t t = 0; t < worst.size(); ++t) {
    if (!seen[t]) continue;
    worst[t].violation = std::max(worst[t].violation, 0.0);
    rep.worst.push_back(worst[t]);
    if (worst[t].violation > rep.max_violation) {
      rep.max_violation = worst[t].violation;
      rep.worst_term = worst[t].term + " " + worst[t].row;
    }
  }
  return rep;
}

/// \brief The report of every phase of a motion at x, merged: term names "phase k | name" with several
/// phases (one phase: that phase's report as it is). `visit` sees the normalized time of the whole motion,
/// t / Σ T_k (one phase: s).
inline ConstraintReport check_constraints(const MotionProblem& p, const Eigen::VectorXd& x, int factor = 10,
                                          double active_tolerance = 1e-6,
                                          const std::function<void(double, const PointValues&)>& visit = {}) {
  if (p.n_phases() == 1) return check_constraints(p.phase(0), x, factor, active_tolerance, visit);
  const TimeMap tm = p.time_map(x);
  ConstraintReport out;
  for (int k = 0; k < p.n_phases(); ++k) {
    const std::string prefix = "phase " + std::to_string(k) + " | ";
    std::function<void(double, const PointValues&)> phase_visit;
    if (visit) phase_visit = [&](double s, const PointValues& v) { visit(tm.time(k, s) / tm.duration(), v); };
    const ConstraintReport r = check_constraints(p.phase(k), p.phase_point(x, k), factor, active_tolerance, phase_visit);
    out.grid_points += r.grid_points;
    for (auto e : r.worst) {
      e.term = prefix + e.term;
      out.worst.push_back(e);
    }
    for (auto e : r.active) {
      e.term = prefix + e.term;
      out.active.push_back(e);
    }
    for (const auto& f : r.failures) out.failures.push_back(prefix + f);
    if (r.max_violation > out.max_violation) {
      out.max_violation = r.max_violation;
      out.worst_term = r.worst_term.empty() ? "" : prefix + r.worst_term;
    }
  }
  return out;
}

}  // namespace nlp
}  // namespace mcmotion
