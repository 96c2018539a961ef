#pragma once
/// \file
/// \brief The second-order pass of a sample (docs/nlp.md, "Exact Hessian"): the Hessian of
///   φ = Σ_r W_r y_r   (W: the multipliers of the sample's rows, and σ T w_k on its cost row)
/// with respect to the sample's local variables of X, after the first-order pass of sample_pipeline.hpp.
///
/// The rows see z = (q, q̇, q̈, β) only through ξ = (q, D, β), D = rnea(q, q̇, q̈): the kinematics read q,
/// the force distribution reads D and β, the terms read the kinematics, the forces and Γ. Hence
///   ∇²_z φ = Pᵀ H_ξ P + Σ_k μ_k ∇²_z D_k,   P = ∂ξ/∂z = [I 0 0 0; D_q D_q̇ M 0; 0 0 0 I],   μ = ∂φ/∂D:
/// - H_ξ: one pass per direction u of ξ on HessianJet (first order in u, Jet over a chunk of ξ), through the
///   kinematics, the distribution and the terms; only the chunks at or after u's (H_ξ is symmetric); along
///   the D_k the distribution does not read only Γ_k moves, so those passes run the terms alone;
/// - Σ μ_k ∇²D_k: Jet passes over q and q̇ through the analytic (∂D/∂q)ᵀμ, (∂D/∂q̇)ᵀμ, Mμ
///   (rnea_derivatives.hpp); D is affine in q̈, so the q̈q̈ and q̇q̈ blocks vanish.
/// Then to X (each local variable is a short list of (z, coefficient): b_i, b_i'/T, b_i''/T² for a control
/// point, w_i for β, −q̇/T, −2q̈/T for T) with the second-order terms of T
///   ∂²q̇/∂p_{j,i}∂T = −b_i'/T², ∂²q̇/∂T² = 2q̇/T², ∂²q̈/∂p_{j,i}∂T = −2b_i''/T³, ∂²q̈/∂T² = 6q̈/T²,
/// and the cost's factor T (cost_k = T w_k L): ∇²(T L) = T ∇²L + e_T ∇Lᵀ + ∇L e_Tᵀ.
///
/// Terms get q, the kinematics (oMi, J), the forces and Γ as HessianJets. q̇ and q̈ reach them as NaN: a
/// term whose rows read them directly is reported by name (the first-order path has the same contract).

#include <algorithm>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "mcmotion/nlp/sample_pipeline.hpp"

namespace mcmotion {
namespace nlp {

class SampleHessian {
 public:
  using H = HessianJet;
  using VectorH = Eigen::Matrix<H, Eigen::Dynamic, 1>;
  using VectorJ = Eigen::Matrix<Jet, Eigen::Dynamic, 1>;

  /// Per-thread buffers.
  struct Workspace {
    DataTpl<H> data;        ///< kinematics of the passes that move q
    DataTpl<H> data_fixed;  ///< kinematics of q, constant (passes that do not move q)
    ForceDistributionDataTpl<H> fdd, fdd_fixed;
    DataTpl<Jet> data_j;
    RneaDerivativesTpl<Jet> rd_j;
    VectorH q, v, a, D, beta, targets, y;
    VectorJ qj, vj, aj;
    Eigen::MatrixXd Hxi, Hpos, Hz, R, P;
    Eigen::VectorXd gxi, gpos, gz;  ///< ∂φ/∂ξ (from the second-order passes; gpos in pass order), ∂φ/∂z
    std::vector<std::vector<std::pair<int, double>>> columns;  ///< per local variable: (z, ∂z/∂x)
    Workspace(const SamplePipeline& p, const SampleHessian& h)
        : data(h.model_), data_fixed(h.model_), fdd(h.distribution_), fdd_fixed(h.distribution_), data_j(p.model_jet()),
          rd_j(p.model_jet()) {}
  };

  explicit SampleHessian(const SamplePipeline& p)
      : model_(p.model().cast<H>()), distribution_(model_, cast_contacts<H>(p.contacts()), p.constant_torque()) {
    make_order(p);
  }

