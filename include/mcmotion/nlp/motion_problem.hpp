#pragma once
/// \file
/// \brief The motion problem of paper eqs. 1–2 and 14 as a sparse NLP (no Ipopt dependency here).
///
/// Decision vector X = [free control points (ControlPointParameterization), β (one per contact, if
/// optimized), T]. Samples sit at fixed normalized times s_k (Gauss–Legendre nodes of every knot span, plus
/// s = 0 and s = 1), so q(s_k) does not depend on T and q̇ = q'(s)/T, q̈ = q''(s)/T².
/// Cost (eq. 14): Σ_terms weight · T Σ_k w_k L(s_k) (Gauss–Legendre per span; by default L = Σ_j Γ_j² with
/// weight a) + b T⁻⁵ Σ pᵀ G p (exact) + c T.
/// Constraints: the sample terms at every sample where they are active, and the exact linear velocity
/// bounds of the spline (convex hull, for all t). Joint position limits are bounds on the control points.
///
/// Derivatives: per sample, y(q, q̇, q̈, β) is differentiated with Jets in chunks of kJetWidth directions
/// over (q, q̇, q̈, β) — the dynamics D(q, q̇, q̈) by their analytic derivatives, seeded into the Jet
/// passes of the kinematics, the force distribution and the terms — then chained to X through the (K+1)
/// active basis functions and T:
///   ∂y/∂p_{j,i} = ∂y/∂q_j b_i + ∂y/∂q̇_j b_i'/T + ∂y/∂q̈_j b_i''/T²,  ∂y/∂T = −(∂y/∂q̇ · q̇ + 2 ∂y/∂q̈ · q̈)/T.
/// The Jacobian structure follows from the B-spline supports. Samples are evaluated in parallel with one
/// workspace per thread; each sample writes its own block, so results do not depend on the thread count.
///
/// Whole-interval mode (issue 8, interval_pieces.hpp): a term in Evaluation::Interval has no grid rows;
/// instead, on every piece of every knot span, the pipeline runs on TaylorJet scalars and the term's rows
/// are the Bernstein coefficients of its Taylor polynomial (kIntervalOrder + 1 per row), each within the
/// row's bounds, which bounds the polynomial over the whole piece. Seeds go straight to the control points,
/// β and T. With IntervalPolynomial::Chebyshev the polynomial is instead the interpolant of the sample
/// pipeline (values and derivatives, point_rows) at kIntervalOrder + 1 Chebyshev nodes of the piece.
/// interval_truncation() measures how far the polynomial is from the pipeline on the piece;
/// refine_intervals() halves the pieces where that is too large.

#include <chrono>
#include <functional>
#include <map>
#include <set>
#include <thread>

#include "mcmotion/algorithm/kinematics_derivatives.hpp"
#include "mcmotion/algorithm/rnea_derivatives.hpp"
#include "mcmotion/math/gauss_legendre.hpp"
#include "mcmotion/nlp/interval_pieces.hpp"
#include "mcmotion/nlp/terms.hpp"
#include "mcmotion/trajectory/trajectory.hpp"

namespace mcmotion {
namespace nlp {

struct MotionProblemSettings {
  int degree = 5;
  int n_ctrl = 10;
  int nodes_per_span = 3;           ///< Gauss–Legendre samples per knot span
  double a = 1e-2, b = 1e-5, c = 4.0;  ///< eq. 14 weights
  double duration_min = 0.2, duration_max = 20.0;
  bool optimize_beta = true;
  double beta_min = 0.05, beta_max = 20.0;
  /// 1: one constant β per contact (the paper); n > 1: β_c(s) a clamped uniform B-spline of degree
  /// min(3, n − 1) with n control points per contact, each within [beta_min, beta_max] (so β(s) is too)
  int beta_control_points = 1;
  double unilateral_epsilon = 1.0;  ///< N, minimum normal force
  double friction_scale = 0.0;      ///< N, scale of the friction rows (0: the model's weight)
  double torque_limit_margin = 0.0; ///< samples keep |Γ| ≤ (1 − margin) · limit (between samples: see the report)
  bool velocity_limits = true;      ///< exact spline velocity bounds from the model's velocity limits
  int threads = 1;
  bool placement_every_node = false;  ///< contact placement at every Gauss node (else the middle one of each span)
  bool placement_at_ends = false;     ///< also at s = 0 and s = 1 (leave off when the end postures are fixed)
  /// > 0: at the other Gauss nodes the placement residuals stay within ±this (m, rad): ContactPlacementBand
  double placement_band = 0.0;
  Evaluation evaluation = Evaluation::Grid;   ///< how the built-in friction and torque-limit terms are imposed
  int interval_pieces = 1;                    ///< pieces per knot span in interval mode
  /// how a piece's rows become polynomials (interval_pieces.hpp): Taylor series or Chebyshev interpolation
  IntervalPolynomial interval_polynomial = IntervalPolynomial::Taylor;
  double interval_equality_tolerance = 1e-3;  ///< |residual| bound of an equality row in interval mode
};

class MotionProblem {
 public:
  using VectorX = Eigen::VectorXd;
  using VectorJ = Eigen::Matrix<Jet, Eigen::Dynamic, 1>;
  using VectorT = Eigen::Matrix<TaylorJet, Eigen::Dynamic, 1>;

  /// \param constant_torque coordinates held at `targets` by the force distribution (eq. 7)
  /// \param boundary per-coordinate end conditions (fixed / tied control points); empty for none
  MotionProblem(const Model& model, std::vector<Contact> contacts, std::vector<std::string> constant_torque,
                Eigen::VectorXd targets, MotionProblemSettings settings, std::vector<CoordinateConditions> boundary = {})
      : model_(model), model_j_(model.cast<Jet>()), contacts_(std::move(contacts)), constant_(std::move(constant_torque)),
        targets_(std::move(targets)), settings_(settings),
        knots_(KnotVector::clamped_uniform(settings.degree, settings.n_ctrl)),
        param_(model.nv(), knots_, boundary),
        fd_(model, contacts_, constant_),
        fd_j_(model_j_, cast_contacts<Jet>(contacts_), constant_),
        model_t_(model.cast<TaylorJet>()),
        fd_t_(model_t_, cast_contacts<TaylorJet>(contacts_), constant_) {
    if (targets_.size() != fd_.n_constant_torque())
      throw std::invalid_argument("motion problem: " + std::to_string(targets_.size()) + " target torques for " +
                                  std::to_string(fd_.n_constant_torque()) + " constant-torque joints");
    if (settings.threads < 1) throw std::invalid_argument("motion problem: threads must be >= 1");
    if (settings.interval_pieces < 1) throw std::invalid_argument("motion problem: interval_pieces must be >= 1");
    if (!(settings.interval_equality_tolerance >= 0.0)) throw std::invalid_argument("motion problem: interval_equality_tolerance must be >= 0");
    if (!(settings.placement_band >= 0.0) || !std::isfinite(settings.placement_band)) throw std::invalid_argument("motion problem: placement_band must be >= 0 and finite");
    if (!(settings.duration_min > 0.0) || settings.duration_max < settings.duration_min)
      throw std::invalid_argument("motion problem: bad duration bounds");
    gram_ = derivative_gram_matrix(knots_, 3);
    n_ctrl_vars_ = param_.n_free();
    if (settings.beta_control_points < 1) throw std::invalid_argument("motion problem: beta_control_points must be >= 1");
    n_bc_ = settings.optimize_beta ? settings.beta_control_points : 1;
    if (n_bc_ > 1) {
      beta_knots_ = std::make_shared<KnotVector>(KnotVector::clamped_uniform(std::min(3, n_bc_ - 1), n_bc_));
      for (int i = beta_knots_->degree() + 1; i < beta_knots_->n_ctrl(); ++i) beta_breaks_.push_back((*beta_knots_)[i]);
    }
    // Samples: s = 0, the Gauss–Legendre nodes of every span, s = 1.
    const GaussLegendre gl(settings.nodes_per_span);
    samples_.push_back(sample_at(0.0, 0.0, -1));
    for (int span : knots_.spans()) {
      const double lo = knots_[span], h = knots_[span + 1] - lo;
      for (int k = 0; k < gl.nodes.size(); ++k) samples_.push_back(sample_at(lo + h * gl.nodes[k], h * gl.weights[k], k));
    }
    samples_.push_back(sample_at(1.0, 0.0, -1));
    for (const auto& smp : samples_) sample_span_.push_back(knots_.span(smp.s));
    bernstein_ = taylor_to_bernstein_matrix(kIntervalOrder);
    cheb_monomial_ = interpolation_to_monomial_matrix(chebyshev_nodes(kIntervalOrder));
    cheb_bernstein_ = bernstein_ * cheb_monomial_;
    n_beta_ = settings.optimize_beta ? fd_.n_contacts() * n_bc_ : 0;
    n_vars_ = n_ctrl_vars_ + n_beta_ + 1;
    const std::vector<int> spans = knots_.spans();
    set_interval_spans(std::set<int>(spans.begin(), spans.end()));
    // Torque-limited coordinates: every actuated one.
    const std::vector<int> actuated = fd_.torque_limited_coordinates(model);
    const auto& rows = fd_.row_coordinates();
    std::vector<int> cost_coords;
    for (int k = 0; k < model.nv(); ++k)
      if (std::find(rows.begin(), rows.end(), k) == rows.end()) cost_coords.push_back(k);
    add_integrand(std::make_shared<TorqueSquaredIntegrand>(cost_coords, settings.a));
    add_constraint(std::make_shared<ContactPlacementConstraint>(contacts_, settings.placement_every_node, settings.placement_at_ends));
    if (settings.placement_band > 0.0 && !settings.placement_every_node && settings.nodes_per_span > 1)
      add_constraint(std::make_shared<ContactPlacementBand>(contacts_, settings.placement_band));
    const double weight = scalar_value(model.total_mass()) * model.gravity().linear.norm();
    add_constraint(std::make_shared<FrictionConstraint>(fd_, settings.unilateral_epsilon,
                                                        settings.friction_scale > 0.0 ? settings.friction_scale : std::max(weight, 1e-12)),
                   settings.evaluation);
    if (!actuated.empty())
      add_constraint(std::make_shared<TorqueLimitConstraint>(model, actuated, settings.torque_limit_margin), settings.evaluation);
    if (settings.velocity_limits) {
      vel_ = velocity_bounds(knots_, model.velocity_limit());
    }
  }

