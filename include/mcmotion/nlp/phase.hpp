#pragma once
/// \file
/// \brief One contact phase of a motion (paper eqs. 1–2 over one contact set) as a sparse NLP block: a
/// facade over its decision vector (decision_vector.hpp), its samples (sample_grid.hpp), its terms
/// (term_set.hpp), its sample pipeline (sample_pipeline.hpp), its row layout (row_layout.hpp) and its rows
/// over pieces (interval_rows.hpp). It evaluates its cost, its constraint rows and their exact first and
/// second derivatives at its own variables, caching the last point and spreading the samples over threads
/// (one workspace per thread; each sample writes its own block, so results do not depend on the thread
/// count). Columns and rows are the phase's own (0-based); MotionProblem (motion_problem.hpp) places the
/// phases of a motion side by side and adds the junction rows between them. A one-phase MotionProblem is
/// exactly one Phase.
///
/// The problem is generic: its terms are what the formulation adds. paper_terms.hpp adds the paper's
/// (eq. 5 placement and friction, torque limits, eq. 14 cost). Cost = Σ_integrands weight · T Σ_k w_k L(s_k)
/// (Gauss–Legendre on every knot span) + Σ_trajectory costs weight · c(P, T). Constraints: the terms'
/// rows at the samples or over pieces, and the exact linear velocity bounds of the spline (convex hull,
/// for all t). Joint position limits are bounds on the control points.

#include <exception>
#include <thread>

#include "mcmotion/nlp/hessian_layout.hpp"
#include "mcmotion/nlp/interval_rows.hpp"
#include "mcmotion/nlp/parameters.hpp"
#include "mcmotion/nlp/problem.hpp"
#include "mcmotion/nlp/sample_hessian.hpp"
#include "mcmotion/nlp/terms.hpp"
#include "mcmotion/trajectory/trajectory.hpp"

namespace mcmotion {
namespace nlp {

struct MotionProblemSettings {
  int degree = 5;
  int n_ctrl = 10;
  int nodes_per_span = 3;  ///< Gauss–Legendre samples per knot span
  double duration_min = 0.2, duration_max = 20.0;
  bool optimize_beta = true;
  double beta_min = 0.05, beta_max = 20.0;
  /// 1: one constant β per contact (the paper); n > 1: β_c(s) a clamped uniform B-spline of degree
  /// min(3, n − 1) with n control points per contact, each within [beta_min, beta_max] (so β(s) is too)
  int beta_control_points = 1;
  bool velocity_limits = true;  ///< exact spline velocity bounds from the model's velocity limits
  int threads = 1;
  int interval_pieces = 1;  ///< pieces per knot span in interval mode
  /// how a piece's rows become polynomials (interval_rows.hpp): Taylor series or Chebyshev interpolation
  IntervalPolynomial interval_polynomial = IntervalPolynomial::Taylor;
  double interval_equality_tolerance = 1e-3;  ///< |residual| bound of an equality row in interval mode

  DecisionSettings decision() const {
    return {optimize_beta, beta_min, beta_max, beta_control_points, duration_min, duration_max};
  }
  IntervalSettings interval() const { return {interval_pieces, interval_polynomial, interval_equality_tolerance}; }
};

/// The settings of one phase (the name MotionProblemSettings is kept for code written before phases).
using PhaseSettings = MotionProblemSettings;

class Phase : public Problem {
 public:

  /// \param constant_torque coordinates held at `targets` by the force distribution (eq. 7)
  /// \param boundary per-coordinate end conditions (fixed / tied control points); empty for none
  Phase(const Model& model, std::vector<Contact> contacts, std::vector<std::string> constant_torque,
                Eigen::VectorXd targets, MotionProblemSettings settings,
                std::vector<CoordinateConditions> boundary = {})
      : settings_(checked(settings)),
        pipeline_(model, std::move(contacts), std::move(constant_torque), std::move(targets)), hessian_(pipeline_),
        X_(model.nv(), KnotVector::clamped_uniform(settings.degree, settings.n_ctrl), boundary,
           pipeline_.distribution().n_contacts(), settings.decision()),
        grid_(X_, settings.nodes_per_span), interval_(X_, settings.interval()) {
    if (settings.velocity_limits) velocity_rows_ = velocity_bounds(X_.knots(), model.velocity_limit());
  }

