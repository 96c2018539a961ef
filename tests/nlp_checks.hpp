#pragma once
// Derivative checks of a motion problem against central finite differences (shared by the NLP tests).
#include <mcmotion/nlp/motion_problem.hpp>

#include "test_utils.hpp"

namespace mcmotion::test {

inline Eigen::MatrixXd dense_jacobian(mcmotion::nlp::MotionProblem& p, const Eigen::VectorXd& x) {
  std::vector<int> r, c;
  p.jacobian_structure(r, c);
  Eigen::VectorXd v;
  p.constraint_jacobian(x, v);
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(p.n_constraints(), p.n_variables());
  for (std::size_t e = 0; e < r.size(); ++e) J(r[e], c[e]) += v[e];
  return J;
}

inline void check_derivatives(mcmotion::nlp::MotionProblem& p, const Eigen::VectorXd& x, double tol) {
  const Eigen::MatrixXd J = dense_jacobian(p, x);
  Eigen::VectorXd grad;
  p.cost_gradient(x, grad);
  std::vector<int> r, c;
  p.jacobian_structure(r, c);
  Eigen::MatrixXi structure = Eigen::MatrixXi::Zero(p.n_constraints(), p.n_variables());
  for (std::size_t e = 0; e < r.size(); ++e) structure(r[e], c[e]) = 1;
  double worst_j = 0, worst_g = 0, outside = 0, scale_j = 1, scale_g = 1;
  for (int k = 0; k < p.n_variables(); ++k) {
    const double h = 1e-6 * std::max(1.0, std::abs(x[k]));
    Eigen::VectorXd xp = x, xm = x, gp, gm;
    xp[k] += h;
    xm[k] -= h;
    p.constraints(xp, gp);
    const double fp = p.cost(xp);
    p.constraints(xm, gm);
    const double fm = p.cost(xm);
    const Eigen::VectorXd col = (gp - gm) / (2 * h);
    for (int i = 0; i < col.size(); ++i) {
      if (!structure(i, k)) outside = std::max(outside, std::abs(col[i]));
      worst_j = std::max(worst_j, std::abs(col[i] - J(i, k)));
      scale_j = std::max(scale_j, std::abs(col[i]));
    }
    worst_g = std::max(worst_g, std::abs((fp - fm) / (2 * h) - grad[k]));
    scale_g = std::max(scale_g, std::abs(grad[k]));
  }
  EXPECT_LT(worst_j, tol * scale_j) << "Jacobian";
  EXPECT_LT(worst_g, tol * scale_g) << "gradient";
  EXPECT_LT(outside, 1e-6) << "a finite-difference nonzero lies outside the sparsity structure";
}

}  // namespace mcmotion::test
