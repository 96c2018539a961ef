#pragma once
/// \file
/// \brief Rows over whole pieces of the motion (docs/interval.md): a term in Evaluation::Interval has no
/// grid rows on the knot spans that have pieces; instead, on every piece, each of its rows becomes a
/// polynomial of degree kIntervalOrder in τ ∈ [−1, 1] and the rows are that polynomial's Bernstein
/// coefficients, each within the row's bounds, which bounds it over the whole piece (hull property).
/// - IntervalPolynomial::Taylor: the pipeline on Taylor<Jet> scalars expanded at the piece centre; seeds
///   go straight to the control points, β and T.
/// - IntervalPolynomial::Chebyshev: the interpolant of the sample pipeline (values and derivatives) at
///   kIntervalOrder + 1 Chebyshev nodes of the piece.
/// Also here: the truncation (how far the polynomial is from the pipeline on a piece), the halving of
/// pieces where it is too large, and the knot spans where interval rows come near their bounds.

#include <functional>
#include <limits>
#include <map>
#include <set>

#include "mcmotion/math/polynomial.hpp"
#include "mcmotion/nlp/row_layout.hpp"
#include "mcmotion/nlp/sample_pipeline.hpp"

namespace mcmotion {
namespace nlp {

/// \brief How far an interval row's polynomial is from the pipeline on its piece: the largest
/// |polynomial − double pipeline| over the interval rows at evenly spread times, in the rows' units.
struct PieceTruncation {
  int piece;
  double s0, s1, error;
  std::string where;               ///< term and row of the largest error
  std::vector<double> term_error;  ///< largest error of each term's rows (as the terms; 0 for grid terms)
};

/// The parts of a problem that evaluate its rows (owned by MotionProblem).
struct ProblemParts {
  const SamplePipeline& pipeline;
  const TermSet& terms;
  const DecisionVector& X;
  const RowLayout& layout;
};

struct IntervalSettings {
  int pieces_per_span = 1;  ///< pieces per knot span to start from
  IntervalPolynomial polynomial = IntervalPolynomial::Taylor;
  double equality_tolerance = 1e-3;  ///< |residual| bound of an equality row over pieces
};

class IntervalRows {
 public:
  using VectorT = Eigen::Matrix<TaylorJet, Eigen::Dynamic, 1>;

  /// Per-thread buffers of the piece evaluations.
  struct Workspace {
    DataTpl<TaylorJet> data_t;
    ForceDistributionDataTpl<TaylorJet> fdd_t;
    VectorT qt0, vt0, at0, qt, vt, at, betat, targets_t, yt;
    Eigen::MatrixXd Y;                     ///< Chebyshev pieces: rows x nodes
    std::vector<Eigen::MatrixXd> node_dX;  ///< their derivatives at each node
    Eigen::MatrixXd row_dX;                ///< one row's derivatives at the nodes (nodes x local variables)
    explicit Workspace(const SamplePipeline& p) : data_t(p.model_taylor()), fdd_t(p.distribution_taylor()) {}
  };

  IntervalRows(const DecisionVector& X, const IntervalSettings& s) : settings_(s) {
    if (s.pieces_per_span < 1) throw std::invalid_argument("motion problem: interval_pieces must be >= 1");
    if (!(s.equality_tolerance >= 0.0))
      throw std::invalid_argument("motion problem: interval_equality_tolerance must be >= 0");
    bernstein_ = taylor_to_bernstein_matrix(kIntervalOrder);
    cheb_monomial_ = interpolation_to_monomial_matrix(chebyshev_nodes(kIntervalOrder));
    cheb_bernstein_ = bernstein_ * cheb_monomial_;
    const std::vector<int> spans = X.knots().spans();
    set_spans(X, std::set<int>(spans.begin(), spans.end()));
  }

  const IntervalSettings& settings() const { return settings_; }
  const std::vector<IntervalPiece>& pieces() const { return pieces_; }
  const std::set<int>& spans() const { return spans_; }