  // The formulation.
  /// \brief Adds a cost integrand weight · ∫ L dt.
  void add_integrand(std::shared_ptr<IntegrandTerm> term) {
    terms_.integrands.push_back(std::move(term));
    cached_x_.resize(0);
    second_order_checked_ = false;  // it may have no second derivatives
  }
  /// \brief Adds a cost weight · c(P, T) (trajectory_costs.hpp).
  void add_trajectory_cost(std::shared_ptr<TrajectoryCost> term) {
    terms_.trajectory_costs.push_back(std::move(term));
    cached_x_.resize(0);
    hessian_valid_ = false;  // its entries join the Hessian's structure (the rows do not change)
  }
  /// \brief Adds a constraint term (call before solving), imposed at the samples or over the pieces.
  void add_constraint(std::shared_ptr<ConstraintTerm> term, Evaluation evaluation = Evaluation::Grid) {
    terms_.add(std::move(term), evaluation);
    for (const auto& [contact, at_end] : unloaded_)
      if (terms_.constraints.back()->unload(contact, at_end)) changed_at_ends_.insert(terms_.size() - 1);
    layout_valid_ = false;
  }
  /// \brief Contact `contact` carries zero force at the phase's end (`at_end`) or start: tells every term
  /// (ConstraintTerm::unload), now and when added later. The event rows that hold the force at zero are
  /// the caller's (MotionProblem adds ZeroContactForce). Throws if the phase has no such contact.
  void unload(const std::string& contact, bool at_end) {
    const auto& cs = contacts();
    if (std::none_of(cs.begin(), cs.end(), [&](const Contact& c) { return c.name == contact; }))
      throw std::invalid_argument("motion problem: no contact called '" + contact + "' to unload");
    unloaded_.push_back({contact, at_end});
    for (int t = 0; t < terms_.size(); ++t)
      if (terms_.constraints[t]->unload(contact, at_end)) changed_at_ends_.insert(t);
    layout_valid_ = false;
  }
  /// \brief Passive joint moments τ_p(q, q̇) in this phase (multibody/passive_torques.hpp, on this phase's
  /// model): the force distribution and the terms then see D − τ_p, so Γ is the actuators' (muscles', FES')
  /// share, and a constant-torque joint's total moment is its target plus τ_p. Call before solving.
  void set_passive_torques(PassiveTorques passive) {
    pipeline_.set_passive(std::move(passive));
    cached_x_.resize(0);
  }
  const PassiveTorques& passive_torques() const { return pipeline_.passive(); }
  /// \brief Holds the actuator torque Γ_k of each named coordinate at its target (± tolerance, N·m) at every
  /// sample, by a constraint term (HeldTorqueConstraint): for a passive or stimulated joint whose row the
  /// contacts cannot carry in the closed form (contact/constant_torque_rank.hpp), the NLP then moves the
  /// limb as the underactuated mechanism it is. The coordinates must be actuated here (not a base or
  /// constant-torque row of the distribution, not held already). Call before adding the paper's terms (they
  /// leave held coordinates out of the torque cost and limits). \param targets size = names.size()
  void hold_torques(const std::vector<std::string>& names, const Eigen::VectorXd& targets, double tolerance = 0.0) {
    if (targets.size() != static_cast<Eigen::Index>(names.size()))
      throw std::invalid_argument("motion problem: " + std::to_string(targets.size()) + " held torques for " +
                                  std::to_string(names.size()) + " coordinates");
    if (!(tolerance >= 0.0) || !std::isfinite(tolerance))
      throw std::invalid_argument("motion problem: held-torque tolerance must be >= 0 and finite");
    std::vector<int> coords;
    const std::vector<int> unact = unactuated_coordinates();
    for (std::size_t i = 0; i < names.size(); ++i) {
      const int k = model().idx_v(names[i]);
      if (std::find(unact.begin(), unact.end(), k) != unact.end() ||
          std::find(coords.begin(), coords.end(), k) != coords.end())
        throw std::invalid_argument("motion problem: cannot hold the torque of '" + names[i] +
                                    "': it is a base or constant-torque row, or held already");
      if (!std::isfinite(targets[static_cast<Eigen::Index>(i)]))
        throw std::invalid_argument("motion problem: held torque of '" + names[i] + "' is not finite");
      coords.push_back(k);
    }
    held_.insert(held_.end(), coords.begin(), coords.end());
    add_constraint(std::make_shared<HeldTorqueConstraint>(model(), coords, targets, tolerance));
  }
  /// Coordinates whose actuator torque is not free: the distribution's base and constant-torque rows, then
  /// the held ones (hold_torques).
  std::vector<int> unactuated_coordinates() const {
    std::vector<int> out = distribution().row_coordinates();
    out.insert(out.end(), held_.begin(), held_.end());
    return out;
  }
  /// The coordinates held by trajectory constraints (hold_torques).
  const std::vector<int>& held_coordinates() const { return held_; }
  /// The contacts unloaded at an end of the phase: (name, at_end).
  const std::vector<std::pair<std::string, bool>>& unloaded() const { return unloaded_; }
  // Static parameters (parameters.hpp). Their columns belong to the owner (MotionProblem, after every
  // phase's): an evaluation point of a phase with coupled rows is [X_k, θ] (point_size()).
  /// \brief The number of static parameters of the owner (set by MotionProblem::add_parameter).
  void set_parameter_count(int n) {
    if (n < n_parameters_) throw std::invalid_argument("motion problem: parameters cannot be removed");
    n_parameters_ = n;
    cached_x_.resize(0);
  }
  int n_parameters() const { return n_parameters_; }
  /// \brief Row `row` of every constraint term called `term` gets + coefficient · θ_parameter at every
  /// sample and on every piece where the term has rows, and in evaluate_at. Throws std::invalid_argument for
  /// an unknown term, a row out of range, a parameter out of range or a coefficient that is zero or not
  /// finite. Call MotionProblem::couple_parameter (it names the parameter); the phase only keeps the rows.
  void couple_parameter(const std::string& term, int row, int parameter, double coefficient) {
    if (parameter < 0 || parameter >= n_parameters_)
      throw std::invalid_argument("motion problem: parameter index " + std::to_string(parameter) + " out of range");
    if (!std::isfinite(coefficient) || coefficient == 0.0)
      throw std::invalid_argument("motion problem: coupling of term '" + term + "' to a parameter: coefficient " +
                                  std::to_string(coefficient) + " must be finite and nonzero");
    bool found = false;
    for (int t = 0; t < terms_.size(); ++t) {
      if (terms_.constraints[t]->name() != term) continue;
      if (row < 0 || row >= terms_.constraints[t]->dim())
        throw std::invalid_argument("motion problem: term '" + term + "' has no row " + std::to_string(row));
      couplings_.push_back({t, row, parameter, coefficient});
      found = true;
    }
    if (!found) throw std::invalid_argument("motion problem: no constraint term called '" + term + "' to couple");
    layout_valid_ = false;
  }
  /// \brief The index in terms() (and in PointValues::terms) of the first constraint term called `name`.
  /// \return -1 if there is none
  int term_index(const std::string& name) const {
    for (std::size_t t = 0; t < terms_.constraints.size(); ++t)
      if (terms_.constraints[t]->name() == name) return static_cast<int>(t);
    return -1;
  }
  /// \brief The row of the first term called `term` whose row_label is `label`.
  /// \return the row (0 ≤ row < that term's dim()), -1 if there is no such term or row
  int term_row(const std::string& term, const std::string& label) const {
    const int t = term_index(term);
    if (t < 0) return -1;
    for (int r = 0; r < terms_.constraints[t]->dim(); ++r)
      if (terms_.constraints[t]->row_label(r) == label) return r;
    return -1;
  }
  const std::vector<ParameterCoupling>& parameter_couplings() const { return couplings_; }
  /// \brief Every coupled row of the layout (sample and piece rows) with its parameter and coefficient.
  const std::vector<ParameterEntry>& parameter_entries() {
    build_layout();
    return parameter_entries_;
  }
  /// \brief Size of an evaluation point: n_variables() + n_parameters().
  int point_size() const { return X_.size() + n_parameters_; }

