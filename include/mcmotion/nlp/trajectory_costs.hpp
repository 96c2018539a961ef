#pragma once
/// \file
/// \brief Cost terms that are functions of the control points and T alone, exact in closed form (no
/// samples): the jerk integral and the duration of eq. 14. The sample integrands (IntegrandTerm,
/// terms.hpp) are the other kind of cost term.

#include <memory>
#include <string>

#include "mcmotion/trajectory/jerk.hpp"

namespace mcmotion {
namespace nlp {

/// \brief weight · c(P, T), with its gradient.
class TrajectoryCost {
 public:
  virtual ~TrajectoryCost() = default;
  virtual std::string name() const = 0;
  virtual double weight() const = 0;
  /// Unweighted value; with gradients, dc/dP (nv x n_ctrl) into dP and dc/dT into dT.
  virtual double value(const Eigen::MatrixXd& P, double T, Eigen::MatrixXd* dP, double* dT) const = 0;
};

/// \brief ∫₀ᵀ Σ_j q⃛_j² dt = T⁻⁵ Σ_j p_jᵀ G p_j with the exact Gram matrix G of the third derivatives (eq. 14, weight
/// b).
class JerkCost : public TrajectoryCost {
 public:
  JerkCost(const KnotVector& knots, double weight) : gram_(derivative_gram_matrix(knots, 3)), weight_(weight) {}
  std::string name() const override { return "jerk"; }
  double weight() const override { return weight_; }
  double value(const Eigen::MatrixXd& P, double T, Eigen::MatrixXd* dP, double* dT) const override {
    return jerk_integral<double>(gram_, P, T, dP, dT);
  }

 private:
  Eigen::MatrixXd gram_;
  double weight_;
};

/// \brief T (eq. 14, weight c): a price on slow motions.
class DurationCost : public TrajectoryCost {
 public:
  explicit DurationCost(double weight) : weight_(weight) {}
  std::string name() const override { return "duration"; }
  double weight() const override { return weight_; }
  double value(const Eigen::MatrixXd& P, double T, Eigen::MatrixXd* dP, double* dT) const override {
    if (dP) dP->setZero(P.rows(), P.cols());
    if (dT) *dT = 1.0;
    return T;
  }

 private:
  double weight_;
};

}  // namespace nlp
}  // namespace mcmotion
