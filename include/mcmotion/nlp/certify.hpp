#pragma once
/// \file
/// \brief Whole-motion certificate of a solution (docs/interval.md), without re-solving: every constraint that holds
/// over the motion is bounded at every instant, not only at grid points. Each knot span is cut into pieces;
/// on a piece each row is interpolated at the Chebyshev nodes (double pipeline), the interpolant's Bernstein
/// coefficients are subdivided (de Casteljau, branch and bound) until its maximum and minimum are known to
/// `gap`, and the interpolation error, measured at the piece ends and between the nodes, is added. The
/// result bounds each row's excess over its limits (its |residual| for an equality) over the whole motion;
/// where a grid solution fails it, the interval mode (solve_refined) repairs it. The error term is
/// measured, not proven.

#include <algorithm>
#include <limits>
#include <sstream>

#include "mcmotion/math/polynomial.hpp"
#include "mcmotion/nlp/motion_problem.hpp"

namespace mcmotion {
namespace nlp {

struct CertifyOptions {
  int pieces_per_span = 4;           ///< interpolation pieces per knot span
  int max_depth = 24;                ///< Bernstein halvings of a piece (the hull gap falls 4x per halving)
  double gap = 1e-9;                 ///< the row maximum and minimum are bounded to within this (rows' units)
  bool optimization_bounds = false;  ///< against the optimization bounds (with margins), not the true limits
};

/// One term's worst row over the whole motion.
struct CertifiedTerm {
  std::string term, row;
  double s0 = 0.0, s1 = 0.0;        ///< piece where the bound is reached
  double lower = 0.0, upper = 0.0;  ///< limits (check_bounds)
  double low = 0.0, high = 0.0;     ///< certified enclosure of the row on that piece (error included)
  double excess = 0.0;              ///< max(lower − low, high − upper, 0): no instant of the motion violates more
  double margin = 0.0;  ///< min(low − lower, upper − high) for an inequality (< 0: −excess); 0 for an equality
  double error = 0.0;   ///< interpolation error of the term on its worst piece (included above)
};

struct Certificate {
  std::vector<CertifiedTerm> terms;  ///< one per term checked over the motion, in the problem's order
  double max_excess = 0.0;
  std::string worst;       ///< term and row of max_excess
  double max_error = 0.0;  ///< largest interpolation error of any row
  int pieces = 0;
  std::vector<std::string> failures;  ///< times where the force distribution failed (no certificate)