  /// \brief The local Hessian (r.vars x r.vars, both triangles) of Σ W_r y_r + cost_weight · ∇(T·cost row)
  /// terms, after pipeline.rows(r) with derivatives filled `ws` at the same point and motion.
  /// \param W weights of the rows of r and, last, of the cost row (σ T w_k)
  /// \param cost_t σ w_k: the weight of the cost's T-product terms e_T ∇Lᵀ + ∇L e_Tᵀ
  void compute(const SamplePipeline& p, const PointRequest& r, const Motion& m, const TermSet& terms,
               const DecisionVector& X, const Eigen::VectorXd& W, double cost_t, const SamplePipeline::Workspace& ws,
               Workspace& hw, Eigen::MatrixXd& Hx) const {
    const int nv = p.model().nv(), nc = p.distribution().n_contacts();
    const int nxi = 2 * nv + nc, nz = 3 * nv + nc;
    const Eigen::VectorXd bt = X.beta_of(m.beta, r.point.beta_weights);
    xi_hessian(p, r, terms, W, bt, ws, hw);
    hw.gz = ws.dy.transpose() * W;  // ∂φ/∂z from the first-order pass
    dynamics_curvature(p, ws, hw.gxi.segment(nv, nv), hw);
    // H_z = Pᵀ H_ξ P + R
    hw.P.setZero(nxi, nz);
    hw.P.topLeftCorner(nv, nv).setIdentity();
    hw.P.block(nv, 0, nv, nv) = ws.rd.dtau_dq;
    hw.P.block(nv, nv, nv, nv) = ws.rd.dtau_dv;
    hw.P.block(nv, 2 * nv, nv, nv) = ws.rd.M;
    hw.P.bottomRightCorner(nc, nc).setIdentity();
    hw.Hz.noalias() = hw.P.transpose() * (hw.Hxi * hw.P);
    hw.Hz += hw.R;
    chain_to_decision_vector(p, r, m, X, ws, hw, Hx);
    // The cost's factor T.
    const int rows = static_cast<int>(W.size()) - 1, t = DecisionVector::local_column(r.vars, X.duration_index());
    if (cost_t != 0.0) {
      Hx.col(t) += cost_t * ws.dX.row(rows).transpose();
      Hx.row(t) += cost_t * ws.dX.row(rows);
    }
  }

