#pragma once
/// \file
/// \brief A motion made of contact phases as one sparse NLP (docs/nlp.md, "Phases"): the phases
/// (phase.hpp) side by side, X = [X_0, X_1, …] with X_k = [P^k, β^k, T_k], their rows one after the other,
/// then the junction rows between consecutive phases (junction.hpp) and the total-duration row. Phases
/// couple only through the junction rows, so the Jacobian and the Hessian stay block-banded. The cost is
/// the sum of the phases' costs. Events at a junction (release at zero load, touch-down on the placement)
/// are rows of the phases (events.hpp) added here.
///
/// Static parameters θ (parameters.hpp) follow every phase's variables: X = [X_0, …, X_{K−1}, θ]. Their
/// Jacobian entries (the couplings' constants) follow the junction rows' entries; their cost joins the
/// phases' ("parameter | name"), and its curvature is on the Hessian's diagonal.
///
/// One phase is exactly today's single-phase problem: the one-phase constructor builds it, and every
/// value, structure and key is the phase's own, to the bit (without parameters). With several phases, row keys, messages and
/// cost parts are prefixed "phase k | " (k from 0) and junction rows are keyed "junction k | …".

#include <algorithm>
#include <limits>
#include <memory>

#include "mcmotion/nlp/events.hpp"
#include "mcmotion/nlp/junction.hpp"
#include "mcmotion/nlp/multipliers.hpp"
#include "mcmotion/nlp/phase.hpp"
#include "mcmotion/nlp/time_map.hpp"

namespace mcmotion {
namespace nlp {

class MotionProblem : public Problem {
 public:
  // Names of the single-phase problem's nested types, kept for code written against it.
  using EvaluationError = nlp::EvaluationError;
  using PointValues = nlp::PointValues;
  using RowInfo = nlp::RowInfo;
  using PieceTruncation = nlp::PieceTruncation;
  using TermValue = nlp::TermValue;

  /// \brief A one-phase problem (the arguments of Phase).
  /// \param constant_torque coordinates held at `targets` by the force distribution (eq. 7)
  /// \param boundary per-coordinate end conditions (fixed / tied control points); empty for none
  MotionProblem(const Model& model, std::vector<Contact> contacts, std::vector<std::string> constant_torque,
                Eigen::VectorXd targets, MotionProblemSettings settings,
                std::vector<CoordinateConditions> boundary = {}) {
    phases_.push_back(std::make_unique<Phase>(model, std::move(contacts), std::move(constant_torque),
                                              std::move(targets), settings, std::move(boundary)));
    col0_ = {0, phases_[0]->n_variables()};
  }

  /// \brief Appends a phase after the last one, joined to it by `junction` (its continuity and events).
  /// Throws std::invalid_argument naming the phase and the field: a phase whose constant-torque joint is
  /// not in a closed chain with its contacts, bad duration bounds, another model, another number of
  /// coordinates, an event naming a contact that does not end or start there, end conditions on both
  /// sides of the junction for the same derivative of a coordinate.
  /// \return the new phase (add its terms there)
  Phase& add_phase(const Junction& junction, const Model& model, std::vector<Contact> contacts,
                   std::vector<std::string> constant_torque, Eigen::VectorXd targets, MotionProblemSettings settings,
                   std::vector<CoordinateConditions> boundary = {}) {
    const int k = n_phases();  // the new phase
    const std::string where = "phase " + std::to_string(k) + ": ";
    const Phase& prev = *phases_.back();
    if (model.nv() != prev.model().nv())
      throw std::invalid_argument(where + "a junction between phases of different sizes: " +
                                  std::to_string(model.nv()) + " coordinates after " +
                                  std::to_string(prev.model().nv()));
    if (!same_model(model, prev.model()))
      throw std::invalid_argument(where + "model '" + model.name + "' differs from phase 0's ('" +
                                  phases_[0]->model().name + "'): phases must share one model");
    if (!(junction.force_scale >= 0.0) || !std::isfinite(junction.force_scale))
      throw std::invalid_argument(where + "junction force_scale must be >= 0 and finite");
    if (!(junction.release_tolerance >= 0.0) || !std::isfinite(junction.release_tolerance))
      throw std::invalid_argument(where + "junction release_tolerance must be >= 0 and finite");
    const std::vector<CoordinateConditions> bc = boundary;
    std::unique_ptr<Phase> next;
    try {
      next = std::make_unique<Phase>(model, std::move(contacts), std::move(constant_torque), std::move(targets),
                                     settings, std::move(boundary));
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(where + e.what());
    }
    next->set_parameter_count(n_parameters());
    check_events(junction, prev, *next, k);
    check_end_conditions(prev, bc, k);
    Phase& earlier = *phases_.back();
    phases_.push_back(std::move(next));
    col0_.push_back(col0_.back() + phases_.back()->n_variables());
    junctions_.push_back(junction);
    add_events(junction, earlier, *phases_.back());
    add_junction_rows(k - 1);
    structure_valid_ = false;
    return *phases_.back();
  }

