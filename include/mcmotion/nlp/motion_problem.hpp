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
/// over (q, q̇, q̈, β), then chained to X through the (K+1) active basis functions and T:
///   ∂y/∂p_{j,i} = ∂y/∂q_j b_i + ∂y/∂q̇_j b_i'/T + ∂y/∂q̈_j b_i''/T²,  ∂y/∂T = −(∂y/∂q̇ · q̇ + 2 ∂y/∂q̈ · q̈)/T.
/// The Jacobian structure follows from the B-spline supports. Samples are evaluated in parallel with one
/// workspace per thread; each sample writes its own block, so results do not depend on the thread count.

#include <chrono>
#include <map>
#include <set>
#include <thread>

#include "mcmotion/math/gauss_legendre.hpp"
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
  double unilateral_epsilon = 1.0;  ///< N, minimum normal force
  double friction_scale = 0.0;      ///< N, scale of the friction rows (0: the model's weight)
  double torque_limit_margin = 0.0; ///< samples keep |Γ| ≤ (1 − margin) · limit (between samples: see the report)
  bool velocity_limits = true;      ///< exact spline velocity bounds from the model's velocity limits
  int threads = 1;
  bool placement_every_node = false;  ///< contact placement at every Gauss node (else the middle one of each span)
  bool placement_at_ends = false;     ///< also at s = 0 and s = 1 (leave off when the end postures are fixed)
};

class MotionProblem {
 public:
  using VectorX = Eigen::VectorXd;
  using VectorJ = Eigen::Matrix<Jet, Eigen::Dynamic, 1>;