  /// \brief Pieces (pieces_per_span each, or the refined ones already there) on exactly these knot spans.
  /// `parent`, if given, receives the old index of every new piece (−1 for a new one).
  void set_spans(const DecisionVector& X, const std::set<int>& spans, std::vector<int>* parent = nullptr) {
    const std::vector<int> all = X.knots().spans();
    for (int sp : spans)
      if (std::find(all.begin(), all.end(), sp) == all.end())
        throw std::invalid_argument("set_interval_spans: " + std::to_string(sp) + " is not a nonempty knot span");
    std::vector<IntervalPiece> next;
    if (parent) parent->clear();
    for (int sp : all) {
      if (!spans.count(sp)) continue;
      if (spans_.count(sp)) {
        for (std::size_t p = 0; p < pieces_.size(); ++p)
          if (pieces_[p].span == sp) {
            next.push_back(pieces_[p]);
            if (parent) parent->push_back(static_cast<int>(p));
          }
      } else {
        for (auto& pc : split_span(X.knots(), sp, settings_.pieces_per_span, X.beta_breaks(), kIntervalOrder)) {
          next.push_back(std::move(pc));
          if (parent) parent->push_back(-1);
        }
      }
    }
    pieces_ = std::move(next);
    spans_ = spans;
  }

  /// \brief Halves every piece for which `split` is true (up to `max_per_span` pieces per knot span);
  /// returns how many were split; `parent` as in set_spans.
  int halve(const KnotVector& knots, const std::function<bool(int piece)>& split, int max_per_span,
            std::vector<int>* parent = nullptr) {
    std::map<int, int> per_span;
    for (const auto& pc : pieces_) ++per_span[pc.span];
    std::vector<IntervalPiece> refined;
    if (parent) parent->clear();
    int n = 0;
    for (std::size_t p = 0; p < pieces_.size(); ++p) {
      const IntervalPiece& pc = pieces_[p];
      if (split(static_cast<int>(p)) && per_span[pc.span] < max_per_span) {
        refined.push_back(make_piece(knots, pc.span, pc.s0, pc.center(), kIntervalOrder));
        refined.push_back(make_piece(knots, pc.span, pc.center(), pc.s1, kIntervalOrder));
        ++per_span[pc.span];
        ++n;
        if (parent) parent->insert(parent->end(), 2, static_cast<int>(p));
      } else {
        refined.push_back(pc);
        if (parent) parent->push_back(static_cast<int>(p));
      }
    }
    if (n) pieces_ = std::move(refined);
    return n;
  }

  /// \brief Per-piece tables for the layout's pieces: what each local variable seeds (Taylor), β(s) on the
  /// piece (Taylor), the Chebyshev nodes as points (Chebyshev).
  void prepare(const RowLayout& L, const DecisionVector& X) {
    const int np = static_cast<int>(L.piece_vars.size()), K = X.knots().degree(), nbc = X.n_beta_control_points();
    seeds_.assign(np, {});
    beta_tables_.assign(np, {});
    nodes_.assign(np, {});
    for (int p = 0; p < np; ++p) {
      const std::vector<int>& vars = L.piece_vars[p];
      const int first = pieces_[p].first;
      std::vector<Seed> seeds(vars.size());  // control points (coordinate j, local index i), a β, or T
      for (int j = 0; j < X.parameterization().n_coordinates(); ++j)
        for (int i = 0; i <= K; ++i) {
          const int v = X.parameterization().variable(j, first + i);
          if (v >= 0) seeds[DecisionVector::local_column(vars, v)].points.push_back({j, i});
        }
      for (int c = 0; c < X.n_beta_variables(); ++c)
        seeds[DecisionVector::local_column(vars, X.beta_index(0) + c)].beta = c;
      seeds[DecisionVector::local_column(vars, X.duration_index())].duration = true;
      seeds_[p] = std::move(seeds);
      if (settings_.polynomial == IntervalPolynomial::Chebyshev) {
        const Eigen::VectorXd tau = chebyshev_nodes(kIntervalOrder);
        for (int n = 0; n < tau.size(); ++n) nodes_[p].push_back(make_point(X, pieces_[p].at(tau[n])));
      } else {
        // β(s) on the piece (one polynomial: pieces are also cut at β's knots) as its Taylor table over all of
        // a contact's β control points; a constant β is the first unit row.
        Eigen::MatrixXd& B = beta_tables_[p];
        B.setZero(kIntervalOrder + 1, nbc);
        if (nbc == 1) {
          B(0, 0) = 1.0;
        } else {
          Eigen::MatrixXd local;
          const int f =
              basis_taylor_table(*X.beta_knots(), pieces_[p].center(), pieces_[p].radius(), kIntervalOrder, 0, local);
          B.middleCols(f, local.cols()) = local;
        }
      }
    }
  }