  /// \brief Bounds on the whole motion's duration Σ T_k (a linear row). Throws if empty or negative, or
  /// out of reach of the phases' own bounds.
  void set_total_duration_bounds(double lo, double hi) {
    double min_sum = 0.0, max_sum = 0.0;
    for (const auto& p : phases_) {
      min_sum += p->settings().duration_min;
      max_sum += p->settings().duration_max;
    }
    if (!(lo >= 0.0) || !(hi >= lo) || !std::isfinite(lo) || std::isnan(hi))
      throw std::invalid_argument("motion problem: total duration bounds [" + std::to_string(lo) + ", " +
                                  std::to_string(hi) + "] are empty or negative");
    if (hi < min_sum || lo > max_sum)
      throw std::invalid_argument("motion problem: total duration bounds [" + std::to_string(lo) + ", " +
                                  std::to_string(hi) + "] miss the phases' own range [" + std::to_string(min_sum) +
                                  ", " + std::to_string(max_sum) + "]");
    total_bounds_ = {lo, hi};
    has_total_bounds_ = true;
    structure_valid_ = false;
  }

  // Static parameters (parameters.hpp).
  /// \brief Adds a static parameter shared by every phase (and by those added later); its column follows
  /// every phase's and the earlier parameters' (parameter_column). Throws std::invalid_argument
  /// for a bad parameter (check_parameter) or a name already used.
  /// \return its index
  int add_parameter(const Parameter& p) {
    check_parameter(p);
    if (parameter_index(p.name) >= 0)
      throw std::invalid_argument("motion problem: parameter '" + p.name + "' is already defined");
    parameters_.push_back(p);
    for (auto& ph : phases_) ph->set_parameter_count(n_parameters());
    parameter_costs_.clear();
    structure_valid_ = false;
    return n_parameters() - 1;
  }
  int n_parameters() const { return static_cast<int>(parameters_.size()); }
  const std::vector<Parameter>& parameters() const { return parameters_; }
  /// \return the index of the parameter called `name`, -1 if none
  int parameter_index(const std::string& name) const {
    for (int p = 0; p < n_parameters(); ++p)
      if (parameters_[p].name == name) return p;
    return -1;
  }
  /// \return the column of parameter p in X
  int parameter_column(int p) const { return col0_.back() + p; }
  /// \return θ at x (size n_parameters())
  VectorX parameter_values(const VectorX& x) const {
    check_size(x);
    return x.tail(n_parameters());
  }
  /// \return the initial values of the parameters (Parameter::initial)
  VectorX initial_parameters() const {
    VectorX t(n_parameters());
    for (int p = 0; p < n_parameters(); ++p) t[p] = parameters_[p].initial;
    return t;
  }
  /// \brief Row `row` of phase k's terms called `term` gets + coefficient · θ of parameter `parameter`
  /// (parameters.hpp). Throws std::invalid_argument naming what is unknown.
  void couple_parameter(int k, const std::string& term, int row, const std::string& parameter, double coefficient) {
    const int p = parameter_index(parameter);
    if (p < 0) throw std::invalid_argument("motion problem: no parameter called '" + parameter + "'");
    if (k < 0 || k >= n_phases()) throw std::invalid_argument("motion problem: no phase " + std::to_string(k));
    try {
      phase(k).couple_parameter(term, row, p, coefficient);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(prefix(k) + e.what());
    }
    structure_valid_ = false;
  }
  /// \brief The same, for the row whose label (ConstraintTerm::row_label) is `label`.
  void couple_parameter(int k, const std::string& term, const std::string& label, const std::string& parameter,
                        double coefficient) {
    if (k < 0 || k >= n_phases()) throw std::invalid_argument("motion problem: no phase " + std::to_string(k));
    const int row = phase(k).term_row(term, label);
    if (row < 0)
      throw std::invalid_argument(prefix(k) + "term '" + term + "' has no row labelled '" + label + "'");
    couple_parameter(k, term, row, parameter, coefficient);
  }
  /// \brief Phase k's evaluation point at x: its variables, followed by θ when the problem has parameters
  /// (Phase::point_size; what Phase::evaluate_at and the phase's reports take).
  VectorX phase_point(const VectorX& x, int k) const {
    check_size(x);
    if (parameters_.empty()) return phase_variables(x, k);
    VectorX out(phase(k).point_size());
    out << x.segment(phase_column(k), phase(k).n_variables()), x.tail(n_parameters());
    return out;
  }

  /// \brief The same passive joint moments in every phase (Phase::set_passive_torques).
  void set_passive_torques(const PassiveTorques& passive) {
    for (auto& p : phases_) p->set_passive_torques(passive);
  }