 private:
  /// hw.Hxi = ∇²_ξ Σ W_r y_r (symmetric), hw.gxi = ∇_ξ. Directions in the order of `order_`: first the D_k
  /// the distribution does not read (k not a base or constant-torque row: D_k reaches the rows only as
  /// Γ_k = D_k − (Jᵀf)_k, so along it only Γ_k moves, by 1, and a pass is the terms alone on the state of its
  /// inner chunk), then β, the distribution's D rows and q; outer u runs with the inner chunks at or after its own.
  void xi_hessian(const SamplePipeline& p, const PointRequest& r, const TermSet& terms, const Eigen::VectorXd& W,
                  const Eigen::VectorXd& bt, const SamplePipeline::Workspace& ws, Workspace& hw) const {
    const int nv = p.model().nv(), nxi = static_cast<int>(order_.size());
    hw.Hpos.setZero(nxi, nxi);  // in positions of order_, permuted into Hxi at the end
    hw.gpos.setZero(nxi);
    hw.y.resize(W.size());
    // Constant kinematics and effects of q, for the passes that do not move q.
    for (int b = 1; b < p.model().nbodies(); ++b) hw.data_fixed.oMi[b] = ws.data.oMi[b].cast<H>();
    hw.data_fixed.J = ws.data.J.cast<H>();
    hw.fdd_fixed.set_effects(ws.fdd, false);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    hw.v = VectorH::Constant(nv, H(nan));
    hw.a = VectorH::Constant(nv, H(nan));
    hw.targets = p.targets().cast<H>();
    // What hw.data and hw.fdd's effects hold: the kinematics of q (constant), of the inner chunk's q
    // directions alone, or of those and an outer q direction. Effects do not move along β or D, so passes
    // whose outer direction is not a q reuse the first two; the solve leaves them untouched.
    enum class Held { Nothing, Fixed, Inner, Outer };
    // The partial chunk (nξ mod 8 directions) comes first: chunk k runs one pass per direction before its end,
    // so the narrow chunk costs fewest passes there (the lift's nξ = 74: 160 passes instead of 193).
    const int first_width = nxi % kJetWidth ? nxi % kJetWidth : kJetWidth;
    for (int b0 = 0, width = first_width; b0 < nxi; b0 += width, width = kJetWidth) {
      bool inner_q = false;
      for (int e = 0; e < width; ++e) inner_q |= order_[b0 + e] < nv;
      Held held = Held::Nothing;
      // outer = −1: the state of the inner chunk alone (c₁ = 0), then the free D_k on it
      for (int u = -1; u < b0 + width; ++u) {
        if (u >= 0 && u < n_free_d_) continue;
        const bool outer_q = u >= 0 && order_[u] < nv;
        hw.q = ws.q.cast<H>();
        hw.D = ws.data.tau.cast<H>();
        hw.beta = bt.cast<H>();
        if (u >= 0) seed(hw, order_[u], nv).c[1].a = 1.0;
        for (int e = 0; e < width; ++e) seed(hw, order_[b0 + e], nv).c[0].v[e] = 1.0;
        const Held need = outer_q ? Held::Outer : inner_q ? Held::Inner : Held::Fixed;
        if (need == Held::Fixed && held != Held::Fixed) {
          hw.fdd.set_effects(hw.fdd_fixed, false);
        } else if (need == Held::Outer || need != held) {  // placements and Jacobian from the twists
          std::array<int, kJetWidth> inner;                // (kinematics_derivatives.hpp)
          for (int e = 0; e < kJetWidth; ++e) inner[e] = e < width && order_[b0 + e] < nv ? order_[b0 + e] : -1;
          seed_joint_jacobians_second_order<kJetWidth>(p.model(), ws.data, outer_q ? order_[u] : -1, inner, hw.data);
          distribution_.compute_frame_effects(model_, hw.data, hw.fdd);
        }
        held = need;
        const DataTpl<H>& data = need == Held::Fixed ? hw.data_fixed : hw.data;
        if (!distribution_.solve_from_effects(model_, data, hw.D, hw.beta, hw.targets, hw.fdd, false))
          throw EvaluationError("sample " + std::to_string(r.sample) + " (second order): " + hw.fdd.message);
        const SampleView<H> view{model_, data,      distribution_, hw.fdd,  hw.q,  hw.v,
                                 hw.a,   r.point.s, r.sample,      r.first, r.last};
        if (u >= 0) {
          accumulate(r, terms, view, W, u, b0, width, hw);
          continue;
        }
        for (int f = 0; f < std::min(n_free_d_, b0 + width); ++f) {  // Γ_k moves by 1 along D_k
          H& tau = hw.fdd.tau[order_[f] - nv];
          tau.c[1].a = 1.0;
          accumulate(r, terms, view, W, f, b0, width, hw);
          tau.c[1].a = 0.0;
        }
      }
    }
    // Pairs within a chunk were computed from both sides, pairs across chunks once: keep the upper triangle.
    hw.Hpos.triangularView<Eigen::StrictlyLower>() = hw.Hpos.transpose().triangularView<Eigen::StrictlyLower>();
    hw.Hxi.resize(nxi, nxi);
    hw.gxi.resize(nxi);
    for (int i = 0; i < nxi; ++i) {
      hw.gxi[order_[i]] = hw.gpos[i];
      for (int j = 0; j < nxi; ++j) hw.Hxi(order_[i], order_[j]) = hw.Hpos(i, j);
    }
  }

