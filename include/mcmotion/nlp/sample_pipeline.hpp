#pragma once
/// \file
/// \brief The sample pipeline (docs/nlp.md, "The pipeline"): at one point s of the motion,
///   X → (P, β, T) → q(s), q̇ = q'(s)/T, q̈ = q''(s)/T² → D = rnea(q, q̇, q̈) → forces and Γ (eqs. 8–13)
///     → rows of the constraint terms and the integrands,
/// in double for the values, and with their derivatives with respect to the local variables of X.
///
/// Derivatives: y(q, q̇, q̈, β) is differentiated with Jets in chunks of kJetWidth directions over
/// z = (q, q̇, q̈, β) — the dynamics D by their analytic derivatives, seeded into the Jet passes of the
/// kinematics, the force distribution and the terms — then chained to X through the K+1 active basis
/// functions and T:
///   ∂y/∂p_{j,i} = ∂y/∂q_j b_i + ∂y/∂q̇_j b_i'/T + ∂y/∂q̈_j b_i''/T²,  ∂y/∂T = −(∂y/∂q̇ · q̇ + 2 ∂y/∂q̈ · q̈)/T,
///   ∂y/∂β_{c,i} = ∂y/∂β_c w_i(s).

#include <string>
#include <vector>

#include "mcmotion/algorithm/kinematics_derivatives.hpp"
#include "mcmotion/algorithm/rnea_derivatives.hpp"
#include "mcmotion/multibody/passive_torques.hpp"
#include "mcmotion/nlp/point.hpp"
#include "mcmotion/nlp/term_set.hpp"

namespace mcmotion {
namespace nlp {

/// \brief Values at one time, in double (fine-grid checks, outputs): the state, Γ, the forces and each
/// term's rows (empty where the term is not checked).
struct PointValues {
  Eigen::VectorXd q, v, a, tau;
  std::vector<Eigen::Vector3d> forces, world_forces;
  std::vector<Eigen::VectorXd> terms;
  bool ok = false;
  std::string message;
};

/// What one evaluation of a point computes.
struct PointRequest {
  const Point& point;
  int sample;                     ///< grid index, −1 off the grid
  bool first, last;               ///< s = 0, s = 1 of the grid
  const std::vector<int>& terms;  ///< constraint terms whose rows are wanted
  bool with_cost;                 ///< also the integrand sum, as the last row
  const std::vector<int>& vars;   ///< sorted local variables of X (columns of dX)
  bool derivatives;
};

/// \brief The model, contacts and force distribution for each scalar the pipeline runs with (double
/// values, Jet derivatives, Taylor-Jet pieces), and the point evaluation.
class SamplePipeline {
 public:
  using VectorJ = Eigen::Matrix<Jet, Eigen::Dynamic, 1>;

  /// Per-thread buffers of a point evaluation.
  struct Workspace {
    Data data;
    ForceDistributionData fdd;
    DataTpl<Jet> data_j;
    ForceDistributionDataTpl<Jet> fdd_j;
    Eigen::VectorXd q, v, a;
    VectorJ qj, vj, aj, betaj, targets_j, yj, Dj;
    RneaDerivatives rd;  ///< analytic ∂D/∂(q, q̇, q̈) of the point
    Eigen::VectorXd y, integrand;
    Eigen::MatrixXd dy;  ///< rows x (3 nv + n_contacts): ∂y/∂z
    Eigen::MatrixXd dX;  ///< rows x local variables: ∂y/∂X
    explicit Workspace(const SamplePipeline& p)
        : data(p.model_), fdd(p.distribution_), data_j(p.model_j_), fdd_j(p.distribution_j_), rd(p.model_) {}
  };

  /// \param constant_torque coordinates held at `targets` by the force distribution (eq. 7)
  SamplePipeline(const Model& model, std::vector<Contact> contacts, std::vector<std::string> constant_torque,
                 Eigen::VectorXd targets)
      : model_(model), model_j_(model.cast<Jet>()), model_t_(model.cast<TaylorJet>()), contacts_(std::move(contacts)),
        constant_(std::move(constant_torque)), targets_(std::move(targets)), distribution_(model, contacts_, constant_),
        distribution_j_(model_j_, cast_contacts<Jet>(contacts_), constant_),
        distribution_t_(model_t_, cast_contacts<TaylorJet>(contacts_), constant_) {
    if (targets_.size() != distribution_.n_constant_torque())
      throw std::invalid_argument("motion problem: " + std::to_string(targets_.size()) + " target torques for " +
                                  std::to_string(distribution_.n_constant_torque()) + " constant-torque joints");
  }