  /// \brief Switches every term called `name` to grid or interval evaluation. Throws if there is none.
  void set_evaluation(const std::string& name, Evaluation evaluation) {
    terms_.set_evaluation(name, evaluation);
    layout_valid_ = false;
  }
  const std::vector<std::shared_ptr<ConstraintTerm>>& terms() const { return terms_.constraints; }
  const std::vector<std::shared_ptr<IntegrandTerm>>& integrands() const { return terms_.integrands; }
  const std::vector<std::shared_ptr<TrajectoryCost>>& trajectory_costs() const { return terms_.trajectory_costs; }
  const TermSet& term_set() const { return terms_; }
  Evaluation evaluation(int term) const { return terms_.modes[term]; }
  bool has_interval_terms() const { return terms_.has_interval_terms(); }

  // The parts.
  const Model& model() const { return pipeline_.model(); }
  const std::vector<Contact>& contacts() const { return pipeline_.contacts(); }
  const ForceDistribution& distribution() const { return pipeline_.distribution(); }
  const SamplePipeline& pipeline() const { return pipeline_; }
  const DecisionVector& decision() const { return X_; }
  const KnotVector& knots() const { return X_.knots(); }
  const ControlPointParameterization& parameterization() const { return X_.parameterization(); }
  const MotionProblemSettings& settings() const { return settings_; }
  int n_samples() const { return grid_.size(); }
  double sample_time(int k) const { return grid_.points[k].s; }

