#pragma once
/// \file
/// \brief Passive joint moments τ_p(q, q̇): joint-space force elements of a model (ligaments, joint
/// capsules, passive muscle tissue, damping), one per coordinate, of the double-exponential form of
/// Anderson & Pandy (1999) with linear damping:
///   τ_p,k(q_k, q̇_k) = s_k [k1 exp(k2 (s_k q_k − θ_upper)) + k3 exp(k4 (s_k q_k − θ_lower))] − d_k q̇_k.
/// θ and k are given in the source's coordinate convention; s_k = ±1 maps the model's coordinate onto it
/// (q_source = s_k q_k, so τ_k = s_k τ_source for the same power). The moment acts on the joint like a
/// torque: M q̈ + C + G = Γ + τ_p + Σ Jᵀ f, so the actuators (muscles, FES) supply Γ = D − τ_p − Σ Jᵀ f
/// (docs/injury.md). Values are written once as a template for every scalar; the derivatives that the
/// motion problem's passes need in double (each moment depends on its own q_k and q̇_k only: diagonal) are
/// closed forms of the same expression, checked against the template in tests/test_passive_torques.cpp.

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "mcmotion/multibody/model.hpp"

namespace mcmotion {

/// \brief One coordinate's passive moment (parameters in the source's convention, radians, N·m).
struct PassiveCoordinateMoment {
  std::string coordinate;     ///< model coordinate name
  double k1 = 0, k2 = 0;      ///< N·m, 1/rad: the moment that rises near the upper limit (k1 < 0 resists)
  double k3 = 0, k4 = 0;      ///< N·m, 1/rad: the moment that rises near the lower limit (k3 > 0 resists)
  double theta_lower = 0.0;   ///< rad, source convention
  double theta_upper = 0.0;   ///< rad, source convention
  double sign = 1.0;          ///< s: q_source = s · q_model (±1)
  double damping = 0.0;       ///< N·m·s/rad, d >= 0
};

/// \brief The passive moments of a model's coordinates (empty: none).
class PassiveTorques {
 public:
  PassiveTorques() = default;

  /// \param model the model whose coordinates the moments act on
  /// \param moments at most one per coordinate; every parameter finite, sign ±1, damping >= 0,
  ///        θ_lower < θ_upper. Throws std::invalid_argument naming the coordinate otherwise.
  PassiveTorques(const Model& model, std::vector<PassiveCoordinateMoment> moments) : moments_(std::move(moments)) {
    std::vector<bool> seen(model.nv(), false);
    for (const auto& m : moments_) {
      const std::string who = "passive moment of '" + m.coordinate + "': ";
      if (!model.has_coordinate(m.coordinate)) throw std::invalid_argument(who + "no such coordinate in the model");
      const int k = model.idx_v(m.coordinate);
      if (model.joint(model.coordinate_body(k)).type == JointType::Floating)
        throw std::invalid_argument(who + "a floating-base coordinate has no joint moment");
      if (seen[k]) throw std::invalid_argument(who + "given twice");
      seen[k] = true;
      for (double x : {m.k1, m.k2, m.k3, m.k4, m.theta_lower, m.theta_upper, m.damping})
        if (!std::isfinite(x)) throw std::invalid_argument(who + "a parameter is not finite");
      if (m.sign != 1.0 && m.sign != -1.0) throw std::invalid_argument(who + "sign must be +1 or -1");
      if (!(m.damping >= 0.0)) throw std::invalid_argument(who + "damping must be >= 0");
      if (!(m.theta_lower < m.theta_upper)) throw std::invalid_argument(who + "need theta_lower < theta_upper");
      if (std::abs(m.k2) > 1e3 || std::abs(m.k4) > 1e3)
        throw std::invalid_argument(who + "|k2|, |k4| above 1000 1/rad would overflow the exponentials");
      index_.push_back(k);
    }
  }

