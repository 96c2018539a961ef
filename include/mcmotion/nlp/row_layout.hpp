#pragma once
/// \file
/// \brief The constraint rows of a motion problem: which term has rows where, their bounds, the fixed
/// sparsity of the Jacobian and a name (key) for every row.
///
/// Row order: sample 0's rows, term by term in the order the terms were added (only the terms active
/// there), then sample 1's, … ; then every piece's rows (interval terms only: each row of each interval
/// term as its kIntervalOrder + 1 Bernstein coefficients); then the linear velocity rows of the spline.
/// Jacobian entries are stored row by row; a sample or piece row has one entry per local variable of
/// its knot span (DecisionVector::local_variables: the free control points of the K+1 active basis
/// functions, every β, T), in increasing column order; a linear row one per variable it touches.
///
/// Worked example. Coordinates nv = 2 with no fixed control points, degree 3, 5 control points (two knot
/// spans), one Gauss node per span: samples s = 0, 0.25, 0.75, 1. X = [p_{0,0..4}, p_{1,0..4}, T]
/// (β not optimized), columns 0–4, 5–9 and 10. Terms: A (2 rows, every sample), B (1 row, the
/// interior samples only). Rows:
///   sample 0 (span 0, control points 0–3): A0 A1          rows 0–1
///   sample 1 (span 0):                     A0 A1 B0       rows 2–4
///   sample 2 (span 1, control points 1–4): A0 A1 B0       rows 5–7
///   sample 3 (span 1):                     A0 A1          rows 8–9
/// Row 0's entries: columns 0 1 2 3 5 6 7 8 10 (9 entries); row 5's: 1 2 3 4 6 7 8 9 10. Entries 0–8
/// are row 0, 9–17 row 1, 18–26 row 2, and so on: sample k's block starts at sample_nnz0[k]. The keys
/// name a row by term (index and name), sample, piece, coefficient and the term's row label, e.g.
/// "1 B | 2 -1 -1 | 0": equal for the same row of two problems built alike, so multipliers carry over.

#include <map>
#include <set>
#include <string>
#include <vector>

#include "mcmotion/nlp/interval_pieces.hpp"
#include "mcmotion/nlp/sample_grid.hpp"
#include "mcmotion/nlp/term_set.hpp"
#include "mcmotion/trajectory/bounds.hpp"

namespace mcmotion {
namespace nlp {

/// \brief A row: term, sample index (−1 on a piece), term row; on a piece, its index and the Bernstein coefficient.
struct RowInfo {
  int term, sample, row, piece = -1, coefficient = -1;
};

struct RowLayout {
  int n_rows = 0;
  int n_point_rows = 0;  ///< sample and piece rows (the linear rows follow)
  Eigen::VectorXd lower, upper;
  std::vector<RowInfo> rows;  ///< one per sample or piece row
  // Samples
  std::vector<std::vector<int>> sample_terms;  ///< per sample: the terms with grid rows there
  std::vector<int> sample_rows, sample_row0, sample_nnz0;
  std::vector<std::vector<int>> sample_vars;  ///< local variables of each sample
  // Pieces
  std::vector<int> interval_terms;  ///< terms imposed over pieces
  int piece_rows = 0;               ///< interval rows per piece before the Bernstein expansion
  std::vector<int> piece_row0, piece_nnz0;
  std::vector<std::vector<int>> piece_vars;
  // Linear rows A [p; T] <= 0 as entries of X's columns
  int linear_nnz0 = 0;
  std::vector<double> linear_entries;
  // Jacobian structure
  std::vector<int> jac_rows, jac_cols;

  int n_linear_rows() const { return n_rows - n_point_rows; }