  // The phases.
  int n_phases() const { return static_cast<int>(phases_.size()); }
  Phase& phase(int k) { return *phases_.at(static_cast<std::size_t>(k)); }
  const Phase& phase(int k) const { return *phases_.at(static_cast<std::size_t>(k)); }
  const std::vector<Junction>& junctions() const { return junctions_; }
  /// \brief First column of phase k in X (k = n_phases(): the size of X).
  int phase_column(int k) const { return col0_.at(static_cast<std::size_t>(k)); }
  /// \brief Phase k's variables in x.
  VectorX phase_variables(const VectorX& x, int k) const {
    check_size(x);
    return x.segment(phase_column(k), phase(k).n_variables());
  }
  /// \brief X from every phase's variables, in order, then the parameters' initial values.
  VectorX join(const std::vector<VectorX>& phase_x) const {
    if (static_cast<int>(phase_x.size()) != n_phases())
      throw std::invalid_argument("motion problem: join: " + std::to_string(phase_x.size()) + " vectors for " +
                                  std::to_string(n_phases()) + " phases");
    VectorX x(n_variables());
    for (int k = 0; k < n_phases(); ++k) {
      if (phase_x[k].size() != phase(k).n_variables())
        throw std::invalid_argument("motion problem: join: phase " + std::to_string(k) + " has " +
                                    std::to_string(phase(k).n_variables()) + " variables, not " +
                                    std::to_string(phase_x[k].size()));
      x.segment(phase_column(k), phase_x[k].size()) = phase_x[k];
    }
    x.tail(n_parameters()) = initial_parameters();
    return x;
  }
  /// \brief Row range [first, first + count) of phase k's rows.
  std::pair<int, int> phase_rows(int k) {
    sync();
    return {row0_.at(static_cast<std::size_t>(k)), phase(k).n_constraints()};
  }
  /// \brief The junction and total-duration rows (after every phase's).
  const std::vector<JunctionRow>& junction_rows() const { return junction_rows_; }
  /// \brief The time map of the motion at x (where each phase starts, t ↦ (phase, s)).
  TimeMap time_map(const VectorX& x) const {
    std::vector<double> T;
    for (int k = 0; k < n_phases(); ++k) T.push_back(x[phase_column(k) + phase(k).duration_index()]);
    return TimeMap(T);
  }
  /// \brief Every term of the phase at time t of the whole motion (at a junction: the later phase).
  PointValues evaluate_at_time(const VectorX& x, double t) const {
    const TimeMap::Location l = time_map(x).locate(t);
    return phase(l.phase).evaluate_at(phase_point(x, l.phase), l.s);
  }
  /// \brief A warm start `start` (its x, and its multipliers when they have this problem's sizes) with
  /// phase k's block replaced by a solution `single` of `single_problem`, a one-phase problem built like
  /// phase k (its boundary conditions may differ: x goes through the control points, β and T): its x, its
  /// bound multipliers when the variables match one to one, and the multipliers of the rows whose keys
  /// phase k has.
  SolveResult place_phase_solution(const SolveResult& start, int k, MotionProblem& single_problem,
                                   const SolveResult& single) {
    check_size(start.x);
    if (single_problem.n_phases() != 1 || single.x.size() != single_problem.n_variables())
      throw std::invalid_argument("motion problem: place_phase_solution: need a solution of a one-phase problem");
    Phase& p = phase(k);
    const Phase& q = single_problem.phase(0);
    if (q.model().nv() != p.model().nv() || q.knots().n_ctrl() != p.knots().n_ctrl() ||
        q.knots().degree() != p.knots().degree())
      throw std::invalid_argument("motion problem: place_phase_solution: phase " + std::to_string(k) +
                                  " has another spline (coordinates, degree or control points)");
    SolveResult out = start;
    const int n = n_variables(), m = n_constraints(), c0 = phase_column(k), nk = p.n_variables();
    if (out.z_lower.size() != n || out.z_upper.size() != n || out.lambda.size() != m) {
      out.z_lower.setZero(n);
      out.z_upper.setZero(n);
      out.lambda.setZero(m);
    }
    const VectorX beta = q.decision().n_beta_variables() == p.decision().n_beta_variables()
                             ? q.beta(single.x)
                             : VectorX::Ones(p.decision().n_contacts());
    const VectorX placed = p.pack(q.control_points(single.x), beta, q.duration(single.x));
    out.x.segment(c0, nk) = placed;
    const bool same_variables = q.n_variables() == nk && placed == single.x;
    if (same_variables && single.z_lower.size() == nk && single.z_upper.size() == nk) {
      out.z_lower.segment(c0, nk) = single.z_lower;
      out.z_upper.segment(c0, nk) = single.z_upper;
    }
    if (single.lambda.size() == single_problem.n_constraints()) {
      const SolveResult carried = carry_multipliers(single, single_problem.row_keys(), p.row_keys());
      out.lambda.segment(phase_rows(k).first, p.n_constraints()) = carried.lambda;
    }
    return out;
  }