  /// \brief Bernstein coefficients of every interval row of piece p into g (and its Jacobian block into jac).
  void evaluate(int p, const ProblemParts& pp, const Motion& m, bool derivatives, SamplePipeline::Workspace& sws,
                Workspace& ws, Eigen::VectorXd& g, Eigen::VectorXd& jac) const {
    constexpr int N1 = kIntervalOrder + 1;
    const RowLayout& L = pp.layout;
    const int nloc = static_cast<int>(L.piece_vars[p].size()), nrows = L.piece_rows;
    if (settings_.polynomial == IntervalPolynomial::Chebyshev) {
      chebyshev_node_rows(p, pp, m, derivatives, sws, ws);
      using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
      for (int r = 0; r < nrows; ++r) {
        g.segment(L.piece_row0[p] + r * N1, N1).noalias() = cheb_bernstein_ * ws.Y.row(r).transpose();
        if (!derivatives) continue;
        ws.row_dX.resize(N1, nloc);
        for (int n = 0; n < N1; ++n) ws.row_dX.row(n) = ws.node_dX[n].row(r);
        // Rows r*N1 + i of the piece, each nloc entries in the Jacobian: one row-major N1 x nloc block.
        Eigen::Map<RowMajor>(jac.data() + L.piece_nnz0[p] + r * N1 * nloc, N1, nloc).noalias() =
            cheb_bernstein_ * ws.row_dX;
      }
      return;
    }
    for (int z0 = 0; z0 < (derivatives ? nloc : 1); z0 += kJetWidth) {
      if (!taylor_rows(p, pp, m, z0, derivatives, ws))
        throw EvaluationError("piece " + std::to_string(p) + " (s in [" + std::to_string(pieces_[p].s0) + ", " +
                              std::to_string(pieces_[p].s1) + "]): " + ws.fdd_t.message);
      for (int r = 0; r < nrows; ++r) {
        const TaylorJet& y = ws.yt[r];
        for (int i = 0; i < N1; ++i) {
          const int row = r * N1 + i;
          if (z0 == 0) {
            double val = 0.0;
            for (int k = 0; k < N1; ++k) val += bernstein_(i, k) * y.c[k].a;
            g[L.piece_row0[p] + row] = val;
          }
          if (!derivatives) continue;
          const int e0 = L.piece_nnz0[p] + row * nloc;
          for (int d = 0; d < kJetWidth && z0 + d < nloc; ++d) {
            double dv = 0.0;
            for (int k = 0; k < N1; ++k) dv += bernstein_(i, k) * y.c[k].v[d];
            jac[e0 + z0 + d] = dv;
          }
        }
      }
    }
  }

  /// \brief Truncation of every piece at `points` evenly spread times (+inf where Ω fails); `values(s)` is
  /// the double pipeline at s (MotionProblem::evaluate_at).
  std::vector<PieceTruncation> truncation(const ProblemParts& pp, const Motion& m, int points,
                                          const std::function<PointValues(double)>& values) const {
    std::vector<PieceTruncation> out;
    const RowLayout& L = pp.layout;
    if (L.interval_terms.empty()) return out;
    if (points < 2) throw std::invalid_argument("interval_truncation: need at least 2 points per piece");
    SamplePipeline::Workspace sws(pp.pipeline);
    Workspace ws(pp.pipeline);
    const double inf = std::numeric_limits<double>::infinity();
    for (int p = 0; p < static_cast<int>(pieces_.size()); ++p) {
      PieceTruncation tr{
          p, pieces_[p].s0, pieces_[p].s1, 0.0, "", std::vector<double>(pp.terms.constraints.size(), 0.0)};
      Eigen::MatrixXd C;
      if (!monomials(p, pp, m, sws, ws, C, tr.where)) {
        tr.error = inf;
        for (int t : L.interval_terms) tr.term_error[t] = tr.error;
        out.push_back(tr);
        continue;
      }
      for (int k = 0; k < points; ++k) {
        const double tau = -1.0 + 2.0 * k / (points - 1);
        const PointValues pv = values(pieces_[p].at(tau));
        int r = 0;
        for (int t : L.interval_terms) {
          for (int i = 0; i < pp.terms.constraints[t]->dim(); ++i, ++r) {
            const double e = pv.ok ? std::abs(horner(C.row(r), tau) - pv.terms[t][i]) : inf;
            if (e > tr.term_error[t] || !(e == e)) tr.term_error[t] = e;
            if (e > tr.error || !(e == e)) {
              tr.error = e;
              tr.where = pp.terms.constraints[t]->name() + " " + pp.terms.constraints[t]->row_label(i);
            }
          }
        }
      }
      out.push_back(tr);
    }
    return out;
  }