  const Model& model() const { return model_; }
  const ModelTpl<Jet>& model_jet() const { return model_j_; }
  const std::vector<std::string>& constant_torque() const { return constant_; }
  const ModelTpl<TaylorJet>& model_taylor() const { return model_t_; }
  const ForceDistribution& distribution() const { return distribution_; }
  const ForceDistributionTpl<TaylorJet>& distribution_taylor() const { return distribution_t_; }
  const std::vector<Contact>& contacts() const { return contacts_; }
  const Eigen::VectorXd& targets() const { return targets_; }
  /// The passive joint moments τ_p(q, q̇) (multibody/passive_torques.hpp): the distribution and the terms
  /// see D − τ_p, so Γ is what the actuators supply (for a constant-torque joint: its target).
  const PassiveTorques& passive() const { return passive_; }
  void set_passive(PassiveTorques passive) { passive_ = std::move(passive); }

  /// \brief D = rnea(q, q̇, q̈) − τ_p(q, q̇) into data.tau, with data.oMi and data.J of q (one pass), then
  /// the forces and Γ (ForceDistribution::solve). Any scalar of the pipeline.
  template <typename S>
  bool distribute(const ModelTpl<S>& model, const ForceDistributionTpl<S>& fd, DataTpl<S>& data,
                  const Eigen::Matrix<S, Eigen::Dynamic, 1>& q, const Eigen::Matrix<S, Eigen::Dynamic, 1>& v,
                  const Eigen::Matrix<S, Eigen::Dynamic, 1>& a, const Eigen::Matrix<S, Eigen::Dynamic, 1>& beta, const Eigen::Matrix<S, Eigen::Dynamic, 1>& targets,
                  ForceDistributionDataTpl<S>& out) const {
    rnea_and_jacobians(model, data, q, v, a);
    passive_.subtract<S>(q, v, data.tau);
    return fd.solve(model, data, data.tau, beta, targets, out);
  }

  /// \brief The rows of `r.terms` at a point: values into ws.y (with `with_cost`, the integrand sum as
  /// the last row and the weighted integrands in ws.integrand); with derivatives, ws.dX = ∂y/∂(r.vars).
  void rows(const PointRequest& r, const Motion& m, const TermSet& terms, const DecisionVector& X,
            Workspace& ws) const {
    const Point& pt = r.point;
    const Eigen::VectorXd bt = X.beta_of(m.beta, pt.beta_weights);  // β of each contact at this point
    spline_state(pt, m, ws.q, ws.v, ws.a);
    int rows = 0;
    for (int t : r.terms) rows += terms.constraints[t]->dim();
    const int nrows = rows + (r.with_cost ? 1 : 0);
    const auto where = [&] {
      return (r.sample >= 0 ? "sample " + std::to_string(r.sample) : std::string("point")) +
             " (s = " + std::to_string(pt.s) + "): ";
    };
    if (!distribute(model_, distribution_, ws.data, ws.q, ws.v, ws.a, bt, targets_, ws.fdd))
      throw EvaluationError(where() + ws.fdd.message);
    ws.y.resize(nrows);
    {
      const SampleView<double> view{model_, ws.data, distribution_, ws.fdd,  ws.q,  ws.v,
                                    ws.a,   pt.s,    r.sample,      r.first, r.last};
      constraint_rows(terms, r.terms, view, ws.y);
      if (r.with_cost) ws.y[rows] = integrand_sum(terms, view, &ws.integrand);
    }
    if (!r.derivatives) return;
    differentiate(r, bt, nrows, rows, terms, ws, where);
    chain_to_decision_vector(r, m, X, nrows, ws);
  }

  /// \brief Values at normalized time s in double; every term is evaluated where it is active, where it is
  /// checked everywhere (check_everywhere) or where it is imposed over pieces.
  PointValues values(double s, const Motion& m, const TermSet& terms, const DecisionVector& X) const {
    PointValues pv;
    const Point pt = make_point(X, s);
    spline_state(pt, m, pv.q, pv.v, pv.a);
    Data data(model_);
    ForceDistributionData fdd(distribution_);
    pv.ok = distribute(model_, distribution_, data, pv.q, pv.v, pv.a, X.beta_of(m.beta, pt.beta_weights), targets_,
                       fdd);
    pv.message = fdd.message;
    pv.tau = fdd.tau;
    pv.forces = fdd.forces;
    pv.world_forces = fdd.world_forces;
    if (!pv.ok) return pv;
    const SampleView<double> view{model_, data, distribution_, fdd, pv.q, pv.v, pv.a, s, -1, s == 0.0, s == 1.0};
    const SampleInfo si{s, -1, s == 0.0, s == 1.0, 0, 1};  // a fine-grid point: every term but those tied to the ends
    for (int t = 0; t < terms.size(); ++t) {
      const auto& term = terms.constraints[t];
      Eigen::VectorXd val;
      if (term->active(si) || term->check_everywhere() || terms.modes[t] == Evaluation::Interval) {
        val.resize(term->dim());
        term->calc(view, val);
      }
      pv.terms.push_back(val);
    }
    return pv;
  }