  bool holds(double tolerance) const { return failures.empty() && max_excess <= tolerance; }
  /// Certified excess of the term called `name` (−1 if it is not checked).
  double excess(const std::string& name) const {
    for (const auto& t : terms)
      if (t.term == name) return t.excess;
    return -1.0;
  }
  std::string summary() const {
    std::ostringstream os;
    os << "whole motion (" << pieces << " pieces): max excess " << max_excess;
    if (!worst.empty()) os << " (" << worst << ")";
    os << ", interpolation error <= " << max_error;
    for (const auto& t : terms)
      os << "\n  " << t.term << ": " << t.row << " in [" << t.low << ", " << t.high << "] on s in [" << t.s0 << ", "
         << t.s1 << "], limits [" << t.lower << ", " << t.upper << "], excess " << t.excess;
    for (const auto& f : failures) os << "\n  failure: " << f;
    return os.str();
  }
};

/// \brief Bounds every row of every term that holds over the motion (the terms the fine-grid report checks
/// between samples, end conditions excluded) at every instant of the motion at x.
inline Certificate certify_constraints(const Phase& p, const Eigen::VectorXd& x, const CertifyOptions& o = {}) {
  if (o.pieces_per_span < 1 || o.max_depth < 0 || !(o.gap > 0.0))
    throw std::invalid_argument("certify_constraints: need pieces_per_span >= 1, max_depth >= 0, gap > 0");
  constexpr int K = kIntervalOrder;
  const Eigen::VectorXd nodes = chebyshev_nodes(K);
  // Where the interpolation error is measured: the piece ends (where it peaks for Chebyshev nodes) and
  // midway between consecutive nodes; none is a node.
  std::vector<double> checks{-1.0, 1.0};
  for (int n = 0; n < K; ++n) checks.push_back(0.5 * (nodes[n] + nodes[n + 1]));
  const Eigen::MatrixXd to_monomial = interpolation_to_monomial_matrix(nodes);
  const Eigen::MatrixXd to_bernstein = taylor_to_bernstein_matrix(K) * to_monomial;
  Certificate out;
  const std::size_t nt = p.terms().size();
  std::vector<bool> seen(nt, false);
  std::vector<CertifiedTerm> worst(nt);
  std::vector<double> key(nt, 0.0);  // signed excess of the worst row so far
  std::vector<Eigen::VectorXd> lo(nt), hi(nt);
  for (std::size_t t = 0; t < nt; ++t) {
    if (o.optimization_bounds) p.terms()[t]->bounds(lo[t], hi[t]);
    else p.terms()[t]->check_bounds(lo[t], hi[t]);
  }
  // At an end where a contact is unloaded (a release, an unloaded touch-down) its friction rows are
  // constants there (ConstraintTerm::unload): a condition of that instant, not a row that holds over the
  // motion. The check points on such an end move off it by 1e-9 so that they measure the rows that do hold
  // (their limit at the end); a phase without unloaded ends is evaluated exactly as before.
  const bool off_ends = !p.unloaded().empty();
  const auto at = [off_ends](double s) { return off_ends ? std::clamp(s, 1e-9, 1.0 - 1e-9) : s; };
  for (int span : p.knots().spans()) {
    const double a = p.knots()[span], w = (p.knots()[span + 1] - a) / o.pieces_per_span;
    for (int k = 0; k < o.pieces_per_span; ++k, ++out.pieces) {
      const double s0 = a + k * w, s1 = s0 + w, c = 0.5 * (s0 + s1), r = 0.5 * w;
      // The pipeline at s = c + r τ for each τ; false (and the failure recorded) where it fails.
      const auto evaluate = [&](const auto& taus, std::vector<PointValues>& values) {
        for (const double tau : taus) {
          values.push_back(p.evaluate_at(x, at(c + r * tau)));
          if (!values.back().ok) {
            out.failures.push_back("s = " + std::to_string(c + r * tau) + ": " + values.back().message);
            return false;
          }
        }
        return true;
      };
      std::vector<PointValues> at_nodes, between;
      if (!evaluate(nodes, at_nodes) || !evaluate(checks, between)) continue;
      for (std::size_t t = 0; t < nt; ++t) {
        // Only terms imposed at every point of the piece (not an end condition, not a term tied to some times).
        const auto present = [t](const PointValues& v) { return v.terms[t].size() != 0; };
        if (!std::all_of(at_nodes.begin(), at_nodes.end(), present) ||
            !std::all_of(between.begin(), between.end(), present))
          continue;
        for (int row = 0; row < p.terms()[t]->dim(); ++row) {
          Eigen::VectorXd y(K + 1);
          for (int n = 0; n <= K; ++n) y[n] = at_nodes[n].terms[t][row];
          const Eigen::VectorXd mono = to_monomial * y, bern = to_bernstein * y;
          double error = 0.0;
          for (std::size_t m = 0; m < checks.size(); ++m)
            error = std::max(error, std::abs(horner(mono, checks[m]) - between[m].terms[t][row]));
          const double high = bernstein_maximum(bern, o.max_depth, o.gap) + error;
          const double low = -bernstein_maximum(-bern, o.max_depth, o.gap) - error;
          // Signed: > 0 violates; an equality row's is its |residual| bound, an inequality's the closest approach.
          const double signed_excess = std::max(high - hi[t][row], lo[t][row] - low);
          out.max_error = std::max(out.max_error, error);
          if (!seen[t] || signed_excess > key[t] || !(signed_excess == signed_excess)) {
            worst[t] = CertifiedTerm{p.terms()[t]->name(),
                                     p.terms()[t]->row_label(row),
                                     s0,
                                     s1,
                                     lo[t][row],
                                     hi[t][row],
                                     low,
                                     high,
                                     std::max(signed_excess, 0.0),
                                     lo[t][row] == hi[t][row] ? 0.0 : -signed_excess,
                                     error};
            key[t] = signed_excess;
            seen[t] = true;
          }
        }
      }
    }
  }
  for (std::size_t t = 0; t < nt; ++t) {
    if (!seen[t]) continue;
    out.terms.push_back(worst[t]);
    if (worst[t].excess > out.max_excess || !(worst[t].excess == worst[t].excess)) {
      out.max_excess = worst[t].excess;
      out.worst = worst[t].term + " " + worst[t].row;
    }
  }
  if (!out.failures.empty()) out.max_excess = std::numeric_limits<double>::infinity();
  return out;
}

/// \brief The certificate of every phase of a motion at x, merged: term names "phase k | name" with several
/// phases (one phase: that phase's certificate as it is).
inline Certificate certify_constraints(const MotionProblem& p, const Eigen::VectorXd& x, const CertifyOptions& o = {}) {
  if (p.n_phases() == 1) return certify_constraints(p.phase(0), x, o);
  Certificate out;
  for (int k = 0; k < p.n_phases(); ++k) {
    const std::string prefix = "phase " + std::to_string(k) + " | ";
    const Certificate c = certify_constraints(p.phase(k), p.phase_point(x, k), o);
    out.pieces += c.pieces;
    out.max_error = std::max(out.max_error, c.max_error);
    for (auto t : c.terms) {
      t.term = prefix + t.term;
      out.terms.push_back(t);
    }
    for (const auto& f : c.failures) out.failures.push_back(prefix + f);
    if (c.max_excess > out.max_excess || !(c.max_excess == c.max_excess)) {
      out.max_excess = c.max_excess;
      out.worst = prefix + c.worst;
    }
  }
  if (!out.failures.empty()) out.max_excess = std::numeric_limits<double>::infinity();
  return out;
}

}  // namespace nlp
}  // namespace mcmotion