 private:
  /// What a local variable of a piece moves: control points (coordinate, index in the span's window), a β, T.
  struct Seed {
    std::vector<std::pair<int, int>> points;
    int beta = -1;  ///< index among the β variables (contact-major)
    bool duration = false;
  };

  /// Taylor series of the interval rows on piece p (values; with `seeded`, the derivative parts along the
  /// local variables [z0, z0 + kJetWidth) of the piece). False with the reason in ws.fdd_t if Ω fails.
  bool taylor_rows(int p, const ProblemParts& pp, const Motion& m, int z0, bool seeded, Workspace& ws) const {
    const IntervalPiece& pc = pieces_[p];
    const double T = m.T;
    const int nbc = pp.X.n_beta_control_points(), nc = pp.pipeline.distribution().n_contacts(),
              nv = pp.pipeline.model().nv();
    if (z0 == 0) piece_series(pc, m.P, T, ws.qt0, ws.vt0, ws.at0);
    ws.qt = ws.qt0;
    ws.vt = ws.vt0;
    ws.at = ws.at0;
    const Eigen::MatrixXd& B = beta_tables_[p];
    ws.betat = Eigen::VectorXd::Zero(nc).cast<TaylorJet>();
    for (int c = 0; c < nc; ++c)
      for (int k = 0; k <= kIntervalOrder; ++k) ws.betat[c].c[k].a = B.row(k).dot(m.beta.segment(c * nbc, nbc));
    ws.targets_t = pp.pipeline.targets().cast<TaylorJet>();
    if (seeded) {
      const auto& sd = seeds_[p];
      for (int d = 0; d < kJetWidth && z0 + d < static_cast<int>(sd.size()); ++d) {
        const Seed& e = sd[z0 + d];
        for (const auto& [j, i] : e.points)
          for (int k = 0; k <= kIntervalOrder; ++k) {
            ws.qt[j].c[k].v[d] += pc.G[0](k, i);
            ws.vt[j].c[k].v[d] += pc.G[1](k, i) / T;
            ws.at[j].c[k].v[d] += pc.G[2](k, i) / (T * T);
          }
        if (e.beta >= 0)
          for (int k = 0; k <= kIntervalOrder; ++k) ws.betat[e.beta / nbc].c[k].v[d] = B(k, e.beta % nbc);
        if (e.duration)
          for (int j = 0; j < nv; ++j)
            for (int k = 0; k <= kIntervalOrder; ++k) {
              ws.vt[j].c[k].v[d] = -ws.vt0[j].c[k].a / T;
              ws.at[j].c[k].v[d] = -2.0 * ws.at0[j].c[k].a / T;
            }
      }
    }
    const auto& model = pp.pipeline.model_taylor();
    const auto& fd = pp.pipeline.distribution_taylor();
    if (!pp.pipeline.distribute(model, fd, ws.data_t, ws.qt, ws.vt, ws.at, ws.betat, ws.targets_t, ws.fdd_t))
      return false;
    const SampleView<TaylorJet> view{model, ws.data_t,   fd, ws.fdd_t, ws.qt, ws.vt,
                                     ws.at, pc.center(), -1, false,    false};
    ws.yt.resize(pp.layout.piece_rows);
    constraint_rows(pp.terms, pp.layout.interval_terms, view, ws.yt);
    return true;
  }