  /// The rows at `view` (outer direction at position u, inner chunk b0) into Hpos and gpos.
  void accumulate(const PointRequest& r, const TermSet& terms, const SampleView<H>& view, const Eigen::VectorXd& W,
                  int u, int b0, int width, Workspace& hw) const {
    const int rows = static_cast<int>(W.size()) - 1;
    constraint_rows(terms, r.terms, view, hw.y);
    if (r.with_cost) hw.y[rows] = integrand_sum(terms, view);
    for (int i = 0; i < static_cast<int>(W.size()); ++i) {
      if (W[i] == 0.0) continue;
      const Jet& d = hw.y[i].c[1];
      if (u >= b0 && u < b0 + width) hw.gpos[u] += W[i] * d.a;
      for (int e = 0; e < width; ++e) {
        if (!std::isfinite(d.v[e])) throw std::invalid_argument(unsupported(r, terms, i, rows));
        hw.Hpos(u, b0 + e) += W[i] * d.v[e];
      }
    }
  }

  static H& seed(Workspace& hw, int k, int nv) {
    return k < nv ? hw.q[k] : k < 2 * nv ? hw.D[k - nv] : hw.beta[k - 2 * nv];
  }

  /// The order of the ξ directions (xi_hessian).
  void make_order(const SamplePipeline& p) {
    const int nv = p.model().nv(), nc = p.distribution().n_contacts();
    const std::vector<int>& rows = p.distribution().row_coordinates();
    auto read = [&](int k) { return std::find(rows.begin(), rows.end(), k) != rows.end(); };
    for (int k = 0; k < nv; ++k)
      if (!read(k)) order_.push_back(nv + k);
    n_free_d_ = static_cast<int>(order_.size());
    for (int c = 0; c < nc; ++c) order_.push_back(2 * nv + c);
    for (int k : rows) order_.push_back(nv + k);
    for (int k = 0; k < nv; ++k) order_.push_back(k);
  }

  /// The message for a non-finite second derivative in row i (a term reading q̇ or q̈, or a bad value).
  static std::string unsupported(const PointRequest& r, const TermSet& terms, int i, int rows) {
    if (i == rows)
      return "exact Hessian: a cost integrand has a non-finite second derivative (it may read q̇ or q̈, "
             "which the second-order pass does not provide)";
    int k = 0;
    for (int t : r.terms) {
      k += terms.constraints[t]->dim();
      if (i < k)
        return "exact Hessian: constraint term '" + terms.constraints[t]->name() +
               "' has a non-finite second derivative (it may read q̇ or q̈, which the second-order pass does not "
               "provide)";
    }
    return "exact Hessian: non-finite second derivative";
  }

  /// hw.R = Σ_k μ_k ∇²D_k over z (the β rows and columns zero).
  template <typename Mu>
  void dynamics_curvature(const SamplePipeline& p, const SamplePipeline::Workspace& ws, const Mu& mu,
                          Workspace& hw) const {
    const int nv = p.model().nv(), nc = p.distribution().n_contacts(), nz = 3 * nv + nc;
    const ModelTpl<Jet>& mj = p.model_jet();
    const VectorJ muj = Eigen::VectorXd(mu).cast<Jet>();
    hw.R.setZero(nz, nz);
    for (int z0 = 0; z0 < 2 * nv; z0 += kJetWidth) {
      hw.qj = ws.q.cast<Jet>();
      hw.vj = ws.v.cast<Jet>();
      hw.aj = ws.a.cast<Jet>();
      for (int d = 0; d < kJetWidth && z0 + d < 2 * nv; ++d) {
        const int z = z0 + d;
        (z < nv ? hw.qj[z] : hw.vj[z - nv]).v[d] = 1.0;
      }
      compute_rnea_derivatives(mj, hw.data_j, hw.qj, hw.vj, hw.aj, hw.rd_j);
      const VectorJ gq = hw.rd_j.dtau_dq.transpose() * muj, gv = hw.rd_j.dtau_dv.transpose() * muj,
                    ga = hw.rd_j.M.transpose() * muj;
      for (int d = 0; d < kJetWidth && z0 + d < 2 * nv; ++d) {
        const int z = z0 + d;
        for (int j = 0; j < nv; ++j) {
          if (z < nv) {  // the q row: qq, qv, qa
            if (j >= z) hw.R(z, j) = hw.R(j, z) = gq[j].v[d];
            hw.R(z, nv + j) = hw.R(nv + j, z) = gv[j].v[d];
            hw.R(z, 2 * nv + j) = hw.R(2 * nv + j, z) = ga[j].v[d];
          } else if (j >= z - nv) {  // the q̇ row: q̇q̇ (q̇q from the q rows, q̇q̈ = 0)
            hw.R(z, nv + j) = hw.R(nv + j, z) = gv[j].v[d];
          }
        }
      }
    }
    p.passive().subtract_curvature(ws.q, mu, hw.R);  // D − τ_p: the passive moments' curvature (q-q block)
  }