  /// \brief Adds a cost integrand weight · ∫ L dt (the torque term of eq. 14 is there by default).
  void add_integrand(std::shared_ptr<IntegrandTerm> term) {
    integrands_.push_back(std::move(term));
    cached_x_.resize(0);
  }
  const std::vector<std::shared_ptr<IntegrandTerm>>& integrands() const { return integrands_; }
  /// \brief Weighted integral of each integrand at the last evaluated X (same order as integrands()).
  const VectorX& integrand_values() const { return integrand_values_; }

  /// \brief Adds a constraint term (call before solving), imposed at the samples or over the pieces.
  void add_constraint(std::shared_ptr<ConstraintTerm> term, Evaluation evaluation = Evaluation::Grid) {
    terms_.push_back(std::move(term));
    modes_.push_back(evaluation);
    layout_valid_ = false;
  }
  /// \brief Switches every term called `name` to grid or interval evaluation. Throws if there is none.
  void set_evaluation(const std::string& name, Evaluation evaluation) {
    bool found = false;
    for (std::size_t t = 0; t < terms_.size(); ++t)
      if (terms_[t]->name() == name) modes_[t] = evaluation, found = true;
    if (!found) throw std::invalid_argument("motion problem: no constraint term called '" + name + "'");
    layout_valid_ = false;
  }
  Evaluation evaluation(int term) const { return modes_[term]; }
  bool has_interval_terms() const { return std::find(modes_.begin(), modes_.end(), Evaluation::Interval) != modes_.end(); }
  const std::vector<IntervalPiece>& pieces() const { return pieces_; }

  const Model& model() const { return model_; }
  const KnotVector& knots() const { return knots_; }
  const ControlPointParameterization& parameterization() const { return param_; }
  const ForceDistribution& distribution() const { return fd_; }
  const MotionProblemSettings& settings() const { return settings_; }
  int n_variables() const { return n_vars_; }
  int n_samples() const { return static_cast<int>(samples_.size()); }
  double sample_time(int k) const { return samples_[k].s; }
  int duration_index() const { return n_vars_ - 1; }
  /// Variable of β control point i of a contact (i = 0 when β is constant).
  int beta_index(int contact, int i = 0) const { return n_ctrl_vars_ + contact * n_bc_ + i; }
  int n_beta_control_points() const { return n_bc_; }
  const std::vector<std::shared_ptr<ConstraintTerm>>& terms() const { return terms_; }
  int n_constraints() {
    build_layout();
    return n_rows_;
  }

  /// \brief Control points (n x m) of X.
  Eigen::MatrixXd control_points(const VectorX& x) const { return param_.control_points(x.head(n_ctrl_vars_)); }
  double duration(const VectorX& x) const { return x[duration_index()]; }
  /// The β variables (contact-major: n_beta_control_points() per contact); ones when β is not optimized.
  VectorX beta(const VectorX& x) const {
    return settings_.optimize_beta ? VectorX(x.segment(n_ctrl_vars_, n_beta_)) : VectorX::Ones(fd_.n_contacts());
  }
  /// β of each contact at normalized time s.
  VectorX beta_at(const VectorX& x, double s) const { return beta_of(beta(x), n_bc_ > 1 ? beta_weights(s) : VectorX::Ones(1)); }
  SplineTrajectory trajectory(const VectorX& x) const { return SplineTrajectory(knots_, control_points(x), duration(x)); }

  /// \brief X from control points, β and T.
  /// `beta`: every β variable, or one value per contact (then constant in time).
  VectorX pack(const Eigen::MatrixXd& P, const VectorX& beta, double T) const {
    VectorX x(n_vars_);
    x.head(n_ctrl_vars_) = param_.free_values(P);
    if (n_beta_ && beta.size() == n_beta_) x.segment(n_ctrl_vars_, n_beta_) = beta;
    else if (n_beta_ && beta.size() == fd_.n_contacts())
      for (int c = 0; c < fd_.n_contacts(); ++c) x.segment(beta_index(c), n_bc_).setConstant(beta[c]);
    else if (n_beta_) throw std::invalid_argument("motion problem: pack: beta must have one value per contact or per β variable");
    x[duration_index()] = T;
    return x;
  }

  /// \brief Variable bounds: joint limits on the control points (convex hull), β and T ranges.
  void variable_bounds(VectorX& lo, VectorX& hi) const {
    lo.setConstant(n_vars_, -2e19);
    hi.setConstant(n_vars_, 2e19);
    for (int j = 0; j < model_.nv(); ++j)
      for (int i = 0; i < param_.n_ctrl(); ++i) {
        const int v = param_.variable(j, i);
        if (v < 0) continue;
        if (std::isfinite(model_.lower_position_limit()[j])) lo[v] = std::max(lo[v], model_.lower_position_limit()[j]);
        if (std::isfinite(model_.upper_position_limit()[j])) hi[v] = std::min(hi[v], model_.upper_position_limit()[j]);
      }
    for (int c = 0; c < n_beta_; ++c) {
      lo[n_ctrl_vars_ + c] = settings_.beta_min;
      hi[n_ctrl_vars_ + c] = settings_.beta_max;
    }
    lo[duration_index()] = settings_.duration_min;
    hi[duration_index()] = settings_.duration_max;
  }

