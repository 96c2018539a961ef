#pragma once
/// \file
/// \brief Cost terms that are functions of the control points and T alone, exact in closed form (no
/// samples): the jerk integral and the duration of eq. 14. The sample integrands (IntegrandTerm,
/// terms.hpp) are the other kind of cost term.

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/SparseCore>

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
  /// \brief Second derivatives of the unweighted value for the exact Hessian: entries (a, b, value) with
  /// a ≥ b over the flattened arguments (control point (j, i) = j · n_ctrl + i, then T = nv · n_ctrl),
  /// each pair once, the same entries (values may be 0) whatever P and T. Default: none, reported by name.
  virtual void hessian(const Eigen::MatrixXd& P, double T, std::vector<Eigen::Triplet<double>>& out) const {
    (void)P, (void)T, (void)out;
    throw std::invalid_argument("trajectory cost '" + name() +
                                "' has no second derivatives (no hessian()): use the limited-memory Hessian");
  }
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
  /// c = T⁻⁵ Σ_j p_jᵀ G p_j: ∂²c/∂p_j∂p_j = 2G/T⁵, ∂²c/∂p_j∂T = −10 G p_j/T⁶, ∂²c/∂T² = 30 c/T².
  void hessian(const Eigen::MatrixXd& P, double T, std::vector<Eigen::Triplet<double>>& out) const override {
    const int nc = static_cast<int>(gram_.rows()), flat_T = static_cast<int>(P.rows()) * nc;
    const double T5 = std::pow(T, 5.0);
    const Eigen::MatrixXd PG = P * gram_;
    out.clear();
    for (int j = 0; j < P.rows(); ++j)
      for (int i = 0; i < nc; ++i) {
        for (int k = 0; k <= i; ++k)
          if (gram_(i, k) != 0.0) out.emplace_back(j * nc + i, j * nc + k, 2.0 * gram_(i, k) / T5);
        out.emplace_back(flat_T, j * nc + i, -10.0 * PG(j, i) / (T5 * T));
      }
    out.emplace_back(flat_T, flat_T, 30.0 * PG.cwiseProduct(P).sum() / (T5 * T * T));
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
  void hessian(const Eigen::MatrixXd&, double, std::vector<Eigen::Triplet<double>>& out) const override {
    out.clear();  // linear in T
  }

 private:
  double weight_;
};

}  // namespace nlp
}  // namespace mcmotion