  // Problem (problem.hpp).
  int n_variables() const override { return col0_.back() + n_parameters(); }
  int n_constraints() override {
    sync();
    return n_rows_;
  }
  void variable_bounds(VectorX& lo, VectorX& hi) const override {
    if (single()) return phases_[0]->variable_bounds(lo, hi);
    lo.resize(n_variables());
    hi.resize(n_variables());
    for (int k = 0; k < n_phases(); ++k) {
      VectorX l, h;
      phase(k).variable_bounds(l, h);
      lo.segment(phase_column(k), l.size()) = l;
      hi.segment(phase_column(k), h.size()) = h;
    }
    for (int p = 0; p < n_parameters(); ++p) {
      lo[parameter_column(p)] = parameters_[p].lower;
      hi[parameter_column(p)] = parameters_[p].upper;
    }
  }
  void constraint_bounds(VectorX& lo, VectorX& hi) override {
    if (single()) return phases_[0]->constraint_bounds(lo, hi);
    sync();
    lo = lower_;
    hi = upper_;
  }
  double cost(const VectorX& x) override {
    if (single()) return phases_[0]->cost(x);
    check_size(x);
    double f = 0.0;
    for_each_phase(x, [&](int k, const VectorX& xk) {
      const double fk = phase(k).cost(xk);
      f = k == 0 ? fk : f + fk;
    });
    parameter_costs_.clear();
    for (int p = 0; p < n_parameters(); ++p) {
      const Parameter& par = parameters_[p];
      if (par.weight == 0.0 && par.regularization == 0.0) continue;
      parameter_costs_.push_back({"parameter | " + par.name, par.cost(x[parameter_column(p)])});
      f += parameter_costs_.back().second;
    }
    return f;
  }
  void cost_gradient(const VectorX& x, VectorX& grad) override {
    if (single()) return phases_[0]->cost_gradient(x, grad);
    check_size(x);
    grad.resize(n_variables());
    VectorX gk;
    for_each_phase(x, [&](int k, const VectorX& xk) {
      phase(k).cost_gradient(xk, gk);
      grad.segment(phase_column(k), gk.size()) = gk;
    });
    for (int p = 0; p < n_parameters(); ++p) grad[parameter_column(p)] = parameters_[p].cost_slope(x[parameter_column(p)]);
  }
  void constraints(const VectorX& x, VectorX& g) override {
    if (single()) return phases_[0]->constraints(x, g);
    check_size(x);
    sync();
    g.resize(n_rows_);
    VectorX gk;
    for_each_phase(x, [&](int k, const VectorX& xk) {
      phase(k).constraints(xk, gk);
      g.segment(row0_[k], gk.size()) = gk;
    });
    for (std::size_t r = 0; r < junction_rows_.size(); ++r) g[junction_row0_ + static_cast<int>(r)] = junction_rows_[r].value(x);
  }
  void jacobian_structure(std::vector<int>& rows, std::vector<int>& cols) override {
    if (single()) return phases_[0]->jacobian_structure(rows, cols);
    sync();
    rows = jac_rows_;
    cols = jac_cols_;
  }
  int jacobian_nnz() override {
    if (single()) return phases_[0]->jacobian_nnz();
    sync();
    return static_cast<int>(jac_rows_.size());
  }
  void constraint_jacobian(const VectorX& x, VectorX& values) override {
    if (single()) return phases_[0]->constraint_jacobian(x, values);
    check_size(x);
    sync();
    values.resize(static_cast<Eigen::Index>(jac_rows_.size()));
    int e = 0;
    VectorX jk;
    for_each_phase(x, [&](int k, const VectorX& xk) {
      phase(k).constraint_jacobian(xk, jk);
      values.segment(e, jk.size()) = jk;
      e += static_cast<int>(jk.size());
    });
    for (const auto& row : junction_rows_)
      for (const auto& entry : row.gradient(x)) values[e++] = entry.second;
    for (double a : parameter_jac_values_) values[e++] = a;
  }
  void hessian_structure(std::vector<int>& rows, std::vector<int>& cols) override {
    if (single()) return phases_[0]->hessian_structure(rows, cols);
    sync_hessian();
    rows = hess_rows_;
    cols = hess_cols_;
  }
  int hessian_nnz() override {
    if (single()) return phases_[0]->hessian_nnz();
    sync_hessian();
    return static_cast<int>(hess_rows_.size());
  }
  void lagrangian_hessian(const VectorX& x, double sigma, const VectorX& lambda, VectorX& values) override {
    if (single()) return phases_[0]->lagrangian_hessian(x, sigma, lambda, values);
    check_size(x);
    sync_hessian();
    if (lambda.size() != n_rows_)
      throw std::invalid_argument("motion problem: lagrangian_hessian: lambda has the wrong size");
    values.setZero(static_cast<Eigen::Index>(hess_rows_.size()));
    VectorX hk;
    for_each_phase(x, [&](int k, const VectorX& xk) {  // each phase's entries are its own: assigned
      phase(k).lagrangian_hessian(xk, sigma, lambda.segment(row0_[k], phase(k).n_constraints()), hk);
      for (Eigen::Index e = 0; e < hk.size(); ++e) values[phase_hess_map_[k][e]] = hk[e];
    });
    for (std::size_t r = 0; r < junction_rows_.size(); ++r) {
      const double l = lambda[junction_row0_ + static_cast<int>(r)];
      const auto h = junction_rows_[r].hessian(x);
      for (std::size_t e = 0; e < h.size(); ++e) values[junction_hess_map_[r][e]] += l * std::get<2>(h[e]);
    }
    for (const auto& [p, e] : parameter_hess_map_) values[e] += sigma * 2.0 * parameters_[p].regularization;
  }
  std::string exact_hessian_unavailable(const VectorX& x) override {
    if (single()) return phases_[0]->exact_hessian_unavailable(x);
    for (int k = 0; k < n_phases(); ++k) {
      const std::string why = phase(k).exact_hessian_unavailable(phase_point(x, k));
      if (!why.empty()) return "phase " + std::to_string(k) + ": " + why;
    }
    return {};
  }
  std::vector<std::string> row_keys() override {
    if (single()) return phases_[0]->row_keys();
    sync();
    std::vector<std::string> keys;
    for (int k = 0; k < n_phases(); ++k)
      for (const auto& key : phase(k).row_keys()) keys.push_back(key_prefix(k) + key);
    for (const auto& row : junction_rows_) keys.push_back(row.key);
    return keys;
  }
  /// \brief The phases' cost parts at their last evaluated points, "phase k | name" with several phases.
  std::vector<NamedValue> cost_parts() const override {
    if (single()) return phases_[0]->cost_parts();
    std::vector<NamedValue> out;
    for (int k = 0; k < n_phases(); ++k)
      for (const auto& [name, value] : phase(k).cost_parts())
        out.push_back({key_prefix(k) + name, value});
    out.insert(out.end(), parameter_costs_.begin(), parameter_costs_.end());
    return out;
  }
  /// \brief Rows of each constraint term summed over the phases; "linear"; "junction position",
  /// "junction velocity", "junction acceleration", "junction beta"; "total duration".
  std::map<std::string, int> rows_per_group() override {
    if (single()) return phases_[0]->rows_per_group();
    std::map<std::string, int> out;
    for (int k = 0; k < n_phases(); ++k)
      for (const auto& [name, n] : phase(k).rows_per_group()) out[name] += n;
    for (const auto& row : junction_rows_) ++out[group_of(row.key)];
    return out;
  }

