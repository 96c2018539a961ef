#pragma once
// Checks shared by the phase tests: dense Jacobian and Hessian of any Problem, and their central finite
// differences (the Hessian against differences of ∇f σ + Jᵀλ).
#include <gtest/gtest.h>

#include <mcmotion/nlp/problem.hpp>

namespace mcmotion::test {

inline Eigen::MatrixXd dense_jacobian_of(nlp::Problem& p, const Eigen::VectorXd& x) {
  std::vector<int> r, c;
  p.jacobian_structure(r, c);
  Eigen::VectorXd v;
  p.constraint_jacobian(x, v);
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(p.n_constraints(), p.n_variables());
  for (std::size_t e = 0; e < r.size(); ++e) J(r[e], c[e]) += v[e];
  return J;
}

/// Both triangles of σ∇²f + Σ λ_i ∇²g_i.
inline Eigen::MatrixXd dense_hessian_of(nlp::Problem& p, const Eigen::VectorXd& x, double sigma,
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

/// Worst error of J and ∇f against central differences, relative to max(1, |entry|), row by row; also the
/// largest finite-difference value outside J's structure.
struct FirstOrderErrors {
  double jacobian = 0, gradient = 0, outside = 0;
  int worst_row = -1;
};
inline FirstOrderErrors first_order_errors(nlp::Problem& p, const Eigen::VectorXd& x) {
  const Eigen::MatrixXd J = dense_jacobian_of(p, x);
  std::vector<int> r, c;
  p.jacobian_structure(r, c);
  Eigen::MatrixXi structure = Eigen::MatrixXi::Zero(p.n_constraints(), p.n_variables());
  for (std::size_t e = 0; e < r.size(); ++e) structure(r[e], c[e]) = 1;
  Eigen::VectorXd grad;
  p.cost_gradient(x, grad);
  FirstOrderErrors out;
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
      if (!structure(i, k)) out.outside = std::max(out.outside, std::abs(col[i]));
      const double e = std::abs(col[i] - J(i, k)) / std::max(1.0, std::abs(col[i]));
      if (e > out.jacobian) out.jacobian = e, out.worst_row = i;
    }
    const double fd = (fp - fm) / (2 * h);
    out.gradient = std::max(out.gradient, std::abs(fd - grad[k]) / std::max(1.0, std::abs(fd)));
  }
  return out;
}

/// Worst error of H against central differences of σ∇f + Jᵀλ, relative to max(1, |entry|).
inline double hessian_error(nlp::Problem& p, const Eigen::VectorXd& x, double sigma, const Eigen::VectorXd& lambda,
                            double hessian_step = 1e-5) {
  const Eigen::MatrixXd H = dense_hessian_of(p, x, sigma, lambda);
  auto lagrangian_gradient = [&](const Eigen::VectorXd& y) {
    Eigen::VectorXd g;
    p.cost_gradient(y, g);
    return Eigen::VectorXd(sigma * g + dense_jacobian_of(p, y).transpose() * lambda);
  };
  double worst = 0;
  for (int k = 0; k < p.n_variables(); ++k) {
    const double h = hessian_step * std::max(1.0, std::abs(x[k]));
    Eigen::VectorXd xp = x, xm = x;
    xp[k] += h;
    xm[k] -= h;
    const Eigen::VectorXd col = (lagrangian_gradient(xp) - lagrangian_gradient(xm)) / (2 * h);
    for (int i = 0; i < col.size(); ++i)
      worst = std::max(worst, std::abs(col[i] - H(i, k)) / std::max(1.0, std::abs(col[i])));
  }
  return worst;
}

}  // namespace mcmotion::test