  void constraint_bounds(VectorX& lo, VectorX& hi) {
    build_layout();
    lo = g_lo_;
    hi = g_hi_;
  }

  /// \brief Sparsity of the constraint Jacobian (row, column), fixed.
  void jacobian_structure(std::vector<int>& rows, std::vector<int>& cols) {
    build_layout();
    rows = jac_rows_;
    cols = jac_cols_;
  }
  int jacobian_nnz() {
    build_layout();
    return static_cast<int>(jac_rows_.size());
  }

  /// \brief Cost and its terms (torque, jerk, duration). Throws EvaluationError if a sample fails.
  double cost(const VectorX& x) {
    evaluate(x, false);
    return cost_;
  }
  /// \brief Cost terms of the last evaluated X: a∫ΣΓ², b∫Σq⃛², cT.
  Eigen::Vector3d cost_terms() const { return cost_terms_; }
  void cost_gradient(const VectorX& x, VectorX& grad) {
    evaluate(x, true);
    grad = grad_;
  }
  void constraints(const VectorX& x, VectorX& g) {
    evaluate(x, false);
    g = g_;
  }
  /// \brief Jacobian values in the order of jacobian_structure.
  void constraint_jacobian(const VectorX& x, VectorX& values) {
    evaluate(x, true);
    values = jac_values_;
  }

  /// \brief Thrown when a sample cannot be evaluated (e.g. Ω singular): the NLP solver backtracks.
  struct EvaluationError : std::runtime_error {
    using std::runtime_error::runtime_error;
  };

  /// \brief Row description for reports: term, sample index (-1 on a piece), term row; on a piece, the
  /// piece index and the Bernstein coefficient.
  struct RowInfo {
    int term, sample, row, piece = -1, coefficient = -1;
  };
  const std::vector<RowInfo>& row_info() {
    build_layout();
    return row_info_;
  }
  int n_linear_rows() const { return static_cast<int>(vel_.A.rows()); }
  /// \brief One name per constraint row (term index and name, sample or piece and coefficient, row
  /// label; linear rows by index), equal for the same row of two problems built alike even when other
  /// rows differ (e.g. a joint made passive drops its torque-limit rows): carries multipliers over.
  std::vector<std::string> row_keys() {
    build_layout();
    std::vector<std::string> keys;
    keys.reserve(row_info_.size() + static_cast<std::size_t>(n_linear_rows()));
    for (const auto& ri : row_info_)
      keys.push_back(std::to_string(ri.term) + " " + terms_[ri.term]->name() + " | " + std::to_string(ri.sample) + " " +
                     std::to_string(ri.piece) + " " + std::to_string(ri.coefficient) + " | " + terms_[ri.term]->row_label(ri.row));
    for (int i = 0; i < n_linear_rows(); ++i) keys.push_back("linear | " + std::to_string(i));
    return keys;
  }

  /// \brief Evaluates every sample term at normalized time s in double (fine-grid checks, outputs).
  /// Returns false (with the reason) if the force distribution fails there.
  struct PointValues {
    VectorX q, v, a, tau;
    std::vector<Eigen::Vector3d> forces, world_forces;
    std::vector<VectorX> terms;  ///< values of each term (empty when inactive)
    bool ok = false;
    std::string message;
  };
  PointValues evaluate_at(const VectorX& x, double s) const {
    PointValues pv;
    const SplineTrajectory tr = trajectory(x);
    Eigen::MatrixXd out(model_.nv(), 3);
    tr.evaluate_normalized(s, 2, out);
    const double T = duration(x);
    pv.q = out.col(0);
    pv.v = out.col(1) / T;
    pv.a = out.col(2) / (T * T);
    Data data(model_);
    ForceDistributionData fdd(fd_);
    pv.ok = fd_.compute(model_, data, pv.q, pv.v, pv.a, beta_at(x, s), targets_, fdd);
    pv.message = fdd.message;
    pv.tau = fdd.tau;
    pv.forces = fdd.forces;
    pv.world_forces = fdd.world_forces;
    if (!pv.ok) return pv;
    const SampleView<double> view{model_, data, fd_, fdd, pv.q, pv.v, pv.a, s, -1, s == 0.0, s == 1.0};
    // On a fine grid every term is checked everywhere, except those tied to the ends.
    const SampleInfo si{s, -1, s == 0.0, s == 1.0, 0, 1};
    for (const auto& t : terms_) {
      VectorX val;
      if (t->active(si) || t->check_everywhere() || modes_[&t - terms_.data()] == Evaluation::Interval) {
        val.resize(t->dim());
        t->calc(view, val);
      }
      pv.terms.push_back(val);
    }
    return pv;
  }

  /// \brief How far an interval row's Taylor polynomial is from the pipeline on its piece (the truncation
  /// of the series at kIntervalOrder): the largest |polynomial − double pipeline| over the interval rows at
  /// `points` evenly spread times of the piece, in the rows' units; +inf where Ω fails.
  struct PieceTruncation {
    int piece;
    double s0, s1, error;
    std::string where;                ///< term and row of the largest error
    std::vector<double> term_error;   ///< largest error of each term's rows (as terms(); 0 for grid terms)
  };
  /// A value for each constraint term, by name: tolerances and margins in the term's own units.
  using TermValue = std::function<double(const std::string& term)>;
  std::vector<PieceTruncation> interval_truncation(const VectorX& x, int points = 9) {
    build_layout();
    std::vector<PieceTruncation> out;
    if (interval_terms_.empty()) return out;
    if (points < 2) throw std::invalid_argument("interval_truncation: need at least 2 points per piece");
    Workspace ws(*this);
    const Eigen::MatrixXd P = control_points(x);
    const VectorX bt = beta(x);
    for (int p = 0; p < static_cast<int>(pieces_.size()); ++p) {
      PieceTruncation tr{p, pieces_[p].s0, pieces_[p].s1, 0.0, "", std::vector<double>(terms_.size(), 0.0)};
      Eigen::MatrixXd C;
      if (!piece_monomials(p, P, duration(x), bt, ws, C, tr.where)) {
        tr.error = std::numeric_limits<double>::infinity();
        for (int t : interval_terms_) tr.term_error[t] = tr.error;
        out.push_back(tr);
        continue;
      }
      for (int k = 0; k < points; ++k) {
        const double tau = -1.0 + 2.0 * k / (points - 1);
        const PointValues pv = evaluate_at(x, pieces_[p].at(tau));
        int r = 0;
        for (int t : interval_terms_) {
          for (int i = 0; i < terms_[t]->dim(); ++i, ++r) {
            double poly = 0.0;
            for (int m = kIntervalOrder; m >= 0; --m) poly = poly * tau + C(r, m);
            const double e = pv.ok ? std::abs(poly - pv.terms[t][i]) : std::numeric_limits<double>::infinity();
            if (e > tr.term_error[t] || !(e == e)) tr.term_error[t] = e;
            if (e > tr.error || !(e == e)) {
              tr.error = e;
              tr.where = terms_[t]->name() + " " + terms_[t]->row_label(i);
            }
          }
        }
      }
      out.push_back(tr);
    }
    return out;
  }