  // One phase: the phase's own interface (throws std::logic_error with several phases: use phase(k)).
  void add_integrand(std::shared_ptr<IntegrandTerm> term) { only("add_integrand").add_integrand(std::move(term)); }
  void add_trajectory_cost(std::shared_ptr<TrajectoryCost> term) {
    only("add_trajectory_cost").add_trajectory_cost(std::move(term));
  }
  void add_constraint(std::shared_ptr<ConstraintTerm> term, Evaluation evaluation = Evaluation::Grid) {
    only("add_constraint").add_constraint(std::move(term), evaluation);
  }
  /// \brief Switches every term called `name` to grid or interval evaluation, in every phase that has one.
  /// Throws if no phase has it.
  void set_evaluation(const std::string& name, Evaluation evaluation) {
    if (single()) return phases_[0]->set_evaluation(name, evaluation);
    if (std::none_of(phases_.begin(), phases_.end(), [&](const auto& p) { return p->term_index(name) >= 0; }))
      throw std::invalid_argument("motion problem: no constraint term called '" + name + "'");
    for (auto& p : phases_)
      if (p->term_index(name) >= 0) p->set_evaluation(name, evaluation);
  }
  const std::vector<std::shared_ptr<ConstraintTerm>>& terms() const { return only("terms").terms(); }
  const std::vector<std::shared_ptr<IntegrandTerm>>& integrands() const { return only("integrands").integrands(); }
  const std::vector<std::shared_ptr<TrajectoryCost>>& trajectory_costs() const {
    return only("trajectory_costs").trajectory_costs();
  }
  const TermSet& term_set() const { return only("term_set").term_set(); }
  Evaluation evaluation(int term) const { return only("evaluation").evaluation(term); }
  /// Whether some phase imposes a term over pieces.
  bool has_interval_terms() const {
    return std::any_of(phases_.begin(), phases_.end(), [](const auto& p) { return p->has_interval_terms(); });
  }
  /// The model (every phase's).
  const Model& model() const { return phases_[0]->model(); }
  const std::vector<Contact>& contacts() const { return only("contacts").contacts(); }
  const ForceDistribution& distribution() const { return only("distribution").distribution(); }
  const SamplePipeline& pipeline() const { return only("pipeline").pipeline(); }
  const DecisionVector& decision() const { return only("decision").decision(); }
  const KnotVector& knots() const { return only("knots").knots(); }
  const ControlPointParameterization& parameterization() const { return only("parameterization").parameterization(); }
  const MotionProblemSettings& settings() const { return only("settings").settings(); }
  int n_samples() const { return only("n_samples").n_samples(); }
  double sample_time(int k) const { return only("sample_time").sample_time(k); }
  int duration_index() const { return only("duration_index").duration_index(); }
  int beta_index(int contact, int i = 0) const { return only("beta_index").beta_index(contact, i); }
  int n_beta_control_points() const { return only("n_beta_control_points").n_beta_control_points(); }
  Eigen::MatrixXd control_points(const VectorX& x) const { return only("control_points").control_points(x); }
  /// The whole motion's duration Σ T_k.
  double duration(const VectorX& x) const {
    if (single()) return phases_[0]->duration(x);
    return time_map(x).duration();
  }
  VectorX beta(const VectorX& x) const { return only("beta").beta(x); }
  VectorX beta_at(const VectorX& x, double s) const { return only("beta_at").beta_at(x, s); }
  SplineTrajectory trajectory(const VectorX& x) const { return only("trajectory").trajectory(x); }
  VectorX pack(const Eigen::MatrixXd& P, const VectorX& beta, double T) const { return only("pack").pack(P, beta, T); }
  const RowLayout& layout() { return only("layout").layout(); }
  const std::vector<RowInfo>& row_info() { return only("row_info").row_info(); }
  int n_linear_rows() const { return only("n_linear_rows").n_linear_rows(); }
  const std::vector<NamedValue>& cost_terms() const { return only("cost_terms").cost_terms(); }
  const VectorX& integrand_values() const { return only("integrand_values").integrand_values(); }
  PointValues evaluate_at(const VectorX& x, double s) const { return only("evaluate_at").evaluate_at(x, s); }
  const std::vector<IntervalPiece>& pieces() const { return only("pieces").pieces(); }
  const std::set<int>& interval_spans() const { return only("interval_spans").interval_spans(); }
  void set_interval_spans(const std::set<int>& spans, std::vector<int>* parent = nullptr) {
    only("set_interval_spans").set_interval_spans(spans, parent);
  }
  std::vector<PieceTruncation> interval_truncation(const VectorX& x, int points = 9) {
    return only("interval_truncation").interval_truncation(x, points);
  }
  bool within(const PieceTruncation& tr, const TermValue& tolerance) const {
    return only("within").within(tr, tolerance);
  }
  std::set<int> near_active_spans(const VectorX& x, double margin, int points = 20) const {
    return only("near_active_spans").near_active_spans(x, margin, points);
  }
  std::set<int> near_active_spans(const VectorX& x, const TermValue& margin, int points = 20) const {
    return only("near_active_spans").near_active_spans(x, margin, points);
  }
  int refine_intervals(const VectorX& x, double tolerance, int max_per_span = 16, std::vector<int>* parent = nullptr) {
    return only("refine_intervals").refine_intervals(x, tolerance, max_per_span, parent);
  }
  int refine_intervals(const VectorX& x, const TermValue& tolerance, int max_per_span = 16,
                       std::vector<int>* parent = nullptr) {
    return only("refine_intervals").refine_intervals(x, tolerance, max_per_span, parent);
  }