  /// \brief Lays out the rows of `terms` on `grid`, the pieces (on the knot spans in `piece_spans`) and the
  /// linear rows `linear`. An interval term keeps grid rows at the samples of spans without pieces; an
  /// equality row over pieces is widened to ±equality_tolerance.
  static RowLayout build(const TermSet& terms, const SampleGrid& grid, const std::vector<IntervalPiece>& pieces,
                         const std::set<int>& piece_spans, const DecisionVector& X, const SplineLinearBounds& linear,
                         double equality_tolerance) {
    RowLayout L;
    const int ns = grid.size();
    std::vector<double> lo, hi;
    L.sample_rows.assign(ns, 0);
    L.sample_terms.assign(ns, {});
    L.sample_row0.assign(ns, 0);
    for (int k = 0; k < ns; ++k) {
      L.sample_row0[k] = static_cast<int>(lo.size());
      for (int t = 0; t < terms.size(); ++t) {
        const bool grid_rows = terms.constraints[t]->active(grid.info(k)) &&
                               (terms.modes[t] == Evaluation::Grid || !piece_spans.count(grid.span[k]));
        if (!grid_rows) continue;
        L.sample_terms[k].push_back(t);
        Eigen::VectorXd l, h;
        terms.constraints[t]->bounds(l, h);
        for (int r = 0; r < terms.constraints[t]->dim(); ++r) {
          lo.push_back(l[r]);
          hi.push_back(h[r]);
          L.rows.push_back({t, k, r});
        }
      }
      L.sample_rows[k] = static_cast<int>(lo.size()) - L.sample_row0[k];
    }
    // Piece rows: every interval term's rows, each as its kIntervalOrder + 1 Bernstein coefficients.
    for (int t = 0; t < terms.size(); ++t) {
      if (terms.modes[t] != Evaluation::Interval) continue;
      bool everywhere = true;  // active at every interior sample, or meant to hold everywhere
      for (int k = 1; k + 1 < ns; ++k) everywhere = everywhere && terms.constraints[t]->active(grid.info(k));
      everywhere = everywhere || terms.constraints[t]->holds_everywhere();
      if (!everywhere)
        throw std::invalid_argument(
            "motion problem: term '" + terms.constraints[t]->name() +
            "' is imposed at some samples only (e.g. an end posture); it has no interval evaluation");
      L.interval_terms.push_back(t);
    }
    for (int t : L.interval_terms) L.piece_rows += terms.constraints[t]->dim();
    const int np = L.interval_terms.empty() ? 0 : static_cast<int>(pieces.size());
    L.piece_row0.assign(np, 0);
    for (int p = 0; p < np; ++p) {
      L.piece_row0[p] = static_cast<int>(lo.size());
      for (int t : L.interval_terms) {
        Eigen::VectorXd l, h;
        terms.constraints[t]->bounds(l, h);
        for (int r = 0; r < terms.constraints[t]->dim(); ++r) {
          const double widen = l[r] == h[r] ? equality_tolerance : 0.0;
          for (int i = 0; i <= kIntervalOrder; ++i) {
            lo.push_back(l[r] - widen);
            hi.push_back(h[r] + widen);
            L.rows.push_back({t, -1, r, p, i});
          }
        }
      }
    }
    L.n_point_rows = static_cast<int>(lo.size());
    for (int r = 0; r < linear.A.rows(); ++r) {  // A [p; T] <= 0 with p = fixed + free
      lo.push_back(-std::numeric_limits<double>::infinity());
      hi.push_back(0.0);
    }
    L.n_rows = static_cast<int>(lo.size());
    L.lower = Eigen::Map<Eigen::VectorXd>(lo.data(), L.n_rows);
    L.upper = Eigen::Map<Eigen::VectorXd>(hi.data(), L.n_rows);
    // Sample blocks.
    L.sample_vars.assign(ns, {});
    L.sample_nnz0.assign(ns, 0);
    for (int k = 0; k < ns; ++k) {
      L.sample_vars[k] = X.local_variables(grid.points[k].basis.first);
      L.sample_nnz0[k] = static_cast<int>(L.jac_rows.size());
      L.add_block(L.sample_row0[k], L.sample_rows[k], L.sample_vars[k]);
    }
    // Piece blocks: the local variables of their knot span.
    L.piece_vars.assign(np, {});
    L.piece_nnz0.assign(np, 0);
    for (int p = 0; p < np; ++p) {
      L.piece_vars[p] = X.local_variables(pieces[p].first);
      L.piece_nnz0[p] = static_cast<int>(L.jac_rows.size());
      L.add_block(L.piece_row0[p], L.piece_rows * (kIntervalOrder + 1), L.piece_vars[p]);
    }
    // Linear rows: the free variables they touch (and T).
    const ControlPointParameterization& param = X.parameterization();
    L.linear_nnz0 = static_cast<int>(L.jac_rows.size());
    for (int r = 0; r < linear.A.rows(); ++r) {
      std::map<int, double> coef;
      for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(linear.A, r); it; ++it) {
        const int col = static_cast<int>(it.col());
        if (col == param.n_coordinates() * param.n_ctrl()) {
          coef[X.duration_index()] += it.value();
          continue;
        }
        const int v = param.variable(col / param.n_ctrl(), col % param.n_ctrl());
        if (v >= 0) coef[v] += it.value();
      }
      for (const auto& [v, c] : coef) {
        L.jac_rows.push_back(L.n_point_rows + r);
        L.jac_cols.push_back(v);
        L.linear_entries.push_back(c);
      }
    }
    return L;
  }

  /// \brief One key per row (term index and name, sample, piece and coefficient, the term's row label;
  /// linear rows by index), equal for the same row of two problems built alike even when other rows
  /// differ (e.g. a joint made passive drops its torque-limit rows): carries multipliers over.
  std::vector<std::string> keys(const TermSet& terms) const {
    std::vector<std::string> out;
    out.reserve(static_cast<std::size_t>(n_rows));
    for (const auto& ri : rows)
      out.push_back(std::to_string(ri.term) + " " + terms.constraints[ri.term]->name() + " | " +
                    std::to_string(ri.sample) + " " + std::to_string(ri.piece) + " " + std::to_string(ri.coefficient) +
                    " | " + terms.constraints[ri.term]->row_label(ri.row));
    for (int i = 0; i < n_linear_rows(); ++i) out.push_back("linear | " + std::to_string(i));
    return out;
  }

 private:
  void add_block(int row0, int nrows, const std::vector<int>& vars) {
    for (int r = 0; r < nrows; ++r)
      for (int v : vars) {
        jac_rows.push_back(row0 + r);
        jac_cols.push_back(v);
      }
  }
};

}  // namespace nlp
}  // namespace mcmotion