  /// \brief Puts pieces (settings.interval_pieces each, or the refined ones already there) on exactly these
  /// knot spans; the interval terms are imposed on the grid samples of the other spans. Returns the new
  /// piece -> old piece map (-1 for new pieces) through `parent`.
  void set_interval_spans(const std::set<int>& spans, std::vector<int>* parent = nullptr) {
    const std::vector<int> all = knots_.spans();
    for (int sp : spans)
      if (std::find(all.begin(), all.end(), sp) == all.end())
        throw std::invalid_argument("set_interval_spans: " + std::to_string(sp) + " is not a nonempty knot span");
    std::vector<IntervalPiece> next;
    if (parent) parent->clear();
    for (int sp : all) {
      if (!spans.count(sp)) continue;
      if (piece_spans_.count(sp)) {
        for (std::size_t p = 0; p < pieces_.size(); ++p)
          if (pieces_[p].span == sp) {
            next.push_back(pieces_[p]);
            if (parent) parent->push_back(static_cast<int>(p));
          }
      } else {
        for (auto& pc : split_span(knots_, sp, settings_.interval_pieces, beta_breaks_, kIntervalOrder)) {
          next.push_back(std::move(pc));
          if (parent) parent->push_back(-1);
        }
      }
    }
    pieces_ = std::move(next);
    piece_spans_ = spans;
    layout_valid_ = false;
  }
  const std::set<int>& interval_spans() const { return piece_spans_; }
  /// \brief Whether every term's truncation on a piece is within that term's tolerance.
  bool within(const PieceTruncation& tr, const TermValue& tolerance) const {
    for (int t : interval_terms_)
      if (!(tr.term_error[t] <= tolerance(terms_[t]->name()))) return false;
    return true;
  }

  /// \brief Knot spans where some interval-mode row comes within `margin` of its bounds (or beyond), on
  /// `points` times per span: where whole-interval rows matter. Bounds are the optimization bounds.
  std::set<int> near_active_spans(const VectorX& x, double margin, int points = 20) const {
    return near_active_spans(x, [margin](const std::string&) { return margin; }, points);
  }
  /// \brief The same with a margin per term (in its rows' units); a negative margin leaves the term out.
  std::set<int> near_active_spans(const VectorX& x, const TermValue& margin, int points = 20) const {
    std::vector<double> m(terms_.size());
    for (std::size_t t = 0; t < terms_.size(); ++t) m[t] = margin(terms_[t]->name());
    std::set<int> out;
    for (int sp : knots_.spans()) {
      for (int k = 0; k <= points && !out.count(sp); ++k) {
        const double s = knots_[sp] + (knots_[sp + 1] - knots_[sp]) * k / points;
        const PointValues pv = evaluate_at(x, s);
        if (!pv.ok) {
          out.insert(sp);
          break;
        }
        for (std::size_t t = 0; t < terms_.size() && !out.count(sp); ++t) {
          if (modes_[t] != Evaluation::Interval || pv.terms[t].size() == 0 || m[t] < 0.0) continue;
          VectorX lo, hi;
          terms_[t]->bounds(lo, hi);
          for (int r = 0; r < lo.size(); ++r)
            if (pv.terms[t][r] < lo[r] + m[t] || pv.terms[t][r] > hi[r] - m[t]) {
              out.insert(sp);
              break;
            }
        }
      }
    }
    return out;
  }

  /// \brief Halves every piece whose truncation exceeds `tolerance` (up to `max_per_span` pieces per knot
  /// span); returns how many were split. The constraint layout changes: re-solve from x afterwards.
  /// `parent`, if given, receives the old index of every new piece.
  int refine_intervals(const VectorX& x, double tolerance, int max_per_span = 16, std::vector<int>* parent = nullptr) {
    return refine_intervals(x, [tolerance](const std::string&) { return tolerance; }, max_per_span, parent);
  }
  /// \brief The same with a tolerance per term (in its rows' units): a piece is halved when any term's
  /// truncation on it exceeds that term's tolerance.
  int refine_intervals(const VectorX& x, const TermValue& tolerance, int max_per_span = 16, std::vector<int>* parent = nullptr) {
    const auto tr = interval_truncation(x);
    std::map<int, int> per_span;
    for (const auto& pc : pieces_) ++per_span[pc.span];
    std::vector<IntervalPiece> refined;
    if (parent) parent->clear();
    int split = 0;
    for (std::size_t p = 0; p < pieces_.size(); ++p) {
      const IntervalPiece& pc = pieces_[p];
      if (p < tr.size() && !within(tr[p], tolerance) && per_span[pc.span] < max_per_span) {
        refined.push_back(make_piece(knots_, pc.span, pc.s0, pc.center(), kIntervalOrder));
        refined.push_back(make_piece(knots_, pc.span, pc.center(), pc.s1, kIntervalOrder));
        ++per_span[pc.span];
        ++split;
        if (parent) parent->insert(parent->end(), 2, static_cast<int>(p));
      } else {
        refined.push_back(pc);
        if (parent) parent->push_back(static_cast<int>(p));
      }
    }
    if (split) {
      pieces_ = std::move(refined);
      layout_valid_ = false;
    }
    return split;
  }

 private:
  struct Sample {
    double s, w;
    int node;
    BasisValues<double> basis;
    VectorX beta_weights;  ///< weights of a contact's β control points at s (one 1 when β is constant)
  };
  /// A point of the motion with its spline basis (up to q̈) and β weights; w: its quadrature weight.
  Sample sample_at(double s, double w, int node) const {
    Sample smp{s, w, node, {}, {}};
    basis_derivatives(knots_, s, 2, smp.basis);
    smp.beta_weights = n_bc_ > 1 ? beta_weights(s) : VectorX::Ones(1);
    return smp;
  }
  /// Weights of the β control points at s (dense, n_bc_).
  VectorX beta_weights(double s) const {
    BasisValues<double> b;
    basis_derivatives(*beta_knots_, s, 0, b);
    VectorX w = VectorX::Zero(n_bc_);
    for (int i = 0; i <= beta_knots_->degree(); ++i) w[b.first + i] = b.d(0, i);
    return w;
  }
  /// β of each contact from the β variables `vars` and control-point weights `w`.
  VectorX beta_of(const VectorX& vars, const VectorX& w) const {
    if (!settings_.optimize_beta) return VectorX::Ones(fd_.n_contacts());
    VectorX b(fd_.n_contacts());
    for (int c = 0; c < fd_.n_contacts(); ++c) b[c] = vars.segment(c * n_bc_, n_bc_).dot(w);
    return b;
  }
  /// An interval term keeps its grid rows at the samples of the spans that have no pieces.
  bool grid_active(int term, int k) const {
    return terms_[term]->active(info(k)) && (modes_[term] == Evaluation::Grid || !piece_spans_.count(sample_span_[k]));
  }
  SampleInfo info(int k) const {
    return SampleInfo{samples_[k].s, k, k == 0, k + 1 == n_samples(), samples_[k].node, settings_.nodes_per_span};
  }
  /// Per-thread buffers.
  struct Workspace {
    Data data;
    ForceDistributionData fdd;
    DataTpl<Jet> data_j;
    ForceDistributionDataTpl<Jet> fdd_j;
    VectorX q, v, a;
    VectorJ qj, vj, aj, betaj, targets_j, yj, Dj;
    RneaDerivatives rd;  ///< analytic ∂D/∂(q, q̇, q̈) of the sample
    VectorX y, integrand;
    Eigen::MatrixXd dy;  ///< rows x (3 nv + n_contacts)
    Eigen::MatrixXd dX;  ///< rows x local variables
    Eigen::MatrixXd Y;                 ///< Chebyshev pieces: rows x nodes
    std::vector<Eigen::MatrixXd> node_dX;
    Eigen::MatrixXd row_dX;  ///< one interval row's derivatives at the Chebyshev nodes (nodes x local variables)
    DataTpl<TaylorJet> data_t;
    ForceDistributionDataTpl<TaylorJet> fdd_t;
    VectorT qt0, vt0, at0, qt, vt, at, betat, targets_t, yt;
    Workspace(const MotionProblem& p)
        : data(p.model_), fdd(p.fd_), data_j(p.model_j_), fdd_j(p.fd_j_), rd(p.model_), data_t(p.model_t_), fdd_t(p.fd_t_) {}
  };

  /// Sorted variables of X that a sample or piece depends on: the free control points of the K+1 basis
  /// functions from `first`, β, T.
  std::vector<int> local_variables(int first) const {
    std::vector<int> vars;
    for (int j = 0; j < model_.nv(); ++j)
      for (int i = 0; i <= knots_.degree(); ++i)
        if (param_.variable(j, first + i) >= 0) vars.push_back(param_.variable(j, first + i));
    for (int c = 0; c < n_beta_; ++c) vars.push_back(n_ctrl_vars_ + c);
    vars.push_back(duration_index());
    std::sort(vars.begin(), vars.end());
    vars.erase(std::unique(vars.begin(), vars.end()), vars.end());
    return vars;
  }