  // The decision vector (decision_vector.hpp).
  int n_variables() const override { return X_.size(); }
  int duration_index() const { return X_.duration_index(); }
  int beta_index(int contact, int i = 0) const { return X_.beta_index(contact, i); }
  int n_beta_control_points() const { return X_.n_beta_control_points(); }
  Eigen::MatrixXd control_points(const VectorX& x) const { return X_.control_points(x); }
  double duration(const VectorX& x) const { return X_.duration(x); }
  VectorX beta(const VectorX& x) const { return X_.beta(x); }
  VectorX beta_at(const VectorX& x, double s) const { return X_.beta_at(x, s); }
  SplineTrajectory trajectory(const VectorX& x) const {
    return SplineTrajectory(X_.knots(), control_points(x), duration(x));
  }
  VectorX pack(const Eigen::MatrixXd& P, const VectorX& beta, double T) const { return X_.pack(P, beta, T); }
  /// \brief Bounds of X (±inf where free).
  void variable_bounds(VectorX& lo, VectorX& hi) const override { X_.bounds(model(), lo, hi); }

  // The rows (row_layout.hpp).
  const RowLayout& layout() {
    build_layout();
    return layout_;
  }
  int n_constraints() override { return layout().n_rows; }
  /// \brief Row bounds (±inf where free).
  void constraint_bounds(VectorX& lo, VectorX& hi) override {
    lo = layout().lower;
    hi = layout_.upper;
  }
  /// \brief Sparsity of the constraint Jacobian (row, column), fixed.
  void jacobian_structure(std::vector<int>& rows, std::vector<int>& cols) override {
    rows = layout().jac_rows;
    cols = layout_.jac_cols;
  }
  int jacobian_nnz() override { return static_cast<int>(layout().jac_rows.size()); }
  const std::vector<RowInfo>& row_info() { return layout().rows; }
  int n_linear_rows() const { return static_cast<int>(velocity_rows_.A.rows()); }
  std::vector<std::string> row_keys() override { return layout().keys(terms_); }
  /// \brief Rows of each constraint term by name, and "linear" for the velocity rows.
  std::map<std::string, int> rows_per_group() override {
    std::map<std::string, int> out;
    for (const auto& ri : row_info()) ++out[terms_.constraints[ri.term]->name()];
    if (n_linear_rows()) out["linear"] = n_linear_rows();
    return out;
  }

  /// \brief Counts the rebuilds of the row and Hessian layouts (after building them): an owner that places
  /// this phase's rows and entries among others re-places them when it changes.
  int revision() {
    build_layout();
    return revision_;
  }