  /// Chebyshev pieces: the interval rows (ws.Y, rows x nodes) and their derivatives (ws.node_dX) at the
  /// piece's nodes, by the sample pipeline.
  void chebyshev_node_rows(int p, const ProblemParts& pp, const Motion& m, bool derivatives,
                           SamplePipeline::Workspace& sws, Workspace& ws) const {
    const auto& nodes = nodes_[p];
    ws.Y.resize(pp.layout.piece_rows, static_cast<Eigen::Index>(nodes.size()));
    ws.node_dX.resize(nodes.size());
    for (std::size_t n = 0; n < nodes.size(); ++n) {
      const PointRequest r{nodes[n],   -1, false, false, pp.layout.interval_terms, false, pp.layout.piece_vars[p],
                           derivatives};
      pp.pipeline.rows(r, m, pp.terms, pp.X, sws);
      ws.Y.col(static_cast<Eigen::Index>(n)) = sws.y;
      if (derivatives) ws.node_dX[n] = sws.dX;
    }
  }

  /// Monomial coefficients in τ (rows x (kIntervalOrder + 1)) of the interval rows on piece p; false with
  /// the reason when the force distribution fails there.
  bool monomials(int p, const ProblemParts& pp, const Motion& m, SamplePipeline::Workspace& sws, Workspace& ws,
                 Eigen::MatrixXd& C, std::string& error) const {
    const int nrows = pp.layout.piece_rows;
    C.resize(nrows, kIntervalOrder + 1);
    if (settings_.polynomial == IntervalPolynomial::Chebyshev) {
      try {
        chebyshev_node_rows(p, pp, m, false, sws, ws);
      } catch (const EvaluationError& e) {
        error = e.what();
        return false;
      }
      C = ws.Y * cheb_monomial_.transpose();
      return true;
    }
    if (!taylor_rows(p, pp, m, 0, false, ws)) {
      error = ws.fdd_t.message;
      return false;
    }
    for (int r = 0; r < nrows; ++r)
      for (int k = 0; k <= kIntervalOrder; ++k) C(r, k) = ws.yt[r].c[k].a;
    return true;
  }

  IntervalSettings settings_;
  std::vector<IntervalPiece> pieces_;
  std::set<int> spans_;                             ///< knot spans covered by pieces
  Eigen::MatrixXd bernstein_;                       ///< monomial -> Bernstein coefficients on [−1, 1]
  Eigen::MatrixXd cheb_monomial_, cheb_bernstein_;  ///< node values -> monomial / Bernstein coefficients
  std::vector<std::vector<Seed>> seeds_;
  std::vector<Eigen::MatrixXd> beta_tables_;  ///< Taylor pieces: β(s) over a contact's β control points
  std::vector<std::vector<Point>> nodes_;     ///< Chebyshev pieces: their nodes as points
};

/// \brief Knot spans where some interval row comes within `margin(term)` of its bounds (or beyond) at
/// `points` + 1 times per span, or where the pipeline fails; a negative margin leaves the term out.
inline std::set<int> near_active_spans(const KnotVector& knots, const TermSet& terms, const TermValue& margin,
                                       int points, const std::function<PointValues(double)>& values) {
  std::vector<double> mg(terms.constraints.size());
  for (std::size_t t = 0; t < terms.constraints.size(); ++t) mg[t] = margin(terms.constraints[t]->name());
  std::set<int> out;
  for (int sp : knots.spans()) {
    for (int k = 0; k <= points && !out.count(sp); ++k) {
      const PointValues pv = values(knots[sp] + (knots[sp + 1] - knots[sp]) * k / points);
      if (!pv.ok) {
        out.insert(sp);
        break;
      }
      for (int t = 0; t < terms.size() && !out.count(sp); ++t) {
        if (terms.modes[t] != Evaluation::Interval || pv.terms[t].size() == 0 || mg[t] < 0.0) continue;
        Eigen::VectorXd lo, hi;
        terms.constraints[t]->bounds(lo, hi);
        for (int r = 0; r < lo.size(); ++r)
          if (pv.terms[t][r] < lo[r] + mg[t] || pv.terms[t][r] > hi[r] - mg[t]) {
            out.insert(sp);
            break;
          }
      }
    }
  }
  return out;
}

}  // namespace nlp
}  // namespace mcmotion