  void build_layout() {
    if (layout_valid_) return;
    const int nv = model_.nv();
    row_info_.clear();
    sample_rows_.assign(samples_.size(), 0);
    sample_terms_.assign(samples_.size(), {});
    sample_row0_.assign(samples_.size(), 0);
    g_lo_.resize(0);
    std::vector<double> lo, hi;
    for (std::size_t k = 0; k < samples_.size(); ++k) {
      sample_row0_[k] = static_cast<int>(lo.size());
      for (std::size_t t = 0; t < terms_.size(); ++t) {
        if (!grid_active(static_cast<int>(t), static_cast<int>(k))) continue;
        sample_terms_[k].push_back(static_cast<int>(t));
        VectorX l, h;
        terms_[t]->bounds(l, h);
        for (int r = 0; r < terms_[t]->dim(); ++r) {
          lo.push_back(l[r]);
          hi.push_back(h[r]);
          row_info_.push_back({static_cast<int>(t), static_cast<int>(k), r});
        }
      }
      sample_rows_[k] = static_cast<int>(lo.size()) - sample_row0_[k];
    }
    // Piece rows: every interval term's rows, each as its kIntervalOrder + 1 Bernstein coefficients.
    interval_terms_.clear();
    for (std::size_t t = 0; t < terms_.size(); ++t) {
      if (modes_[t] != Evaluation::Interval) continue;
      bool everywhere = true;  // active at every interior sample, or meant to hold everywhere
      for (int k = 1; k + 1 < n_samples(); ++k) everywhere = everywhere && terms_[t]->active(info(k));
      everywhere = everywhere || terms_[t]->holds_everywhere();
      if (!everywhere)
        throw std::invalid_argument("motion problem: term '" + terms_[t]->name() +
                                    "' is imposed at some samples only (e.g. an end posture); it has no interval evaluation");
      interval_terms_.push_back(static_cast<int>(t));
    }
    piece_rows_ = 0;
    for (int t : interval_terms_) piece_rows_ += terms_[t]->dim();
    piece_row0_.assign(pieces_.size(), 0);
    for (std::size_t p = 0; p < (interval_terms_.empty() ? 0 : pieces_.size()); ++p) {
      piece_row0_[p] = static_cast<int>(lo.size());
      for (int t : interval_terms_) {
        VectorX l, h;
        terms_[t]->bounds(l, h);
        for (int r = 0; r < terms_[t]->dim(); ++r) {
          const double widen = l[r] == h[r] ? settings_.interval_equality_tolerance : 0.0;
          for (int i = 0; i <= kIntervalOrder; ++i) {
            lo.push_back(l[r] - widen);
            hi.push_back(h[r] + widen);
            row_info_.push_back({t, -1, r, static_cast<int>(p), i});
          }
        }
      }
    }
    n_sample_rows_ = static_cast<int>(lo.size());
    // Linear velocity rows: A [p; T] <= 0 with p = fixed + free.
    for (int r = 0; r < vel_.A.rows(); ++r) {
      lo.push_back(-2e19);
      hi.push_back(0.0);
    }
    n_rows_ = static_cast<int>(lo.size());
    g_lo_ = Eigen::Map<VectorX>(lo.data(), lo.size());
    g_hi_ = Eigen::Map<VectorX>(hi.data(), hi.size());
    // Local variables of each sample: free control points of the active basis, β, T.
    local_vars_.assign(samples_.size(), {});
    jac_rows_.clear();
    jac_cols_.clear();
    sample_nnz0_.assign(samples_.size(), 0);
    for (std::size_t k = 0; k < samples_.size(); ++k) {
      const std::vector<int> vars = local_variables(samples_[k].basis.first);
      local_vars_[k] = vars;
      sample_nnz0_[k] = static_cast<int>(jac_rows_.size());
      for (int r = 0; r < sample_rows_[k]; ++r)
        for (int v : vars) {
          jac_rows_.push_back(sample_row0_[k] + r);
          jac_cols_.push_back(v);
        }
    }
    // Piece blocks: the local variables of their knot span (any sample of the span has the same ones).
    piece_vars_.assign(pieces_.size(), {});
    piece_seeds_.assign(pieces_.size(), {});
    piece_beta_.assign(pieces_.size(), {});
    piece_nodes_.assign(pieces_.size(), {});
    piece_nnz0_.assign(pieces_.size(), 0);
    for (std::size_t p = 0; p < (interval_terms_.empty() ? 0 : pieces_.size()); ++p) {
      const int first = pieces_[p].first;
      const std::vector<int> vars = local_variables(first);
      // What each local variable moves: control points (coordinate j, local index i), a β, or T.
      std::vector<PieceSeed> seeds(vars.size());
      const auto col_of = [&](int v) { return local_column(vars, v); };
      for (int j = 0; j < nv; ++j)
        for (int i = 0; i <= knots_.degree(); ++i) {
          const int v = param_.variable(j, first + i);
          if (v >= 0) seeds[col_of(v)].points.push_back({j, i});
        }
      for (int c = 0; c < n_beta_; ++c) seeds[col_of(n_ctrl_vars_ + c)].beta = c;
      seeds[col_of(duration_index())].duration = true;
      piece_vars_[p] = vars;
      piece_seeds_[p] = seeds;
      // Chebyshev pieces: their nodes as samples (basis and β weights at each node).
      if (settings_.interval_polynomial == IntervalPolynomial::Chebyshev) {
        const Eigen::VectorXd tau = chebyshev_nodes(kIntervalOrder);
        for (int n = 0; n < tau.size(); ++n) piece_nodes_[p].push_back(sample_at(pieces_[p].at(tau[n]), 0.0, -1));
      } else {
        // Taylor pieces: β(s) on the piece (one polynomial: pieces are also cut at β's knots) as its Taylor
        // table over all of a contact's β control points; constant β is the first unit row.
        Eigen::MatrixXd& B = piece_beta_[p];
        B.setZero(kIntervalOrder + 1, n_bc_);
        if (n_bc_ == 1) {
          B(0, 0) = 1.0;
        } else {
          Eigen::MatrixXd local;
          const int f = basis_taylor_table(*beta_knots_, pieces_[p].center(), pieces_[p].radius(), kIntervalOrder, 0, local);
          B.middleCols(f, local.cols()) = local;
        }
      }
      piece_nnz0_[p] = static_cast<int>(jac_rows_.size());
      for (int r = 0; r < piece_rows_ * (kIntervalOrder + 1); ++r)
        for (int v : vars) {
          jac_rows_.push_back(piece_row0_[p] + r);
          jac_cols_.push_back(v);
        }
    }
    // Linear rows: columns of the free variables they touch (and T).
    lin_nnz0_ = static_cast<int>(jac_rows_.size());
    lin_entries_.clear();
    for (int r = 0; r < vel_.A.rows(); ++r) {
      std::map<int, double> coef;
      for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(vel_.A, r); it; ++it) {
        const int col = static_cast<int>(it.col());
        if (col == nv * param_.n_ctrl()) {
          coef[duration_index()] += it.value();
          continue;
        }
        const int v = param_.variable(col / param_.n_ctrl(), col % param_.n_ctrl());
        if (v >= 0) coef[v] += it.value();
      }
      for (const auto& [v, c] : coef) {
        jac_rows_.push_back(n_sample_rows_ + r);
        jac_cols_.push_back(v);
        lin_entries_.push_back(c);
      }
    }
    g_.setZero(n_rows_);
    jac_values_.setZero(static_cast<Eigen::Index>(jac_rows_.size()));
    grad_.setZero(n_vars_);
    layout_valid_ = true;
    cached_x_.resize(0);
  }