  // The exact Hessian of the Lagrangian (sample_hessian.hpp, hessian_layout.hpp).
  /// \brief Sparsity of σ∇²f + Σ λ_i ∇²g_i, lower triangle (row ≥ column), fixed. Throws
  /// std::invalid_argument when the problem has rows over pieces (no second derivatives there).
  void hessian_structure(std::vector<int>& rows, std::vector<int>& cols) override {
    rows = hessian_layout().rows;
    cols = hessian_layout_.cols;
  }
  int hessian_nnz() override { return hessian_layout().nnz(); }
  /// \brief Empty if the exact Hessian is available (grid rows only; every term, integrand and trajectory
  /// cost with second derivatives), else why not. Decided by one evaluation at x, kept until the formulation
  /// changes; a point that cannot be evaluated decides nothing (empty, not kept).
  std::string exact_hessian_unavailable(const VectorX& x) override {
    if (hessian_valid_ && second_order_checked_) return second_order_reason_;
    try {
      VectorX h;
      lagrangian_hessian(x, 1.0, VectorX::Ones(n_constraints()), h);
      second_order_reason_.clear();
    } catch (const EvaluationError&) {
      return {};
    } catch (const std::invalid_argument& e) {
      second_order_reason_ = e.what();
    }
    second_order_checked_ = hessian_valid_;  // false when the layout itself failed: checked again next time
    return second_order_reason_;
  }
  /// \brief σ∇²f(x) + Σ λ_i ∇²g_i(x) in the order of hessian_structure. Throws EvaluationError if a point
  /// fails, std::invalid_argument if a term, integrand or trajectory cost has no second derivatives.
  void lagrangian_hessian(const VectorX& x, double sigma, const VectorX& lambda, VectorX& values) override {
    const HessianLayout& hl = hessian_layout();
    check_point(x);
    if (lambda.size() != layout_.n_rows)
      throw std::invalid_argument("motion problem: lagrangian_hessian: lambda has the wrong size");
    const Motion m = X_.unpack(x);
    const int ns = n_samples();
    std::vector<Eigen::MatrixXd> local(ns);
    if (std::exception_ptr e =
            for_each_point(ns, [&](int k, Workspace& w) { hessian_sample(k, m, sigma, lambda, w, local[k]); }))
      std::rethrow_exception(e);
    values.setZero(hl.nnz());
    for (int k = 0; k < ns; ++k) {  // in sample order: independent of the thread count
      const int n = static_cast<int>(local[k].rows());
      int e = 0;
      for (int a = 0; a < n; ++a)
        for (int b = 0; b <= a; ++b) values[hl.sample_entries[k][e++]] += local[k](a, b);
    }
    std::vector<Eigen::Triplet<double>> entries;
    for (std::size_t c = 0; c < terms_.trajectory_costs.size(); ++c) {
      terms_.trajectory_costs[c]->hessian(m.P, m.T, entries);
      if (entries.size() != hl.cost_entries[c].size())
        throw std::logic_error("trajectory cost '" + terms_.trajectory_costs[c]->name() +
                               "': hessian() changed its entries");
      const double w = sigma * terms_.trajectory_costs[c]->weight();
      for (std::size_t i = 0; i < entries.size(); ++i)
        if (hl.cost_entries[c][i].first >= 0)
          values[hl.cost_entries[c][i].first] += w * hl.cost_entries[c][i].second * entries[i].value();
    }
  }

  // Evaluation at X (cached for the last X). Each throws EvaluationError if a point fails.
  double cost(const VectorX& x) override {
    evaluate(x, false);
    return cost_;
  }
  /// \brief The cost terms at the last evaluated X as (name, weighted value): the integrands, then the
  /// trajectory costs, in the order added; they sum to the cost.
  const std::vector<NamedValue>& cost_terms() const { return cost_terms_; }
  std::vector<NamedValue> cost_parts() const override { return cost_terms_; }
  /// \brief Weighted integral of each integrand at the last evaluated X (the order of integrands()).
  const VectorX& integrand_values() const { return integrand_values_; }
  void cost_gradient(const VectorX& x, VectorX& grad) override {
    evaluate(x, true);
    grad = grad_;
  }
  void constraints(const VectorX& x, VectorX& g) override {
    evaluate(x, false);
    g = g_;
  }
  /// \brief Jacobian values in the order of jacobian_structure.
  void constraint_jacobian(const VectorX& x, VectorX& values) override {
    evaluate(x, true);
    values = jac_;
  }
  /// \brief Every term at normalized time s in double (fine-grid checks, outputs); ok = false with the
  /// reason if the force distribution fails there.
  /// x: the phase's variables, followed by θ when the phase has coupled rows (point_size()).
  PointValues evaluate_at(const VectorX& x, double s) const {
    check_point(x);
    PointValues pv = pipeline_.values(s, X_.unpack(x), terms_, X_);
    if (pv.ok)
      for (const auto& c : couplings_)
        if (pv.terms[c.term].size()) pv.terms[c.term][c.row] += c.coefficient * x[X_.size() + c.parameter];
    return pv;
  }