 private:
  /// ws.dy = ∂y/∂z by chunks of Jet directions. D = rnea(q, q̇, q̈) enters through its analytic derivatives
  /// (rnea_derivatives.hpp): each direction seeds D with its column of ∂D/∂q, ∂D/∂q̇ or M, so the Jet passes
  /// never run the RNEA, and chunks without q directions take the kinematics from the double pass.
  template <typename Where>
  void differentiate(const PointRequest& r, const Eigen::VectorXd& bt, int nrows, int rows, const TermSet& terms,
                     Workspace& ws, const Where& where) const {
    const int nv = model_.nv(), nc = distribution_.n_contacts();
    compute_rnea_derivatives(model_, ws.data, ws.q, ws.v, ws.a, ws.rd);
    passive_.subtract_derivatives(ws.q, ws.rd.dtau_dq, ws.rd.dtau_dv);  // of D − τ_p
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
        distribution_j_.compute_frame_effects(model_j_, ws.data_j, ws.fdd_j);
      } else if (z0 < nv + kJetWidth) {  // first chunk without q directions: constant kinematics and effects
        for (int b = 1; b < model_.nbodies(); ++b) ws.data_j.oMi[b] = ws.data.oMi[b].cast<Jet>();
        ws.data_j.J = ws.data.J.cast<Jet>();
        ws.fdd_j.set_effects(ws.fdd, false);
      }
      // Ω was checked by the double solve at this point; the Jet passes skip the test.
      const bool moves_beta = z0 + kJetWidth > 3 * nv;
      const bool ok =
          z0 < nv || moves_beta
              ? distribution_j_.solve_from_effects(model_j_, ws.data_j, ws.Dj, ws.betaj, ws.targets_j, ws.fdd_j, false)
              : distribution_j_.solve_along_dynamics(model_j_, ws.data_j, ws.Dj, ws.betaj, ws.fdd, ws.fdd_j);
      if (!ok) throw EvaluationError(where() + ws.fdd_j.message);
      const SampleView<Jet> view{model_j_, ws.data_j, distribution_j_, ws.fdd_j, ws.qj, ws.vj,
                                 ws.aj,    r.point.s, r.sample,        r.first,  r.last};
      constraint_rows(terms, r.terms, view, ws.yj);
      if (r.with_cost) ws.yj[rows] = integrand_sum(terms, view);
      for (int d = 0; d < kJetWidth && z0 + d < nz; ++d)
        for (int i = 0; i < nrows; ++i) ws.dy(i, z0 + d) = ws.yj[i].v[d];
    }
  }

  /// ws.dX = ∂y/∂X (local columns) from ws.dy (the chain rule of the file comment).
  void chain_to_decision_vector(const PointRequest& r, const Motion& m, const DecisionVector& X, int nrows,
                                Workspace& ws) const {
    const int nv = model_.nv(), nc = distribution_.n_contacts(), K1 = static_cast<int>(r.point.basis.d.cols());
    const BasisValues<double>& b = r.point.basis;
    const double T = m.T;
    ws.dX.setZero(nrows, static_cast<Eigen::Index>(r.vars.size()));
    for (int j = 0; j < nv; ++j)
      for (int i = 0; i < K1; ++i) {
        const int v = X.parameterization().variable(j, b.first + i);
        if (v < 0) continue;
        ws.dX.col(DecisionVector::local_column(r.vars, v)) += ws.dy.col(j) * b.d(0, i) +
                                                              ws.dy.col(nv + j) * (b.d(1, i) / T) +
                                                              ws.dy.col(2 * nv + j) * (b.d(2, i) / (T * T));
      }
    if (X.n_beta_variables())
      for (int c = 0; c < nc; ++c)
        for (int i = 0; i < X.n_beta_control_points(); ++i)
          if (r.point.beta_weights[i] != 0.0)
            ws.dX.col(DecisionVector::local_column(r.vars, X.beta_index(c, i))) +=
                r.point.beta_weights[i] * ws.dy.col(3 * nv + c);
    ws.dX.col(DecisionVector::local_column(r.vars, X.duration_index())) -=
        (ws.dy.middleCols(nv, nv) * ws.v + 2.0 * ws.dy.middleCols(2 * nv, nv) * ws.a) / T;
  }

  Model model_;
  ModelTpl<Jet> model_j_;
  ModelTpl<TaylorJet> model_t_;
  std::vector<Contact> contacts_;
  std::vector<std::string> constant_;
  Eigen::VectorXd targets_;
  PassiveTorques passive_;
  ForceDistribution distribution_;
  ForceDistributionTpl<Jet> distribution_j_;
  ForceDistributionTpl<TaylorJet> distribution_t_;
};

}  // namespace nlp
}  // namespace mcmotion