  /// Values (and derivatives) of every sample at X; cached for the last X.
  void evaluate(const VectorX& x, bool derivatives) {
    build_layout();
    if (x.size() != n_vars_) throw std::invalid_argument("motion problem: X has the wrong size");
    const bool same = cached_x_.size() == x.size() && cached_x_ == x;
    if (same && (cached_derivatives_ || !derivatives)) {
      if (!cached_ok_) throw EvaluationError(cached_error_);
      return;
    }
    cached_x_ = x;
    cached_derivatives_ = derivatives;
    cached_ok_ = false;
    const Eigen::MatrixXd P = control_points(x);
    const double T = duration(x);
    const VectorX bt = beta(x);
    const int ns = n_samples(), np = interval_terms_.empty() ? 0 : static_cast<int>(pieces_.size());
    const int nthreads = std::min(settings_.threads, ns + np);
    while (static_cast<int>(workspaces_.size()) < nthreads) workspaces_.push_back(std::make_unique<Workspace>(*this));
    std::vector<VectorX> sample_cost(ns);
    std::vector<VectorX> sample_cost_grad(ns);
    std::vector<std::string> errors(nthreads);
    auto work = [&](int tid) {
      try {
        for (int k = tid; k < ns + np; k += nthreads) {
          if (k < ns) evaluate_sample(k, P, T, bt, derivatives, *workspaces_[tid], sample_cost[k], sample_cost_grad[k]);
          else evaluate_piece(k - ns, P, T, bt, derivatives, *workspaces_[tid]);
        }
      } catch (const std::exception& e) {
        errors[tid] = e.what();
      }
    };
    if (nthreads == 1) {
      work(0);
    } else {
      std::vector<std::thread> pool;
      for (int t = 0; t < nthreads; ++t) pool.emplace_back(work, t);
      for (auto& th : pool) th.join();
    }
    for (const auto& e : errors)
      if (!e.empty()) {
        cached_error_ = e;
        throw EvaluationError(e);
      }
    // Cost (summed in sample order: independent of the thread count).
    integrand_values_.setZero(static_cast<Eigen::Index>(integrands_.size()));
    if (derivatives) grad_.setZero(n_vars_);
    for (int k = 0; k < ns; ++k) {
      integrand_values_ += sample_cost[k];
      if (derivatives)
        for (std::size_t i = 0; i < local_vars_[k].size(); ++i) grad_[local_vars_[k][i]] += sample_cost_grad[k][i];
    }
    Eigen::MatrixXd dP;
    double dT = 0.0;
    const double jerk = jerk_integral<double>(gram_, P, T, &dP, &dT);
    cost_terms_ << integrand_values_.sum(), settings_.b * jerk, settings_.c * T;
    cost_ = cost_terms_.sum();
    if (derivatives) {
      for (int j = 0; j < model_.nv(); ++j)
        for (int i = 0; i < param_.n_ctrl(); ++i) {
          const int v = param_.variable(j, i);
          if (v >= 0) grad_[v] += settings_.b * dP(j, i);
        }
      grad_[duration_index()] += settings_.b * dT + settings_.c;
    }
    // Linear rows.
    if (vel_.A.rows()) {
      VectorX z(model_.nv() * param_.n_ctrl() + 1);
      for (int j = 0; j < model_.nv(); ++j) z.segment(j * param_.n_ctrl(), param_.n_ctrl()) = P.row(j).transpose();
      z[z.size() - 1] = T;
      g_.tail(vel_.A.rows()) = vel_.A * z;
      if (derivatives)
        for (std::size_t e = 0; e < lin_entries_.size(); ++e) jac_values_[lin_nnz0_ + static_cast<int>(e)] = lin_entries_[e];
    }
    cached_ok_ = true;
  }

  /// Column of variable v among the sorted local variables `vars` of a sample or piece.
  static int local_column(const std::vector<int>& vars, int v) {
    return static_cast<int>(std::lower_bound(vars.begin(), vars.end(), v) - vars.begin());
  }

  void evaluate_sample(int k, const Eigen::MatrixXd& P, double T, const VectorX& beta_vars, bool derivatives, Workspace& ws,
                       VectorX& cost, VectorX& cost_grad) {
    const Sample& smp = samples_[k];
    const int rows = sample_rows_[k];
    const std::vector<int>& vars = local_vars_[k];
    point_rows(smp, k, sample_terms_[k], true, vars, P, T, beta_vars, derivatives, ws);
    g_.segment(sample_row0_[k], rows) = ws.y.head(rows);
    // Integrands: L = Σ weight · L_term; the sample contributes T w_k L.
    cost = T * smp.w * ws.integrand;
    if (!derivatives) return;
    int e = sample_nnz0_[k];
    for (int r = 0; r < rows; ++r)
      for (std::size_t c = 0; c < vars.size(); ++c) jac_values_[e++] = ws.dX(r, c);
    cost_grad = T * smp.w * ws.dX.row(rows).transpose();
    cost_grad[local_column(vars, duration_index())] += smp.w * ws.integrand.sum();
  }