  // Rows over pieces (interval_rows.hpp).
  const std::vector<IntervalPiece>& pieces() const { return interval_.pieces(); }
  const std::set<int>& interval_spans() const { return interval_.spans(); }
  /// \brief Puts pieces (settings.interval_pieces each, or the refined ones already there) on exactly these
  /// knot spans; the interval terms keep grid rows on the other spans. `parent`: see IntervalRows::set_spans.
  void set_interval_spans(const std::set<int>& spans, std::vector<int>* parent = nullptr) {
    interval_.set_spans(X_, spans, parent);
    layout_valid_ = false;
  }
  /// \brief Truncation of the interval rows on every piece, at `points` evenly spread times.
  std::vector<PieceTruncation> interval_truncation(const VectorX& x, int points = 9) {
    build_layout();
    check_point(x);  // the pieces' polynomials leave the parameters' constants out: so do the values here
    const Motion motion = X_.unpack(x);
    return interval_.truncation(parts(), motion, points,
                                [&](double s) { return pipeline_.values(s, motion, terms_, X_); });
  }
  /// \brief Whether every interval term's truncation on a piece is within that term's tolerance.
  bool within(const PieceTruncation& tr, const TermValue& tolerance) const {
    for (int t : layout_.interval_terms)
      if (!(tr.term_error[t] <= tolerance(terms_.constraints[t]->name()))) return false;
    return true;
  }
  /// \brief Knot spans where some interval row comes within `margin` of its bounds (or beyond), on
  /// `points` + 1 times per span: where rows over pieces matter. Bounds are the optimization bounds.
  std::set<int> near_active_spans(const VectorX& x, double margin, int points = 20) const {
    return near_active_spans(
        x, [margin](const std::string&) { return margin; }, points);
  }
  /// \brief The same with a margin per term (in its rows' units); a negative margin leaves the term out.
  std::set<int> near_active_spans(const VectorX& x, const TermValue& margin, int points = 20) const {
    return nlp::near_active_spans(X_.knots(), terms_, margin, points, [&](double s) { return evaluate_at(x, s); });
  }
  /// \brief Halves every piece whose truncation exceeds `tolerance` (up to `max_per_span` pieces per knot
  /// span); returns how many were split. The rows change: re-solve from x afterwards.
  int refine_intervals(const VectorX& x, double tolerance, int max_per_span = 16, std::vector<int>* parent = nullptr) {
    return refine_intervals(
        x, [tolerance](const std::string&) { return tolerance; }, max_per_span, parent);
  }
  /// \brief The same with a tolerance per term (in its rows' units).
  int refine_intervals(const VectorX& x, const TermValue& tolerance, int max_per_span = 16,
                       std::vector<int>* parent = nullptr) {
    const auto tr = interval_truncation(x);
    const int split = interval_.halve(
        X_.knots(), [&](int p) { return p < static_cast<int>(tr.size()) && !within(tr[p], tolerance); }, max_per_span,
        parent);
    if (split) layout_valid_ = false;
    return split;
  }

 private:
  struct Workspace {
    SamplePipeline::Workspace sample;
    IntervalRows::Workspace piece;
    SampleHessian::Workspace hessian;
    Workspace(const SamplePipeline& p, const SampleHessian& h) : sample(p), piece(p), hessian(p, h) {}
  };