  bool empty() const { return moments_.empty(); }
  int size() const { return static_cast<int>(moments_.size()); }
  const std::vector<PassiveCoordinateMoment>& moments() const { return moments_; }
  /// Model coordinate of moment e.
  int coordinate(int e) const { return index_[e]; }

  /// \brief τ_p of moment e at (q_k, q̇_k), for any scalar (double, Jets, Taylor pieces).
  template <typename S>
  S moment(int e, const S& q, const S& v) const {
    using std::exp;
    const PassiveCoordinateMoment& m = moments_[e];
    const S qs = m.sign * q;
    return m.sign * (m.k1 * exp(m.k2 * (qs - m.theta_upper)) + m.k3 * exp(m.k4 * (qs - m.theta_lower))) -
           m.damping * v;
  }

  /// \brief D ← D − τ_p(q, q̇): the contact-free inverse dynamics less the passive moments, i.e. what the
  /// actuators and the contacts must supply. \param q, v size nv; \param D size nv, changed in place.
  template <typename S, typename Vq, typename Vv, typename VD>
  void subtract(const Vq& q, const Vv& v, VD& D) const {
    for (int e = 0; e < size(); ++e) {
      const int k = index_[e];
      D[k] -= moment<S>(e, S(q[k]), S(v[k]));
    }
  }

  /// \brief τ_p(q, q̇) (size nv; zero where no moment acts), in double.
  Eigen::VectorXd torques(const Eigen::VectorXd& q, const Eigen::VectorXd& v) const {
    Eigen::VectorXd t = Eigen::VectorXd::Zero(q.size());
    for (int e = 0; e < size(); ++e) t[index_[e]] = moment<double>(e, q[index_[e]], v[index_[e]]);
    return t;
  }

  /// \brief ∂τ_p,k/∂q_k (closed form of moment()).
  double dq(int e, double q) const {
    const PassiveCoordinateMoment& m = moments_[e];
    const double qs = m.sign * q;  // s² = 1
    return m.k1 * m.k2 * std::exp(m.k2 * (qs - m.theta_upper)) + m.k3 * m.k4 * std::exp(m.k4 * (qs - m.theta_lower));
  }
  /// \brief ∂²τ_p,k/∂q_k² (closed form of moment()).
  double dqq(int e, double q) const {
    const PassiveCoordinateMoment& m = moments_[e];
    const double qs = m.sign * q;
    return m.sign * (m.k1 * m.k2 * m.k2 * std::exp(m.k2 * (qs - m.theta_upper)) +
                     m.k3 * m.k4 * m.k4 * std::exp(m.k4 * (qs - m.theta_lower)));
  }

  /// \brief The derivatives of D − τ_p from those of D: ∂D/∂q −= diag ∂τ_p/∂q, ∂D/∂q̇ −= diag ∂τ_p/∂q̇
  /// (nv x nv each, changed in place).
  void subtract_derivatives(const Eigen::VectorXd& q, Eigen::MatrixXd& dD_dq, Eigen::MatrixXd& dD_dv) const {
    for (int e = 0; e < size(); ++e) {
      const int k = index_[e];
      dD_dq(k, k) -= dq(e, q[k]);
      dD_dv(k, k) += moments_[e].damping;
    }
  }

  /// \brief R_qq ← R_qq − Σ_k μ_k ∇²_q τ_p,k: the passive moments' part of Σ_k μ_k ∇²(D − τ_p)_k
  /// (∇² τ_p,k has its only entry at (k, k); the damping is linear). \param mu size nv;
  /// \param R a matrix whose top-left nv x nv block is the q-q block (changed in place).
  template <typename Mu>
  void subtract_curvature(const Eigen::VectorXd& q, const Mu& mu, Eigen::MatrixXd& R) const {
    for (int e = 0; e < size(); ++e) {
      const int k = index_[e];
      R(k, k) -= mu[k] * dqq(e, q[k]);
    }
  }

 private:
  std::vector<PassiveCoordinateMoment> moments_;
  std::vector<int> index_;
};

}  // namespace mcmotion