  /// \brief The rows of `terms` at one point of the motion (a sample, or a piece's Chebyshev node): values
  /// into ws.y, with `with_cost` the weighted integrands into ws.integrand and their sum as the last row of
  /// y; with `derivatives`, ws.dX = ∂y/∂(the local variables `vars` of X). k: the sample index (−1 off the grid).
  void point_rows(const Sample& smp, int k, const std::vector<int>& terms, bool with_cost, const std::vector<int>& vars,
                  const Eigen::MatrixXd& P, double T, const VectorX& beta_vars, bool derivatives, Workspace& ws) const {
    const int nv = model_.nv(), nc = fd_.n_contacts();
    const VectorX bt = beta_of(beta_vars, smp.beta_weights);  // β of each contact at this point
    const int K = knots_.degree(), first = smp.basis.first;
    ws.q.setZero(nv);
    ws.v.setZero(nv);
    ws.a.setZero(nv);
    for (int i = 0; i <= K; ++i) {
      ws.q += smp.basis.d(0, i) * P.col(first + i);
      ws.v += smp.basis.d(1, i) * P.col(first + i);
      ws.a += smp.basis.d(2, i) * P.col(first + i);
    }
    ws.v /= T;
    ws.a /= T * T;
    const bool is_first = k == 0, is_last = k >= 0 && k + 1 == n_samples();
    int rows = 0;
    for (int t : terms) rows += terms_[t]->dim();
    const int nrows = rows + (with_cost ? 1 : 0);
    const auto where = [&] { return (k >= 0 ? "sample " + std::to_string(k) : std::string("point")) + " (s = " + std::to_string(smp.s) + "): "; };
    // Values.
    if (!fd_.compute(model_, ws.data, ws.q, ws.v, ws.a, bt, targets_, ws.fdd)) throw EvaluationError(where() + ws.fdd.message);
    ws.y.resize(nrows);
    {
      const SampleView<double> view{model_, ws.data, fd_, ws.fdd, ws.q, ws.v, ws.a, smp.s, k, is_first, is_last};
      int r = 0;
      for (int t : terms) {
        terms_[t]->calc(view, ws.y.segment(r, terms_[t]->dim()));
        r += terms_[t]->dim();
      }
      if (with_cost) {
        ws.integrand.resize(static_cast<Eigen::Index>(integrands_.size()));
        for (std::size_t t = 0; t < integrands_.size(); ++t) ws.integrand[t] = integrands_[t]->weight() * integrands_[t]->calc(view);
        ws.y[rows] = ws.integrand.sum();
      }
    }
    if (!derivatives) return;
    // Jacobian of y w.r.t. z = (q, q̇, q̈, β) by chunks of Jet directions. The dynamics D = rnea(q, q̇, q̈)
    // enter through their analytic derivatives (rnea_derivatives.hpp): each direction seeds D with its
    // column of ∂D/∂q, ∂D/∂q̇ or M, so the Jet passes never run the RNEA, and chunks without q directions
    // take the kinematics from the double pass.
    compute_rnea_derivatives(model_, ws.data, ws.q, ws.v, ws.a, ws.rd);
    const int nz = 3 * nv + nc;
    ws.dy.resize(nrows, nz);
    ws.yj.resize(nrows);
    for (int z0 = 0; z0 < nz; z0 += kJetWidth) {
      ws.qj = ws.q.cast<Jet>();
      ws.vj = ws.v.cast<Jet>();
      ws.aj = ws.a.cast<Jet>();
      ws.betaj = bt.cast<Jet>();
      ws.targets_j = targets_.cast<Jet>();
      ws.Dj = ws.data.tau.cast<Jet>();
      for (int d = 0; d < kJetWidth && z0 + d < nz; ++d) {
        const int z = z0 + d;
        if (z < nv) ws.qj[z].v[d] = 1.0;
        else if (z < 2 * nv) ws.vj[z - nv].v[d] = 1.0;
        else if (z < 3 * nv) ws.aj[z - 2 * nv].v[d] = 1.0;
        else ws.betaj[z - 3 * nv].v[d] = 1.0;
        if (z >= 3 * nv) continue;
        const Eigen::MatrixXd& dD = z < nv ? ws.rd.dtau_dq : z < 2 * nv ? ws.rd.dtau_dv : ws.rd.M;
        for (int i = 0; i < nv; ++i) ws.Dj[i].v[d] = dD(i, z % nv);
      }
      if (z0 < nv) {  // placements and Jacobian from the twists (kinematics_derivatives.hpp)
        std::array<int, kJetWidth> coordinate;
        for (int d = 0; d < kJetWidth; ++d) coordinate[d] = z0 + d < nv ? z0 + d : -1;
        seed_joint_jacobians<kJetWidth>(model_, ws.data, coordinate, ws.data_j);
        fd_j_.compute_effects(model_j_, ws.data_j, ws.fdd_j);
      } else if (z0 < nv + kJetWidth) {  // first chunk without q directions: constant kinematics and effects
        for (int b = 1; b < model_.nbodies(); ++b) ws.data_j.oMi[b] = ws.data.oMi[b].cast<Jet>();
        ws.data_j.J = ws.data.J.cast<Jet>();
        ws.fdd_j.C = ws.fdd.C.cast<Jet>();
        for (int i = 0; i < fd_.n_points(); ++i) {
          ws.fdd_j.rotations[i] = ws.fdd.rotations[i].cast<Jet>();
          ws.fdd_j.positions[i] = ws.fdd.positions[i].cast<Jet>();
        }
      }
      // Ω was checked by the double solve at this point; the Jet passes skip the test.
      const bool moves_beta = z0 + kJetWidth > 3 * nv;
      const bool ok = z0 < nv || moves_beta
                          ? fd_j_.solve_from_effects(model_j_, ws.data_j, ws.Dj, ws.betaj, ws.targets_j, ws.fdd_j, false)
                          : fd_j_.solve_along_dynamics(model_j_, ws.data_j, ws.Dj, ws.betaj, ws.fdd, ws.fdd_j);
      if (!ok) throw EvaluationError(where() + ws.fdd_j.message);
      const SampleView<Jet> view{model_j_, ws.data_j, fd_j_, ws.fdd_j, ws.qj, ws.vj, ws.aj, smp.s, k, is_first, is_last};
      int r = 0;
      for (int t : terms) {
        terms_[t]->calc(view, ws.yj.segment(r, terms_[t]->dim()));
        r += terms_[t]->dim();
      }
      if (with_cost) {
        Jet lj(0.0);
        for (const auto& it : integrands_) lj += it->weight() * it->calc(view);
        ws.yj[rows] = lj;
      }
      for (int d = 0; d < kJetWidth && z0 + d < nz; ++d)
        for (int i = 0; i < nrows; ++i) ws.dy(i, z0 + d) = ws.yj[i].v[d];
    }
    // Chain to the local variables of X.
    ws.dX.setZero(nrows, static_cast<Eigen::Index>(vars.size()));
    const auto col_of = [&](int v) { return local_column(vars, v); };
    for (int j = 0; j < nv; ++j)
      for (int i = 0; i <= K; ++i) {
        const int v = param_.variable(j, first + i);
        if (v < 0) continue;
        ws.dX.col(col_of(v)) += ws.dy.col(j) * smp.basis.d(0, i) + ws.dy.col(nv + j) * (smp.basis.d(1, i) / T) +
                                ws.dy.col(2 * nv + j) * (smp.basis.d(2, i) / (T * T));
      }
    if (n_beta_)
      for (int c = 0; c < nc; ++c)
        for (int i = 0; i < n_bc_; ++i)
          if (smp.beta_weights[i] != 0.0) ws.dX.col(col_of(beta_index(c, i))) += smp.beta_weights[i] * ws.dy.col(3 * nv + c);
    ws.dX.col(col_of(duration_index())) -= (ws.dy.middleCols(nv, nv) * ws.v + 2.0 * ws.dy.middleCols(2 * nv, nv) * ws.a) / T;
  }

  /// What a local variable of a piece moves: control points (coordinate, index in the span's window), a β, T.
  struct PieceSeed {
    std::vector<std::pair<int, int>> points;
    int beta = -1;  ///< index among the β variables (contact-major)
    bool duration = false;
  };

  /// Taylor series of the interval terms' rows on piece p (values; with `seeds`, the derivative parts along
  /// the local variables [z0, z0 + kJetWidth) of the piece). Returns false with the reason if Ω fails.
  bool piece_rows(int p, const Eigen::MatrixXd& P, double T, const VectorX& bt, int z0, bool seeds, Workspace& ws) const {
    const IntervalPiece& pc = pieces_[p];
    if (z0 == 0) piece_series(pc, P, T, ws.qt0, ws.vt0, ws.at0);
    ws.qt = ws.qt0;
    ws.vt = ws.vt0;
    ws.at = ws.at0;
    const Eigen::MatrixXd& B = piece_beta_[p];
    const int nc = fd_.n_contacts();
    ws.betat = VectorX::Zero(nc).cast<TaylorJet>();
    for (int c = 0; c < nc; ++c)
      for (int m = 0; m <= kIntervalOrder; ++m) ws.betat[c].c[m].a = B.row(m).dot(bt.segment(c * n_bc_, n_bc_));
    ws.targets_t = targets_.cast<TaylorJet>();
    if (seeds) {
      const auto& sd = piece_seeds_[p];
      for (int d = 0; d < kJetWidth && z0 + d < static_cast<int>(sd.size()); ++d) {
        const PieceSeed& e = sd[z0 + d];
        for (const auto& [j, i] : e.points)
          for (int m = 0; m <= kIntervalOrder; ++m) {
            ws.qt[j].c[m].v[d] += pc.G[0](m, i);
            ws.vt[j].c[m].v[d] += pc.G[1](m, i) / T;
            ws.at[j].c[m].v[d] += pc.G[2](m, i) / (T * T);
          }
        if (e.beta >= 0)
          for (int m = 0; m <= kIntervalOrder; ++m) ws.betat[e.beta / n_bc_].c[m].v[d] = B(m, e.beta % n_bc_);
        if (e.duration)
          for (int j = 0; j < model_.nv(); ++j)
            for (int m = 0; m <= kIntervalOrder; ++m) {
              ws.vt[j].c[m].v[d] = -ws.vt0[j].c[m].a / T;
              ws.at[j].c[m].v[d] = -2.0 * ws.at0[j].c[m].a / T;
            }
      }
    }
    if (!fd_t_.compute(model_t_, ws.data_t, ws.qt, ws.vt, ws.at, ws.betat, ws.targets_t, ws.fdd_t)) return false;
    const SampleView<TaylorJet> view{model_t_, ws.data_t, fd_t_, ws.fdd_t, ws.qt, ws.vt, ws.at, pc.center(), -1, false, false};
    ws.yt.resize(piece_rows_);
    int r = 0;
    for (int t : interval_terms_) {
      terms_[t]->calc(view, ws.yt.segment(r, terms_[t]->dim()));
      r += terms_[t]->dim();
    }
    return true;
  }