  /// Runs f(k, workspace) for k < n over the threads (point k on thread k mod threads); returns the
  /// exception of the lowest thread that failed, if any.
  template <typename F>
  std::exception_ptr for_each_point(int n, F&& f) {
    const int nthreads = std::max(1, std::min(settings_.threads, n));
    while (static_cast<int>(workspaces_.size()) < nthreads)
      workspaces_.push_back(std::make_unique<Workspace>(pipeline_, hessian_));
    std::vector<std::exception_ptr> errors(nthreads);
    auto work = [&](int tid) {
      try {
        for (int k = tid; k < n; k += nthreads) f(k, *workspaces_[tid]);
      } catch (...) {
        errors[tid] = std::current_exception();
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
      if (e) return e;
    return nullptr;
  }

  const HessianLayout& hessian_layout() {
    build_layout();
    if (!hessian_valid_) {
      second_order_checked_ = false;
      hessian_layout_ = HessianLayout::build(layout_, terms_, X_);
      hessian_valid_ = true;
      ++revision_;
    }
    return hessian_layout_;
  }

  /// Sample k's local Hessian of λ·(its rows) + σ·(its cost T w_k L).
  void hessian_sample(int k, const Motion& m, double sigma, const VectorX& lambda, Workspace& w, Eigen::MatrixXd& out) {
    const Point& pt = grid_.points[k];
    const int rows = layout_.sample_rows[k];
    const PointRequest r{pt,  k, grid_.first(k), grid_.last(k), layout_.sample_terms[k], true, layout_.sample_vars[k],
                         true};
    pipeline_.rows(r, m, terms_, X_, w.sample);
    VectorX W(rows + 1);
    W.head(rows) = lambda.segment(layout_.sample_row0[k], rows);
    W[rows] = sigma * m.T * pt.w;
    hessian_.compute(pipeline_, r, m, terms_, X_, W, sigma * pt.w, w.sample, w.hessian, out);
  }

  /// Throws std::invalid_argument unless x has n_variables() entries (a phase without coupled rows) or
  /// point_size() (its variables, then θ).
  void check_point(const VectorX& x) const {
    if (x.size() == point_size() || (couplings_.empty() && x.size() == X_.size())) return;
    throw std::invalid_argument("motion problem: X has " + std::to_string(x.size()) + " entries, not " +
                                std::to_string(point_size()) + " (the phase's " + std::to_string(X_.size()) +
                                " variables, then its owner's " + std::to_string(n_parameters_) + " parameters)");
  }

  static MotionProblemSettings checked(const MotionProblemSettings& s) {
    if (s.threads < 1) throw std::invalid_argument("motion problem: threads must be >= 1");
    return s;
  }
  ProblemParts parts() const { return ProblemParts{pipeline_, terms_, X_, layout_}; }

  void build_layout() {
    if (layout_valid_) return;
    ++revision_;
    for (int t : changed_at_ends_)
      if (terms_.modes[t] == Evaluation::Interval)
        throw std::invalid_argument("motion problem: term '" + terms_.constraints[t]->name() +
                                    "' has no interval evaluation in a phase where a contact is unloaded at an end "
                                    "(its load reaches zero there): use grid evaluation for it in this phase");
    layout_ = RowLayout::build(terms_, grid_, interval_.pieces(), interval_.spans(), X_, velocity_rows_,
                               settings_.interval_equality_tolerance);
    interval_.prepare(layout_, X_);
    parameter_entries_.clear();
    for (int i = 0; i < layout_.n_point_rows; ++i)
      for (const auto& c : couplings_)
        if (c.term == layout_.rows[i].term && c.row == layout_.rows[i].row)
          parameter_entries_.push_back({i, c.parameter, c.coefficient});
    hessian_valid_ = false;
    g_.setZero(layout_.n_rows);
    jac_.setZero(static_cast<Eigen::Index>(layout_.jac_rows.size()));
    grad_.setZero(X_.size());
    layout_valid_ = true;
    cached_x_.resize(0);
  }

  /// Values (and derivatives) of every sample and piece at X; cached for the last X.
  void evaluate(const VectorX& x, bool derivatives) {
    build_layout();
    check_point(x);
    const bool same = cached_x_.size() == x.size() && cached_x_ == x;
    if (same && (cached_derivatives_ || !derivatives)) {
      if (!cached_ok_) throw EvaluationError(cached_error_);
      return;
    }
    cached_x_ = x;
    cached_derivatives_ = derivatives;
    cached_ok_ = false;
    const Motion m = X_.unpack(x);
    const ProblemParts pp = parts();
    const int ns = n_samples(), np = static_cast<int>(layout_.piece_row0.size());
    std::vector<VectorX> sample_cost(ns), sample_cost_grad(ns);
    if (std::exception_ptr e = for_each_point(ns + np, [&](int k, Workspace& w) {
          if (k < ns) evaluate_sample(k, m, derivatives, w.sample, sample_cost[k], sample_cost_grad[k]);
          else interval_.evaluate(k - ns, pp, m, derivatives, w.sample, w.piece, g_, jac_);
        })) {
      try {
        std::rethrow_exception(e);
      } catch (const std::exception& ex) {
        cached_error_ = ex.what();
      }
      throw EvaluationError(cached_error_);
    }
    // Cost, summed in sample order (independent of the thread count).
    integrand_values_.setZero(static_cast<Eigen::Index>(terms_.integrands.size()));
    if (derivatives) grad_.setZero(X_.size());
    for (int k = 0; k < ns; ++k) {
      integrand_values_ += sample_cost[k];
      if (derivatives)
        for (std::size_t i = 0; i < layout_.sample_vars[k].size(); ++i)
          grad_[layout_.sample_vars[k][i]] += sample_cost_grad[k][i];
    }
    cost_terms_.clear();
    for (std::size_t t = 0; t < terms_.integrands.size(); ++t)
      cost_terms_.push_back({terms_.integrands[t]->name(), integrand_values_[static_cast<Eigen::Index>(t)]});
    cost_ = integrand_values_.sum();
    const ControlPointParameterization& param = X_.parameterization();
    double grad_T = 0.0;  // the costs' T derivatives, summed before they join the integrands' (rounding as one term)
    for (const auto& tc : terms_.trajectory_costs) {
      Eigen::MatrixXd dP;
      double dT = 0.0;
      const double w = tc->weight(), value = w * tc->value(m.P, m.T, derivatives ? &dP : nullptr, &dT);
      cost_terms_.push_back({tc->name(), value});
      cost_ += value;
      if (!derivatives) continue;
      for (int j = 0; j < param.n_coordinates(); ++j)
        for (int i = 0; i < param.n_ctrl(); ++i) {
          const int v = param.variable(j, i);
          if (v >= 0) grad_[v] += w * dP(j, i);
        }
      grad_T += w * dT;
    }
    if (derivatives) grad_[X_.duration_index()] += grad_T;
    // Linear rows: A [p; T] with p the control points flattened coordinate-major.
    if (velocity_rows_.A.rows()) {
      VectorX z(param.n_coordinates() * param.n_ctrl() + 1);
      for (int j = 0; j < param.n_coordinates(); ++j)
        z.segment(j * param.n_ctrl(), param.n_ctrl()) = m.P.row(j).transpose();
      z[z.size() - 1] = m.T;
      g_.tail(velocity_rows_.A.rows()) = velocity_rows_.A * z;
      if (derivatives)
        for (std::size_t e = 0; e < layout_.linear_entries.size(); ++e)
          jac_[layout_.linear_nnz0 + static_cast<int>(e)] = layout_.linear_entries[e];
    }
    for (const auto& e : parameter_entries_) g_[e.row] += e.coefficient * x[X_.size() + e.parameter];
    cached_ok_ = true;
  }

  /// Sample k's rows into g (and its Jacobian block); its cost T w_k L and gradient into cost, cost_grad.
  void evaluate_sample(int k, const Motion& m, bool derivatives, SamplePipeline::Workspace& ws, VectorX& cost,
                       VectorX& cost_grad) {
    const Point& pt = grid_.points[k];
    const int rows = layout_.sample_rows[k];
    const std::vector<int>& vars = layout_.sample_vars[k];
    pipeline_.rows(PointRequest{pt, k, grid_.first(k), grid_.last(k), layout_.sample_terms[k], true, vars, derivatives},
                   m, terms_, X_, ws);
    g_.segment(layout_.sample_row0[k], rows) = ws.y.head(rows);
    cost = m.T * pt.w * ws.integrand;
    if (!derivatives) return;
    int e = layout_.sample_nnz0[k];
    for (int r = 0; r < rows; ++r)
      for (std::size_t c = 0; c < vars.size(); ++c) jac_[e++] = ws.dX(r, c);
    cost_grad = m.T * pt.w * ws.dX.row(rows).transpose();
    cost_grad[DecisionVector::local_column(vars, X_.duration_index())] += pt.w * ws.y[rows];
  }

  MotionProblemSettings settings_;
  SamplePipeline pipeline_;
  SampleHessian hessian_;
  DecisionVector X_;
  SampleGrid grid_;
  IntervalRows interval_;
  TermSet terms_;
  SplineLinearBounds velocity_rows_;
  bool layout_valid_ = false, hessian_valid_ = false, second_order_checked_ = false;
  std::string second_order_reason_;
  RowLayout layout_;
  HessianLayout hessian_layout_;
  // Evaluation cache
  VectorX cached_x_, g_, jac_, grad_, integrand_values_;
  bool cached_derivatives_ = false, cached_ok_ = false;
  std::string cached_error_;
  double cost_ = 0.0;
  std::vector<NamedValue> cost_terms_;
  std::vector<std::unique_ptr<Workspace>> workspaces_;
  std::vector<std::pair<std::string, bool>> unloaded_;  ///< (contact, at_end)
  std::vector<int> held_;  ///< coordinates held by HeldTorqueConstraint (hold_torques)
  int n_parameters_ = 0;   ///< the owner's static parameters (their values follow X_k in a point)
  std::vector<ParameterCoupling> couplings_;
  std::vector<ParameterEntry> parameter_entries_;  ///< coupled rows of the layout (build_layout)
  int revision_ = 0;                                     ///< counts the rebuilds of the row or Hessian layout
  std::set<int> changed_at_ends_;                        ///< terms that changed their rows for an unload
};

}  // namespace nlp
}  // namespace mcmotion