  /// \param constant_torque coordinates held at `targets` by the force distribution (eq. 7)
  /// \param boundary per-coordinate end conditions (fixed / tied control points); empty for none
  MotionProblem(const Model& model, std::vector<Contact> contacts, std::vector<std::string> constant_torque,
                Eigen::VectorXd targets, MotionProblemSettings settings, std::vector<CoordinateConditions> boundary = {})
      : model_(model), model_j_(model.cast<Jet>()), contacts_(std::move(contacts)), constant_(std::move(constant_torque)),
        targets_(std::move(targets)), settings_(settings),
        knots_(KnotVector::clamped_uniform(settings.degree, settings.n_ctrl)),
        param_(model.nv(), knots_, boundary),
        fd_(model, contacts_, constant_),
        fd_j_(model_j_, cast_contacts(contacts_), constant_) {
    if (targets_.size() != fd_.n_constant_torque())
      throw std::invalid_argument("motion problem: " + std::to_string(targets_.size()) + " target torques for " +
                                  std::to_string(fd_.n_constant_torque()) + " constant-torque joints");
    if (settings.threads < 1) throw std::invalid_argument("motion problem: threads must be >= 1");
    if (!(settings.duration_min > 0.0) || settings.duration_max < settings.duration_min)
      throw std::invalid_argument("motion problem: bad duration bounds");
    gram_ = derivative_gram_matrix(knots_, 3);
    // Samples: s = 0, the Gauss–Legendre nodes of every span, s = 1.
    const GaussLegendre gl(settings.nodes_per_span);
    samples_.push_back({0.0, 0.0, -1, {}});
    for (int span : knots_.spans()) {
      const double lo = knots_[span], h = knots_[span + 1] - lo;
      for (int k = 0; k < gl.nodes.size(); ++k) samples_.push_back({lo + h * gl.nodes[k], h * gl.weights[k], k, {}});
    }
    samples_.push_back({1.0, 0.0, -1, {}});
    for (auto& smp : samples_) basis_derivatives(knots_, smp.s, 2, smp.basis);
    n_ctrl_vars_ = param_.n_free();
    n_beta_ = settings.optimize_beta ? fd_.n_contacts() : 0;
    n_vars_ = n_ctrl_vars_ + n_beta_ + 1;
    // Torque-limited coordinates: every actuated one.
    std::vector<int> actuated;
    const auto& rows = fd_.row_coordinates();
    for (int k = 0; k < model.nv(); ++k)
      if (std::find(rows.begin(), rows.end(), k) == rows.end() && std::isfinite(model.effort_limit()[k])) actuated.push_back(k);
    std::vector<int> cost_coords;
    for (int k = 0; k < model.nv(); ++k)
      if (std::find(rows.begin(), rows.end(), k) == rows.end()) cost_coords.push_back(k);
    add_integrand(std::make_shared<TorqueSquaredIntegrand>(cost_coords, settings.a));
    add_constraint(std::make_shared<ContactPlacementConstraint>(contacts_, settings.placement_every_node, settings.placement_at_ends));
    const double weight = scalar_value(model.total_mass()) * model.gravity().linear.norm();
    add_constraint(std::make_shared<FrictionConstraint>(fd_, settings.unilateral_epsilon,
                                                        settings.friction_scale > 0.0 ? settings.friction_scale : std::max(weight, 1e-12)));
    if (!actuated.empty()) add_constraint(std::make_shared<TorqueLimitConstraint>(model, actuated, settings.torque_limit_margin));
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

  /// \brief Adds a sample constraint term (call before solving).
  void add_constraint(std::shared_ptr<ConstraintTerm> term) {
    terms_.push_back(std::move(term));
    layout_valid_ = false;
  }

  const Model& model() const { return model_; }
  const KnotVector& knots() const { return knots_; }
  const ControlPointParameterization& parameterization() const { return param_; }
  const ForceDistribution& distribution() const { return fd_; }
  const MotionProblemSettings& settings() const { return settings_; }
  int n_variables() const { return n_vars_; }
  int n_samples() const { return static_cast<int>(samples_.size()); }
  double sample_time(int k) const { return samples_[k].s; }
  int duration_index() const { return n_vars_ - 1; }
  int beta_index(int contact) const { return n_ctrl_vars_ + contact; }
  const std::vector<std::shared_ptr<ConstraintTerm>>& terms() const { return terms_; }
  int n_constraints() {
    build_layout();
    return n_rows_;
  }

  /// \brief Control points (n x m) of X.
  Eigen::MatrixXd control_points(const VectorX& x) const { return param_.control_points(x.head(n_ctrl_vars_)); }
  double duration(const VectorX& x) const { return x[duration_index()]; }
  VectorX beta(const VectorX& x) const {
    return settings_.optimize_beta ? VectorX(x.segment(n_ctrl_vars_, n_beta_)) : VectorX::Ones(fd_.n_contacts());
  }
  SplineTrajectory trajectory(const VectorX& x) const { return SplineTrajectory(knots_, control_points(x), duration(x)); }

  /// \brief X from control points, β and T.
  VectorX pack(const Eigen::MatrixXd& P, const VectorX& beta, double T) const {
    VectorX x(n_vars_);
    x.head(n_ctrl_vars_) = param_.free_values(P);
    if (n_beta_) x.segment(n_ctrl_vars_, n_beta_) = beta;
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

  /// \brief Row description for reports: term, sample index, normalized time, row label.
  struct RowInfo {
    int term, sample, row;
  };
  const std::vector<RowInfo>& row_info() {
    build_layout();
    return row_info_;
  }
  int n_linear_rows() const { return static_cast<int>(vel_.A.rows()); }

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
    pv.ok = fd_.compute(model_, data, pv.q, pv.v, pv.a, beta(x), targets_, fdd);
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
      if (t->active(si) || t->check_everywhere()) {
        val.resize(t->dim());
        t->calc(view, val);
      }
      pv.terms.push_back(val);
    }
    return pv;
  }

