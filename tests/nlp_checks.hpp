#pragma once
// Derivative checks of any NLP (nlp::Problem: one phase or several) against central finite differences,
// shared by the NLP, Hessian, interval and phase tests: the dense J and H from their sparse triplets, the
// difference quotients, and the comparisons.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include <mcmotion/nlp/motion_problem.hpp>

#include "test_utils.hpp"

namespace mcmotion::test {

/// J (rows × variables) from the sparse triplets.
inline Eigen::MatrixXd dense_jacobian(nlp::Problem& p, const Eigen::VectorXd& x) {
  std::vector<int> r, c;
  p.jacobian_structure(r, c);
  Eigen::VectorXd v;
  p.constraint_jacobian(x, v);
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(p.n_constraints(), p.n_variables());
  for (std::size_t e = 0; e < r.size(); ++e) J(r[e], c[e]) += v[e];
  return J;
}

/// 1 where J has an entry.
inline Eigen::MatrixXi jacobian_pattern(nlp::Problem& p) {
  std::vector<int> r, c;
  p.jacobian_structure(r, c);
  Eigen::MatrixXi s = Eigen::MatrixXi::Zero(p.n_constraints(), p.n_variables());
  for (std::size_t e = 0; e < r.size(); ++e) s(r[e], c[e]) = 1;
  return s;
}

/// Both triangles of σ∇²f + Σ λ_i ∇²g_i (variables × variables); every entry is expected below the diagonal.
inline Eigen::MatrixXd dense_hessian(nlp::Problem& p, const Eigen::VectorXd& x, double sigma,
                                     const Eigen::VectorXd& lambda) {
  std::vector<int> r, c;
  p.hessian_structure(r, c);
  Eigen::VectorXd v;
  p.lagrangian_hessian(x, sigma, lambda, v);
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(p.n_variables(), p.n_variables());
  for (std::size_t e = 0; e < r.size(); ++e) {
    EXPECT_GE(r[e], c[e]) << "Hessian entry above the diagonal";
    H(r[e], c[e]) += v[e];
    if (r[e] != c[e]) H(c[e], r[e]) += v[e];
  }
  return H;
}

/// ∇L = σ∇f + Jᵀλ, exact.
inline Eigen::VectorXd lagrangian_gradient(nlp::Problem& p, const Eigen::VectorXd& x, double sigma,
                                           const Eigen::VectorXd& lambda) {
  Eigen::VectorXd g;
  p.cost_gradient(x, g);
  return sigma * g + dense_jacobian(p, x).transpose() * lambda;
}

/// Central differences of a vector function, column k with the step h·max(1, |x_k|).
template <typename F>
Eigen::MatrixXd central_columns(const Eigen::VectorXd& x, double h, F&& f) {
  Eigen::MatrixXd out;
  for (int k = 0; k < x.size(); ++k) {
    const double hk = h * std::max(1.0, std::abs(x[k]));
    Eigen::VectorXd xp = x, xm = x;
    xp[k] += hk;
    xm[k] -= hk;
    const Eigen::VectorXd col = (f(xp) - f(xm)) / (2 * hk);
    if (k == 0) out.resize(col.size(), x.size());
    out.col(k) = col;
  }
  return out;
}

/// J and ∇f by central differences (h = 1e-6 relative), one evaluation of g and f per side.
struct FiniteDifferences {
  Eigen::MatrixXd jacobian;
  Eigen::VectorXd gradient;
};
inline FiniteDifferences finite_differences(nlp::Problem& p, const Eigen::VectorXd& x, double h = 1e-6) {
  const Eigen::MatrixXd both = central_columns(x, h, [&](const Eigen::VectorXd& y) {
    Eigen::VectorXd g, out(p.n_constraints() + 1);
    p.constraints(y, g);
    out << g, p.cost(y);
    return out;
  });
  return {both.topRows(both.rows() - 1), both.row(both.rows() - 1).transpose()};
}

/// Worst error of J and ∇f against central differences, relative to max(1, |entry|) entry by entry; the row
/// of J's worst error; the largest finite-difference value outside J's structure.
struct FirstOrderErrors {
  double jacobian = 0, gradient = 0, outside = 0;
  int worst_row = -1;
};
inline FirstOrderErrors first_order_errors(nlp::Problem& p, const Eigen::VectorXd& x) {
  const Eigen::MatrixXd J = dense_jacobian(p, x);
  const Eigen::MatrixXi structure = jacobian_pattern(p);
  Eigen::VectorXd grad;
  p.cost_gradient(x, grad);
  const FiniteDifferences fd = finite_differences(p, x);
  FirstOrderErrors out;
  for (int k = 0; k < J.cols(); ++k) {
    for (int i = 0; i < J.rows(); ++i) {
      const double d = fd.jacobian(i, k);
      if (!structure(i, k)) out.outside = std::max(out.outside, std::abs(d));
      const double e = std::abs(d - J(i, k)) / std::max(1.0, std::abs(d));
      if (e > out.jacobian) out.jacobian = e, out.worst_row = i;
    }
    out.gradient = std::max(out.gradient, std::abs(fd.gradient[k] - grad[k]) / std::max(1.0, std::abs(fd.gradient[k])));
  }
  return out;
}

/// J and ∇f against central differences: the largest error below tol times the largest entry (at least 1);
/// nothing outside J's structure.
inline void check_derivatives(nlp::Problem& p, const Eigen::VectorXd& x, double tol) {
  const Eigen::MatrixXd J = dense_jacobian(p, x);
  Eigen::VectorXd grad;
  p.cost_gradient(x, grad);
  const FiniteDifferences fd = finite_differences(p, x);
  const Eigen::MatrixXi structure = jacobian_pattern(p);
  double outside = 0;
  for (int k = 0; k < J.cols(); ++k)
    for (int i = 0; i < J.rows(); ++i)
      if (!structure(i, k)) outside = std::max(outside, std::abs(fd.jacobian(i, k)));
  const double scale_j = std::max(1.0, J.rows() ? fd.jacobian.cwiseAbs().maxCoeff() : 0.0);
  const double scale_g = std::max(1.0, grad.cwiseAbs().maxCoeff());
  EXPECT_LT(J.rows() ? (fd.jacobian - J).cwiseAbs().maxCoeff() : 0.0, tol * scale_j) << "Jacobian";
  EXPECT_LT((fd.gradient - grad).cwiseAbs().maxCoeff(), tol * scale_g) << "gradient";
  EXPECT_LT(outside, 1e-6) << "a finite-difference nonzero lies outside the sparsity structure";
}

/// The Hessian by central differences of the exact ∇L (step h relative).
inline Eigen::MatrixXd finite_difference_hessian(nlp::Problem& p, const Eigen::VectorXd& x, double sigma,
                                                 const Eigen::VectorXd& lambda, double h) {
  return central_columns(x, h, [&](const Eigen::VectorXd& y) { return lagrangian_gradient(p, y, sigma, lambda); });
}

/// Worst error of H against central differences of σ∇f + Jᵀλ, relative to max(1, |entry|).
inline double hessian_error(nlp::Problem& p, const Eigen::VectorXd& x, double sigma, const Eigen::VectorXd& lambda,
                            double hessian_step = 1e-5) {
  const Eigen::MatrixXd H = dense_hessian(p, x, sigma, lambda);
  const Eigen::MatrixXd F = finite_difference_hessian(p, x, sigma, lambda, hessian_step);
  return ((F - H).array().abs() / F.array().abs().max(1.0)).maxCoeff();
}

}  // namespace mcmotion::test