 private:
  bool single() const { return phases_.size() == 1 && !has_total_bounds_ && parameters_.empty(); }
  const Phase& only(const char* what) const {
    if (phases_.size() != 1)
      throw std::logic_error(std::string("motion problem: ") + what + " is per phase in a problem of " +
                             std::to_string(phases_.size()) + " phases: use phase(k)");
    return *phases_[0];
  }
  Phase& only(const char* what) { return const_cast<Phase&>(static_cast<const MotionProblem*>(this)->only(what)); }
  std::string prefix(int k) const { return "phase " + std::to_string(k) + " | "; }
  /// The prefix of phase k's row keys and cost parts: none in a one-phase problem (with parameters or total
  /// bounds, its keys stay the phase's, so multipliers carry over from a problem without them).
  std::string key_prefix(int k) const { return n_phases() == 1 ? std::string() : prefix(k); }
  static std::string group_of(const std::string& key) {
    // "junction k | position | …" -> "junction position"; "total duration" as is
    const auto a = key.find(" | ");
    if (a == std::string::npos) return key;
    const auto b = key.find(" | ", a + 3);
    return "junction " + key.substr(a + 3, b == std::string::npos ? std::string::npos : b - a - 3);
  }
  void check_size(const VectorX& x) const {
    if (x.size() != n_variables())
      throw std::invalid_argument("motion problem: X has " + std::to_string(x.size()) + " entries, not " +
                                  std::to_string(n_variables()));
  }
  /// Runs f(k, phase k's point) for every phase in order; an EvaluationError is rethrown naming the phase.
  template <typename F>
  void for_each_phase(const VectorX& x, F&& f) {
    for (int k = 0; k < n_phases(); ++k) {
      try {
        f(k, phase_point(x, k));
      } catch (const EvaluationError& e) {
        throw EvaluationError(prefix(k) + e.what());
      }
    }
  }
  static bool same_model(const Model& a, const Model& b) {
    if (a.nv() != b.nv() || a.nq() != b.nq() || a.nbodies() != b.nbodies()) return false;
    if (scalar_value(a.total_mass()) != scalar_value(b.total_mass())) return false;
    for (int k = 0; k < a.nv(); ++k)
      if (a.coordinate_name(k) != b.coordinate_name(k)) return false;
    return true;
  }
  static bool has_contact(const Phase& p, const std::string& name) {
    return std::any_of(p.contacts().begin(), p.contacts().end(), [&](const Contact& c) { return c.name == name; });
  }
  static void check_events(const Junction& j, const Phase& a, const Phase& b, int k) {
    const std::string where = "phase " + std::to_string(k) + ": junction with phase " + std::to_string(k - 1) + ": ";
    for (const auto& c : j.release) {
      if (!has_contact(a, c) || has_contact(b, c))
        throw std::invalid_argument(where + "release '" + c + "': " +
                                    (has_contact(a, c) ? "the contact goes on in the next phase"
                                                       : "no such contact in phase " + std::to_string(k - 1)) +
                                    " (a released contact ends at the junction)");
    }
    for (const auto& c : j.touch_down) {
      if (!has_contact(b, c) || has_contact(a, c))
        throw std::invalid_argument(where + "touch_down '" + c + "': " +
                                    (has_contact(b, c) ? "the contact is already there in the previous phase"
                                                       : "no such contact in phase " + std::to_string(k)) +
                                    " (a touch-down contact starts at the junction)");
    }
  }
  /// Both sides of a junction conditioning the same derivative of a coordinate make its rows redundant.
  static void check_end_conditions(const Phase& a, const std::vector<CoordinateConditions>& bc, int k) {
    const auto& pa = a.parameterization();
    for (std::size_t j = 0; j < bc.size(); ++j) {
      const EndCondition& s = bc[j].start;
      // the earlier phase's end, read back from its control points: fixed last point / tied last points
      const int m = pa.n_ctrl(), J = static_cast<int>(j);
      const bool a_pos = pa.variable(J, m - 1) < 0;
      const bool a_vel = pa.variable(J, m - 1) == pa.variable(J, m - 2);
      const bool a_acc = a_vel && pa.variable(J, m - 2) == pa.variable(J, m - 3);
      const char* clash = (s.position && a_pos) ? "position" : (s.zero_velocity && a_vel) ? "velocity"
                                                           : (s.zero_acceleration && a_acc) ? "acceleration"
                                                                                            : nullptr;
      if (clash)
        throw std::invalid_argument("phase " + std::to_string(k) + ": coordinate '" + a.model().coordinate_name(J) +
                                    "' has a start condition on its " + clash +
                                    " and phase " + std::to_string(k - 1) +
                                    " an end condition on it: the junction's continuity ties them, keep one");
    }
  }
  /// The event rows of a junction into its phases.
  void add_events(const Junction& j, Phase& a, Phase& b) {
    const double weight = scalar_value(model().weight());
    const double scale = j.force_scale > 0.0 ? j.force_scale : std::max(weight, 1e-12);
    for (const auto& c : j.release) {
      a.add_constraint(std::make_shared<ZeroContactForce>(a.distribution(), c, true, scale, j.release_tolerance));
      a.unload(c, true);
    }
    if (j.hold_contacts) a.add_constraint(std::make_shared<EndPlacement>(a.contacts(), true));
    for (const auto& c : j.touch_down) {
      const auto& cs = b.contacts();
      b.add_constraint(std::make_shared<EndPlacement>(
          std::vector<Contact>{*std::find_if(cs.begin(), cs.end(), [&](const Contact& x) { return x.name == c; })},
          false));
      if (j.touch_down_unloaded) {
        b.add_constraint(std::make_shared<ZeroContactForce>(b.distribution(), c, false, scale, j.release_tolerance));
        b.unload(c, false);
      }
    }
  }
  /// The rows of junction i (between phase i and i + 1).
  void add_junction_rows(int i) {
    const Phase &a = phase(i), &b = phase(i + 1);
    const DecisionVector &Xa = a.decision(), &Xb = b.decision();
    const Eigen::MatrixXd Fa = Xa.parameterization().control_points(VectorX::Zero(Xa.n_control_point_variables()));
    const Eigen::MatrixXd Fb = Xb.parameterization().control_points(VectorX::Zero(Xb.n_control_point_variables()));
    const int ca = phase_column(i), cb = phase_column(i + 1);
    const std::string head = "junction " + std::to_string(i) + " | ";
    const int top = static_cast<int>(junctions_[i].continuity);
    static const char* names[3] = {"position", "velocity", "acceleration"};
    for (int o = 0; o <= top; ++o)
      for (int j = 0; j < model().nv(); ++j) {
        JunctionRow r;
        r.key = head + names[o] + " | " + model().coordinate_name(j);
        r.order = o;
        spline_end_weights(Xa, Fa, j, 1.0, o, ca, r.left, r.left_constant);
        spline_end_weights(Xb, Fb, j, 0.0, o, cb, r.right, r.right_constant);
        r.T_left = ca + Xa.duration_index();
        r.T_right = cb + Xb.duration_index();
        if (o == 0 && r.left.empty() && r.right.empty())
          throw std::invalid_argument("phase " + std::to_string(i + 1) + ": coordinate '" +
                                      model().coordinate_name(j) + "' is fixed on both sides of the junction");
        junction_rows_.push_back(std::move(r));
      }
    if (!junctions_[i].beta_continuity || (!Xa.optimizes_beta() && !Xb.optimizes_beta())) return;
    for (int c = 0; c < static_cast<int>(a.contacts().size()); ++c) {
      const auto& cs = b.contacts();
      const auto it = std::find_if(cs.begin(), cs.end(), [&](const Contact& x) { return x.name == a.contacts()[c].name; });
      if (it == cs.end()) continue;
      const int cb_index = static_cast<int>(it - cs.begin());
      JunctionRow r;
      r.key = head + "beta | " + a.contacts()[c].name;
      beta_end_weights(Xa, c, 1.0, ca, r.left, r.left_constant);
      beta_end_weights(Xb, cb_index, 0.0, cb, r.right, r.right_constant);
      junction_rows_.push_back(std::move(r));
    }
  }
  static void beta_end_weights(const DecisionVector& X, int contact, double s, int col0,
                               std::vector<std::pair<int, double>>& w, double& constant) {
    w.clear();
    constant = 0.0;
    if (!X.optimizes_beta()) {
      constant = 1.0;  // β = 1 when not optimized
      return;
    }
    const VectorX bw = X.beta_weights(s);
    for (int i = 0; i < bw.size(); ++i)
      if (bw[i] != 0.0) w.push_back({col0 + X.beta_index(contact, i), bw[i]});
  }