 private:
  struct Sample {
    double s, w;
    int node;
    BasisValues<double> basis;
  };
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
    VectorJ qj, vj, aj, betaj, targets_j, yj;
    VectorX y;
    Eigen::MatrixXd dy;  ///< rows x (3 nv + n_contacts)
    Workspace(const MotionProblem& p)
        : data(p.model_), fdd(p.fd_), data_j(p.model_j_), fdd_j(p.fd_j_) {}
  };

  static std::vector<ContactTpl<Jet>> cast_contacts(const std::vector<Contact>& c) {
    std::vector<ContactTpl<Jet>> r;
    for (const auto& k : c) r.push_back(k.cast<Jet>());
    return r;
  }

  void build_layout() {
    if (layout_valid_) return;
    const int nv = model_.nv();
    row_info_.clear();
    sample_rows_.assign(samples_.size(), 0);
    sample_row0_.assign(samples_.size(), 0);
    g_lo_.resize(0);
    std::vector<double> lo, hi;
    for (std::size_t k = 0; k < samples_.size(); ++k) {
      sample_row0_[k] = static_cast<int>(lo.size());
      for (std::size_t t = 0; t < terms_.size(); ++t) {
        if (!terms_[t]->active(info(static_cast<int>(k)))) continue;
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
      std::vector<int> vars;
      for (int j = 0; j < nv; ++j)
        for (int i = 0; i <= knots_.degree(); ++i) {
          const int v = param_.variable(j, samples_[k].basis.first + i);
          if (v >= 0) vars.push_back(v);
        }
      for (int c = 0; c < n_beta_; ++c) vars.push_back(n_ctrl_vars_ + c);
      vars.push_back(duration_index());
      std::sort(vars.begin(), vars.end());
      vars.erase(std::unique(vars.begin(), vars.end()), vars.end());
      local_vars_[k] = vars;
      sample_nnz0_[k] = static_cast<int>(jac_rows_.size());
      for (int r = 0; r < sample_rows_[k]; ++r)
        for (int v : vars) {
          jac_rows_.push_back(sample_row0_[k] + r);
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
    const int ns = n_samples(), nthreads = std::min(settings_.threads, ns);
    while (static_cast<int>(workspaces_.size()) < nthreads) workspaces_.push_back(std::make_unique<Workspace>(*this));
    std::vector<VectorX> sample_cost(ns);
    std::vector<VectorX> sample_cost_grad(ns);
    std::vector<std::string> errors(nthreads);
    auto work = [&](int tid) {
      try {
        for (int k = tid; k < ns; k += nthreads) evaluate_sample(k, P, T, bt, derivatives, *workspaces_[tid], sample_cost[k], sample_cost_grad[k]);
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

  void evaluate_sample(int k, const Eigen::MatrixXd& P, double T, const VectorX& bt, bool derivatives, Workspace& ws,
                       VectorX& cost, VectorX& cost_grad) {
    const int nv = model_.nv(), nc = fd_.n_contacts();
    const Sample& smp = samples_[k];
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
    const bool is_first = k == 0, is_last = k + 1 == n_samples();
    const int rows = sample_rows_[k];
    // Values.
    if (!fd_.compute(model_, ws.data, ws.q, ws.v, ws.a, bt, targets_, ws.fdd))
      throw EvaluationError("sample " + std::to_string(k) + " (s = " + std::to_string(smp.s) + "): " + ws.fdd.message);
    {
      const SampleView<double> view{model_, ws.data, fd_, ws.fdd, ws.q, ws.v, ws.a, smp.s, k, is_first, is_last};
      int r = sample_row0_[k];
      for (const auto& t : terms_) {
        if (!t->active(info(k))) continue;
        t->calc(view, g_.segment(r, t->dim()));
        r += t->dim();
      }
    }
    // Integrands: L = Σ weight · L_term; the sample contributes T w_k L.
    cost.resize(static_cast<Eigen::Index>(integrands_.size()));
    double L = 0.0;
    {
      const SampleView<double> view{model_, ws.data, fd_, ws.fdd, ws.q, ws.v, ws.a, smp.s, k, is_first, is_last};
      for (std::size_t t = 0; t < integrands_.size(); ++t) {
        const double l = integrands_[t]->weight() * integrands_[t]->calc(view);
        cost[t] = T * smp.w * l;
        L += l;
      }
    }
    if (!derivatives) return;
    // Jacobian of y = [sample rows; Σ Γ²] w.r.t. z = (q, q̇, q̈, β) by chunks of Jet directions.
    const int nz = 3 * nv + nc;
    ws.dy.resize(rows + 1, nz);
    ws.yj.resize(rows + 1);
    for (int z0 = 0; z0 < nz; z0 += kJetWidth) {
      ws.qj = ws.q.cast<Jet>();
      ws.vj = ws.v.cast<Jet>();
      ws.aj = ws.a.cast<Jet>();
      ws.betaj = bt.cast<Jet>();
      ws.targets_j = targets_.cast<Jet>();
      for (int d = 0; d < kJetWidth && z0 + d < nz; ++d) {
        const int z = z0 + d;
        if (z < nv) ws.qj[z].v[d] = 1.0;
        else if (z < 2 * nv) ws.vj[z - nv].v[d] = 1.0;
        else if (z < 3 * nv) ws.aj[z - 2 * nv].v[d] = 1.0;
        else ws.betaj[z - 3 * nv].v[d] = 1.0;
      }
      if (!fd_j_.compute(model_j_, ws.data_j, ws.qj, ws.vj, ws.aj, ws.betaj, ws.targets_j, ws.fdd_j))
        throw EvaluationError("sample " + std::to_string(k) + ": " + ws.fdd_j.message);
      const SampleView<Jet> view{model_j_, ws.data_j, fd_j_, ws.fdd_j, ws.qj, ws.vj, ws.aj, smp.s, k, is_first, is_last};
      int r = 0;
      for (const auto& t : terms_) {
        if (!t->active(info(k))) continue;
        t->calc(view, ws.yj.segment(r, t->dim()));
        r += t->dim();
      }
      Jet lj(0.0);
      for (const auto& it : integrands_) lj += it->weight() * it->calc(view);
      ws.yj[rows] = lj;
      for (int d = 0; d < kJetWidth && z0 + d < nz; ++d)
        for (int i = 0; i <= rows; ++i) ws.dy(i, z0 + d) = ws.yj[i].v[d];
    }
    // Chain to the local variables of X.
    const auto& vars = local_vars_[k];
    Eigen::MatrixXd dX = Eigen::MatrixXd::Zero(rows + 1, vars.size());
    auto col_of = [&](int v) { return static_cast<int>(std::lower_bound(vars.begin(), vars.end(), v) - vars.begin()); };
    for (int j = 0; j < nv; ++j)
      for (int i = 0; i <= K; ++i) {
        const int v = param_.variable(j, first + i);
        if (v < 0) continue;
        dX.col(col_of(v)) += ws.dy.col(j) * smp.basis.d(0, i) + ws.dy.col(nv + j) * (smp.basis.d(1, i) / T) +
                             ws.dy.col(2 * nv + j) * (smp.basis.d(2, i) / (T * T));
      }
    for (int c = 0; c < n_beta_; ++c) dX.col(col_of(n_ctrl_vars_ + c)) += ws.dy.col(3 * nv + c);
    dX.col(col_of(duration_index())) -= (ws.dy.middleCols(nv, nv) * ws.v + 2.0 * ws.dy.middleCols(2 * nv, nv) * ws.a) / T;
    int e = sample_nnz0_[k];
    for (int r = 0; r < rows; ++r)
      for (std::size_t c = 0; c < vars.size(); ++c) jac_values_[e++] = dX(r, c);
    cost_grad = T * smp.w * dX.row(rows).transpose();
    cost_grad[col_of(duration_index())] += smp.w * L;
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
  Eigen::MatrixXd gram_;
  std::vector<Sample> samples_;
  std::vector<std::shared_ptr<ConstraintTerm>> terms_;
  std::vector<std::shared_ptr<IntegrandTerm>> integrands_;
  VectorX integrand_values_;
  SplineLinearBounds vel_;
  int n_ctrl_vars_ = 0, n_beta_ = 0, n_vars_ = 0;
  // layout
  bool layout_valid_ = false;
  int n_rows_ = 0, n_sample_rows_ = 0, lin_nnz0_ = 0;
  std::vector<int> sample_rows_, sample_row0_, sample_nnz0_;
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