  /// \brief Monomial coefficients in τ (rows x (kIntervalOrder + 1)) of the interval rows on piece p;
  /// false with the reason when the force distribution fails there.
  bool piece_monomials(int p, const Eigen::MatrixXd& P, double T, const VectorX& bt, Workspace& ws, Eigen::MatrixXd& C,
                       std::string& error) const {
    C.resize(piece_rows_, kIntervalOrder + 1);
    if (settings_.interval_polynomial == IntervalPolynomial::Chebyshev) {
      try {
        chebyshev_node_rows(p, P, T, bt, false, ws);
      } catch (const EvaluationError& e) {
        error = e.what();
        return false;
      }
      C = ws.Y * cheb_monomial_.transpose();
      return true;
    }
    if (!piece_rows(p, P, T, bt, 0, false, ws)) {
      error = ws.fdd_t.message;
      return false;
    }
    for (int r = 0; r < piece_rows_; ++r)
      for (int m = 0; m <= kIntervalOrder; ++m) C(r, m) = ws.yt[r].c[m].a;
    return true;
  }

  /// Chebyshev pieces: the interval rows (ws.Y, rows x nodes) and their derivatives (ws.node_dX) at the
  /// piece's nodes, by the sample pipeline.
  void chebyshev_node_rows(int p, const Eigen::MatrixXd& P, double T, const VectorX& bt, bool derivatives, Workspace& ws) const {
    const auto& nodes = piece_nodes_[p];
    ws.Y.resize(piece_rows_, static_cast<Eigen::Index>(nodes.size()));
    ws.node_dX.resize(nodes.size());
    for (std::size_t n = 0; n < nodes.size(); ++n) {
      point_rows(nodes[n], -1, interval_terms_, false, piece_vars_[p], P, T, bt, derivatives, ws);
      ws.Y.col(static_cast<Eigen::Index>(n)) = ws.y;
      if (derivatives) ws.node_dX[n] = ws.dX;
    }
  }

  /// Bernstein coefficients of every interval row of piece p into g (and the Jacobian block).
  void evaluate_piece(int p, const Eigen::MatrixXd& P, double T, const VectorX& bt, bool derivatives, Workspace& ws) {
    constexpr int N1 = kIntervalOrder + 1;
    if (settings_.interval_polynomial == IntervalPolynomial::Chebyshev) {
      chebyshev_node_rows(p, P, T, bt, derivatives, ws);
      const int nloc = static_cast<int>(piece_vars_[p].size());
      using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
      for (int r = 0; r < piece_rows_; ++r) {
        g_.segment(piece_row0_[p] + r * N1, N1).noalias() = cheb_bernstein_ * ws.Y.row(r).transpose();
        if (!derivatives) continue;
        ws.row_dX.resize(N1, nloc);
        for (int n = 0; n < N1; ++n) ws.row_dX.row(n) = ws.node_dX[n].row(r);
        // Rows r*N1 + i of the piece, each nloc entries in the Jacobian: one row-major N1 x nloc block.
        Eigen::Map<RowMajor>(jac_values_.data() + piece_nnz0_[p] + r * N1 * nloc, N1, nloc).noalias() = cheb_bernstein_ * ws.row_dX;
      }
      return;
    }
    const int nloc = static_cast<int>(piece_vars_[p].size());
    for (int z0 = 0; z0 < (derivatives ? nloc : 1); z0 += kJetWidth) {
      if (!piece_rows(p, P, T, bt, z0, derivatives, ws))
        throw EvaluationError("piece " + std::to_string(p) + " (s in [" + std::to_string(pieces_[p].s0) + ", " +
                              std::to_string(pieces_[p].s1) + "]): " + ws.fdd_t.message);
      for (int r = 0; r < piece_rows_; ++r) {
        const TaylorJet& y = ws.yt[r];
        for (int i = 0; i < N1; ++i) {
          const int row = r * N1 + i;
          if (z0 == 0) {
            double val = 0.0;
            for (int m = 0; m < N1; ++m) val += bernstein_(i, m) * y.c[m].a;
            g_[piece_row0_[p] + row] = val;
          }
          if (!derivatives) continue;
          const int e0 = piece_nnz0_[p] + row * nloc;
          for (int d = 0; d < kJetWidth && z0 + d < nloc; ++d) {
            double dv = 0.0;
            for (int m = 0; m < N1; ++m) dv += bernstein_(i, m) * y.c[m].v[d];
            jac_values_[e0 + z0 + d] = dv;
          }
        }
      }
    }
  }

  Model model_;
  ModelTpl<Jet> model_j_;
  std::vector<Contact> contacts_;
  std::vector<std::string> constant_;
  VectorX targets_;
  MotionProblemSettings settings_;
  KnotVector knots_;
  ControlPointParameterization param_;
  ForceDistribution fd_;
  ForceDistributionTpl<Jet> fd_j_;
  ModelTpl<TaylorJet> model_t_;
  ForceDistributionTpl<TaylorJet> fd_t_;
  std::vector<Evaluation> modes_;
  std::vector<IntervalPiece> pieces_;
  std::set<int> piece_spans_;     ///< knot spans covered by pieces
  std::vector<int> sample_span_;  ///< knot span of every sample
  Eigen::MatrixXd bernstein_;
  std::vector<int> interval_terms_, piece_row0_, piece_nnz0_;
  int piece_rows_ = 0;  ///< interval rows per piece before the Bernstein expansion
  std::vector<std::vector<int>> piece_vars_;
  std::vector<std::vector<PieceSeed>> piece_seeds_;
  std::vector<Eigen::MatrixXd> piece_beta_;  ///< Taylor pieces: table of β(s) over a contact's β control points
  std::vector<std::vector<Sample>> piece_nodes_;  ///< Chebyshev pieces: their nodes as samples
  Eigen::MatrixXd cheb_monomial_, cheb_bernstein_;  ///< node values -> monomial / Bernstein coefficients
  Eigen::MatrixXd gram_;
  std::vector<Sample> samples_;
  std::vector<std::shared_ptr<ConstraintTerm>> terms_;
  std::vector<std::shared_ptr<IntegrandTerm>> integrands_;
  VectorX integrand_values_;
  SplineLinearBounds vel_;
  int n_ctrl_vars_ = 0, n_beta_ = 0, n_vars_ = 0;
  int n_bc_ = 1;                             ///< β control points per contact
  std::shared_ptr<const KnotVector> beta_knots_;  ///< when n_bc_ > 1
  std::vector<double> beta_breaks_;               ///< its interior knots (pieces are cut there too)
  // layout
  bool layout_valid_ = false;
  int n_rows_ = 0, n_sample_rows_ = 0, lin_nnz0_ = 0;
  std::vector<int> sample_rows_, sample_row0_, sample_nnz0_;
  std::vector<std::vector<int>> sample_terms_;  ///< per sample: the terms with grid rows there
  std::vector<std::vector<int>> local_vars_;
  std::vector<int> jac_rows_, jac_cols_;
  std::vector<double> lin_entries_;
  std::vector<RowInfo> row_info_;
  VectorX g_lo_, g_hi_;
  // evaluation cache
  VectorX cached_x_, g_, jac_values_, grad_;
  bool cached_derivatives_ = false, cached_ok_ = false;
  std::string cached_error_;
  double cost_ = 0.0;
  Eigen::Vector3d cost_terms_ = Eigen::Vector3d::Zero();
  std::vector<std::unique_ptr<Workspace>> workspaces_;
};

}  // namespace nlp
}  // namespace mcmotion