  /// Row offsets, bounds and the Jacobian structure, rebuilt when a phase's layout changed.
  void sync() {
    std::vector<int> rev;
    for (auto& p : phases_) rev.push_back(p->revision());
    if (structure_valid_ && rev == revisions_) return;
    revisions_ = rev;
    row0_.clear();
    int rows = 0;
    std::vector<double> lo, hi;
    jac_rows_.clear();
    jac_cols_.clear();
    for (int k = 0; k < n_phases(); ++k) {
      row0_.push_back(rows);
      VectorX l, h;
      phase(k).constraint_bounds(l, h);
      lo.insert(lo.end(), l.data(), l.data() + l.size());
      hi.insert(hi.end(), h.data(), h.data() + h.size());
      std::vector<int> r, c;
      phase(k).jacobian_structure(r, c);
      for (std::size_t e = 0; e < r.size(); ++e) {
        jac_rows_.push_back(r[e] + rows);
        jac_cols_.push_back(c[e] + phase_column(k));
      }
      rows += static_cast<int>(l.size());
    }
    // the total-duration row (re)built here: it depends on nothing but the phases' columns
    junction_rows_.erase(std::remove_if(junction_rows_.begin(), junction_rows_.end(),
                                        [](const JunctionRow& r) { return r.key == "total duration"; }),
                         junction_rows_.end());
    if (has_total_bounds_) {
      JunctionRow r;
      r.key = "total duration";
      for (int k = 0; k < n_phases(); ++k) r.left.push_back({phase_column(k) + phase(k).duration_index(), 1.0});
      junction_rows_.push_back(std::move(r));
    }
    junction_row0_ = rows;
    for (const auto& r : junction_rows_) {
      for (int c : r.columns()) {
        jac_rows_.push_back(rows);
        jac_cols_.push_back(c);
      }
      lo.push_back(r.key == "total duration" ? total_bounds_.first : 0.0);
      hi.push_back(r.key == "total duration" ? total_bounds_.second : 0.0);
      ++rows;
    }
    parameter_jac_values_.clear();  // the couplings' constants, after the junction rows' entries
    for (int k = 0; k < n_phases(); ++k)
      for (const ParameterEntry& e : phase(k).parameter_entries()) {
        jac_rows_.push_back(row0_[k] + e.row);
        jac_cols_.push_back(parameter_column(e.parameter));
        parameter_jac_values_.push_back(e.coefficient);
      }
    n_rows_ = rows;
    lower_ = Eigen::Map<VectorX>(lo.data(), rows);
    upper_ = Eigen::Map<VectorX>(hi.data(), rows);
    structure_valid_ = true;
    hessian_valid_ = false;
  }
  /// The Hessian's structure: the phases' entries (disjoint blocks) and the junction rows' cross entries.
  void sync_hessian() {
    sync();
    for (auto& p : phases_) p->hessian_nnz();  // builds a phase's Hessian layout if needed (a new revision)
    sync();                                    // re-places the rows if one was rebuilt, and drops the Hessian's
    if (hessian_valid_) return;
    std::vector<std::vector<int>> pr(phases_.size()), pc(phases_.size());
    for (int k = 0; k < n_phases(); ++k) phase(k).hessian_structure(pr[k], pc[k]);
    const long long n = n_variables();
    std::vector<long long> keys;
    for (int k = 0; k < n_phases(); ++k)
      for (std::size_t e = 0; e < pr[k].size(); ++e)
        keys.push_back((pr[k][e] + phase_column(k)) * n + pc[k][e] + phase_column(k));
    const VectorX probe = VectorX::Ones(n_variables());  // the structure does not depend on x
    std::vector<std::vector<std::tuple<int, int, double>>> jh;
    for (const auto& r : junction_rows_) {
      jh.push_back(r.hessian(probe));
      for (const auto& e : jh.back()) keys.push_back(std::get<0>(e) * n + std::get<1>(e));
    }
    for (int p = 0; p < n_parameters(); ++p)
      if (parameters_[p].regularization != 0.0) keys.push_back(parameter_column(p) * (n + 1LL));
    std::sort(keys.begin(), keys.end());
    keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
    hess_rows_.clear();
    hess_cols_.clear();
    for (long long key : keys) {
      hess_rows_.push_back(static_cast<int>(key / n));
      hess_cols_.push_back(static_cast<int>(key % n));
    }
    auto index = [&](long long key) {
      return static_cast<int>(std::lower_bound(keys.begin(), keys.end(), key) - keys.begin());
    };
    phase_hess_map_.assign(phases_.size(), {});
    for (int k = 0; k < n_phases(); ++k)
      for (std::size_t e = 0; e < pr[k].size(); ++e)
        phase_hess_map_[k].push_back(index((pr[k][e] + phase_column(k)) * n + pc[k][e] + phase_column(k)));
    junction_hess_map_.assign(junction_rows_.size(), {});
    for (std::size_t r = 0; r < jh.size(); ++r)
      for (const auto& e : jh[r]) junction_hess_map_[r].push_back(index(std::get<0>(e) * n + std::get<1>(e)));
    parameter_hess_map_.clear();
    for (int p = 0; p < n_parameters(); ++p)
      if (parameters_[p].regularization != 0.0) parameter_hess_map_.push_back({p, index(parameter_column(p) * (n + 1LL))});
    hessian_valid_ = true;
  }

  std::vector<std::unique_ptr<Phase>> phases_;
  std::vector<Junction> junctions_;
  std::vector<int> col0_;  ///< first column of each phase, then the size of X
  std::vector<JunctionRow> junction_rows_;
  bool has_total_bounds_ = false;
  std::pair<double, double> total_bounds_{0.0, std::numeric_limits<double>::infinity()};
  // Structure (sync)
  bool structure_valid_ = false, hessian_valid_ = false;
  std::vector<int> revisions_, row0_, jac_rows_, jac_cols_, hess_rows_, hess_cols_;
  int n_rows_ = 0, junction_row0_ = 0;
  VectorX lower_, upper_;
  std::vector<std::vector<int>> phase_hess_map_, junction_hess_map_;
  // Static parameters
  std::vector<Parameter> parameters_;
  std::vector<double> parameter_jac_values_;             ///< the couplings' constants (sync)
  std::vector<std::pair<int, int>> parameter_hess_map_;  ///< (parameter, Hessian entry) of the regularized ones
  std::vector<NamedValue> parameter_costs_;              ///< at the last cost evaluation
};

}  // namespace nlp
}  // namespace mcmotion
