#pragma once
/// \file
/// \brief The decision vector X of the motion problem (docs/nlp.md, "Decision vector"):
///   X = [free control points | β variables | T]
/// - free control points: the B-spline control points of every coordinate that the boundary conditions
///   leave free (ControlPointParameterization: fixed points are constants, tied points share a variable);
/// - β: with optimize_beta, beta_control_points per contact, contact-major (1: one constant β per contact,
///   the paper's; n > 1: β_c(s) a clamped uniform B-spline of degree min(3, n − 1));
/// - T: the duration, last.
/// Packing, unpacking, bounds and which variables a point of the motion depends on.

#include <algorithm>
#include <cmath>
#include <string>
#include <limits>
#include <memory>
#include <stdexcept>
#include <vector>

#include "mcmotion/multibody/model.hpp"
#include "mcmotion/trajectory/basis.hpp"
#include "mcmotion/trajectory/boundary_conditions.hpp"
#include "mcmotion/trajectory/knot_vector.hpp"

namespace mcmotion {
namespace nlp {

/// The β and T part of the problem settings.
struct DecisionSettings {
  bool optimize_beta = true;
  double beta_min = 0.05, beta_max = 20.0;
  int beta_control_points = 1;
  double duration_min = 0.2, duration_max = 20.0;
};

/// X unpacked: control points (nv x n_ctrl), β variables (contact-major) and T.
struct Motion {
  Eigen::MatrixXd P;
  Eigen::VectorXd beta;
  double T = 0.0;
};

class DecisionVector {
 public:
  using VectorX = Eigen::VectorXd;

  DecisionVector(int n_coordinates, const KnotVector& knots, const std::vector<CoordinateConditions>& boundary,
                 int n_contacts, const DecisionSettings& s)
      : knots_(knots), param_(n_coordinates, knots, boundary), n_contacts_(n_contacts), settings_(s) {
    if (s.beta_control_points < 1) throw std::invalid_argument("motion problem: beta_control_points must be >= 1");
    if (!(s.duration_min > 0.0) || !(s.duration_max >= s.duration_min) || !std::isfinite(s.duration_min))
      throw std::invalid_argument("motion problem: bad duration bounds (duration_min = " +
                                  std::to_string(s.duration_min) + ", duration_max = " + std::to_string(s.duration_max) +
                                  "): need 0 < duration_min <= duration_max");
    n_beta_ctrl_ = s.optimize_beta ? s.beta_control_points : 1;
    if (n_beta_ctrl_ > 1) {
      beta_knots_ =
          std::make_shared<KnotVector>(KnotVector::clamped_uniform(std::min(3, n_beta_ctrl_ - 1), n_beta_ctrl_));
      for (int i = beta_knots_->degree() + 1; i < beta_knots_->n_ctrl(); ++i) beta_breaks_.push_back((*beta_knots_)[i]);
    }
    n_control_vars_ = param_.n_free();
    n_beta_ = s.optimize_beta ? n_contacts * n_beta_ctrl_ : 0;
    n_vars_ = n_control_vars_ + n_beta_ + 1;
  }

  int size() const { return n_vars_; }
  int n_control_point_variables() const { return n_control_vars_; }
  int n_beta_variables() const { return n_beta_; }
  int n_beta_control_points() const { return n_beta_ctrl_; }
  bool optimizes_beta() const { return settings_.optimize_beta; }
  int n_contacts() const { return n_contacts_; }
  int duration_index() const { return n_vars_ - 1; }
  /// Variable of β control point i of a contact (i = 0 when β is constant).
  int beta_index(int contact, int i = 0) const { return n_control_vars_ + contact * n_beta_ctrl_ + i; }
  const ControlPointParameterization& parameterization() const { return param_; }
  const KnotVector& knots() const { return knots_; }
  /// Interior knots of β(s) (pieces are cut there too); empty for a constant β.
  const std::vector<double>& beta_breaks() const { return beta_breaks_; }
  const KnotVector* beta_knots() const { return beta_knots_.get(); }

  Eigen::MatrixXd control_points(const VectorX& x) const { return param_.control_points(x.head(n_control_vars_)); }
  double duration(const VectorX& x) const { return x[duration_index()]; }
  /// The β variables (contact-major); ones when β is not optimized.
  VectorX beta(const VectorX& x) const {
    return settings_.optimize_beta ? VectorX(x.segment(n_control_vars_, n_beta_)) : VectorX::Ones(n_contacts_);
  }
  Motion unpack(const VectorX& x) const { return Motion{control_points(x), beta(x), duration(x)}; }