  /// Hx = Cᵀ H_z C plus the second-order terms of T (file comment).
  void chain_to_decision_vector(const SamplePipeline& p, const PointRequest& r, const Motion& m,
                                const DecisionVector& X, const SamplePipeline::Workspace& ws, Workspace& hw,
                                Eigen::MatrixXd& Hx) const {
    const int nv = p.model().nv(), nc = p.distribution().n_contacts();
    const int K1 = static_cast<int>(r.point.basis.d.cols()), n = static_cast<int>(r.vars.size());
    const BasisValues<double>& b = r.point.basis;
    const double T = m.T;
    const int t = DecisionVector::local_column(r.vars, X.duration_index());
    hw.columns.assign(n, {});
    Hx.setZero(n, n);
    for (int j = 0; j < nv; ++j)
      for (int i = 0; i < K1; ++i) {
        const int v = X.parameterization().variable(j, b.first + i);
        if (v < 0) continue;
        const int c = DecisionVector::local_column(r.vars, v);
        auto& col = hw.columns[c];
        col.push_back({j, b.d(0, i)});
        col.push_back({nv + j, b.d(1, i) / T});
        col.push_back({2 * nv + j, b.d(2, i) / (T * T)});
        // second order in (p, T): ∂²q̇_j/∂p∂T = −b'/T², ∂²q̈_j/∂p∂T = −2b''/T³
        const double s = -hw.gz[nv + j] * b.d(1, i) / (T * T) - 2.0 * hw.gz[2 * nv + j] * b.d(2, i) / (T * T * T);
        Hx(c, t) += s;
        Hx(t, c) += s;
      }
    if (X.n_beta_variables())
      for (int k = 0; k < nc; ++k)
        for (int i = 0; i < X.n_beta_control_points(); ++i)
          if (r.point.beta_weights[i] != 0.0)
            hw.columns[DecisionVector::local_column(r.vars, X.beta_index(k, i))].push_back(
                {3 * nv + k, r.point.beta_weights[i]});
    for (int j = 0; j < nv; ++j) {
      hw.columns[t].push_back({nv + j, -ws.v[j] / T});
      hw.columns[t].push_back({2 * nv + j, -2.0 * ws.a[j] / T});
      Hx(t, t) += hw.gz[nv + j] * 2.0 * ws.v[j] / (T * T) + hw.gz[2 * nv + j] * 6.0 * ws.a[j] / (T * T);
    }
    for (int c1 = 0; c1 < n; ++c1)
      for (int c2 = 0; c2 <= c1; ++c2) {
        double h = 0.0;
        for (const auto& [z1, a1] : hw.columns[c1])
          for (const auto& [z2, a2] : hw.columns[c2]) h += a1 * a2 * hw.Hz(z1, z2);
        Hx(c1, c2) += h;
        if (c2 != c1) Hx(c2, c1) += h;
      }
  }

  ModelTpl<H> model_;
  ForceDistributionTpl<H> distribution_;
  std::vector<int> order_;  ///< ξ index of each position of the second-order passes
  int n_free_d_ = 0;        ///< the first positions: the D_k the distribution does not read
};

}  // namespace nlp
}  // namespace mcmotion