  /// Weights of a contact's β control points at s (dense; one 1 when β is constant).
  VectorX beta_weights(double s) const {
    if (n_beta_ctrl_ == 1) return VectorX::Ones(1);
    BasisValues<double> b;
    basis_derivatives(*beta_knots_, s, 0, b);
    VectorX w = VectorX::Zero(n_beta_ctrl_);
    for (int i = 0; i <= beta_knots_->degree(); ++i) w[b.first + i] = b.d(0, i);
    return w;
  }
  /// β of each contact from the β variables and control-point weights `w`.
  VectorX beta_of(const VectorX& vars, const VectorX& w) const {
    if (!settings_.optimize_beta) return VectorX::Ones(n_contacts_);
    VectorX b(n_contacts_);
    for (int c = 0; c < n_contacts_; ++c) b[c] = vars.segment(c * n_beta_ctrl_, n_beta_ctrl_).dot(w);
    return b;
  }
  VectorX beta_at(const VectorX& x, double s) const { return beta_of(beta(x), beta_weights(s)); }

  /// X from control points, β and T. `beta`: every β variable, or one value per contact (constant in time).
  VectorX pack(const Eigen::MatrixXd& P, const VectorX& beta, double T) const {
    VectorX x(n_vars_);
    x.head(n_control_vars_) = param_.free_values(P);
    if (n_beta_ && beta.size() == n_beta_) x.segment(n_control_vars_, n_beta_) = beta;
    else if (n_beta_ && beta.size() == n_contacts_)
      for (int c = 0; c < n_contacts_; ++c) x.segment(beta_index(c), n_beta_ctrl_).setConstant(beta[c]);
    else if (n_beta_)
      throw std::invalid_argument("motion problem: pack: beta must have one value per contact or per β variable");
    x[duration_index()] = T;
    return x;
  }

  /// Bounds of X (±inf where free): joint position limits on the control points (convex hull: q(t) within
  /// them for every t), β and T ranges.
  void bounds(const Model& model, VectorX& lo, VectorX& hi) const {
    const double inf = std::numeric_limits<double>::infinity();
    lo.setConstant(n_vars_, -inf);
    hi.setConstant(n_vars_, inf);
    for (int j = 0; j < param_.n_coordinates(); ++j)
      for (int i = 0; i < param_.n_ctrl(); ++i) {
        const int v = param_.variable(j, i);
        if (v < 0) continue;
        if (std::isfinite(model.lower_position_limit()[j])) lo[v] = std::max(lo[v], model.lower_position_limit()[j]);
        if (std::isfinite(model.upper_position_limit()[j])) hi[v] = std::min(hi[v], model.upper_position_limit()[j]);
      }
    for (int c = 0; c < n_beta_; ++c) {
      lo[n_control_vars_ + c] = settings_.beta_min;
      hi[n_control_vars_ + c] = settings_.beta_max;
    }
    lo[duration_index()] = settings_.duration_min;
    hi[duration_index()] = settings_.duration_max;
  }

  /// Sorted variables of X that a point of knot span with first active basis function `first` depends
  /// on: the free control points of the K+1 active basis functions, every β, T.
  std::vector<int> local_variables(int first) const {
    std::vector<int> vars;
    for (int j = 0; j < param_.n_coordinates(); ++j)
      for (int i = 0; i <= knots_.degree(); ++i)
        if (param_.variable(j, first + i) >= 0) vars.push_back(param_.variable(j, first + i));
    for (int c = 0; c < n_beta_; ++c) vars.push_back(n_control_vars_ + c);
    vars.push_back(duration_index());
    std::sort(vars.begin(), vars.end());
    vars.erase(std::unique(vars.begin(), vars.end()), vars.end());
    return vars;
  }
  /// Column of variable v among sorted local variables.
  static int local_column(const std::vector<int>& vars, int v) {
    return static_cast<int>(std::lower_bound(vars.begin(), vars.end(), v) - vars.begin());
  }

 private:
  KnotVector knots_;
  ControlPointParameterization param_;
  int n_contacts_;
  DecisionSettings settings_;
  int n_beta_ctrl_ = 1;                           ///< β control points per contact
  std::shared_ptr<const KnotVector> beta_knots_;  ///< when n_beta_ctrl_ > 1
  std::vector<double> beta_breaks_;
  int n_control_vars_ = 0, n_beta_ = 0, n_vars_ = 0;
};

}  // namespace nlp
}  // namespace mcmotion
