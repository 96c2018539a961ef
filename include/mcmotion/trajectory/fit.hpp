#pragma once
/// \file
/// \brief Least-squares control points through sampled waypoints (initial guesses).

#include <Eigen/QR>

#include "mcmotion/trajectory/basis.hpp"
#include "mcmotion/trajectory/boundary_conditions.hpp"

namespace mcmotion {

/// \brief Collocation matrix B (N x m): B(k, i) = b_i(s_k).
inline Eigen::MatrixXd collocation_matrix(const KnotVector& t, const Eigen::VectorXd& s) {
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(s.size(), t.n_ctrl());
  BasisValues<double> b;
  for (int k = 0; k < s.size(); ++k) {
    basis_functions(t, s[k], b);
    for (int j = 0; j <= t.degree(); ++j) B(k, b.first + j) = b.d(0, j);
  }
  return B;
}

/// \brief Decision vector x of `param` minimizing sum_k |q(s_k) - Y.col(k)|^2 under the boundary
/// conditions (fixed and tied control points). Throws when the samples do not determine x.
inline Eigen::VectorXd fit_free_control_points(const ControlPointParameterization& param, const KnotVector& t,
                                               const Eigen::VectorXd& s, const Eigen::MatrixXd& Y) {
  const int n = param.n_coordinates(), m = param.n_ctrl();
  if (Y.rows() != n || Y.cols() != s.size())
    throw std::invalid_argument("spline fit: Y must be n x (number of samples)");
  if (!Y.allFinite()) throw std::invalid_argument("spline fit: non-finite waypoint");
  const Eigen::MatrixXd B = collocation_matrix(t, s);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(param.n_free());
  for (int j = 0; j < n; ++j) {
    std::vector<int> vars;
    std::map<int, int> col;
    Eigen::VectorXd rhs = Y.row(j).transpose();
    for (int i = 0; i < m; ++i) {
      const int v = param.variable(j, i);
      if (v < 0) {
        rhs -= B.col(i) * param.fixed_value(j, i);
      } else if (!col.count(v)) {
        col[v] = static_cast<int>(vars.size());
        vars.push_back(v);
      }
    }
    if (vars.empty()) continue;
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(s.size(), vars.size());
    for (int i = 0; i < m; ++i)
      if (param.variable(j, i) >= 0) A.col(col[param.variable(j, i)]) += B.col(i);
    Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
    if (qr.rank() < static_cast<int>(vars.size()))
      throw std::invalid_argument("spline fit: the samples do not determine the control points of coordinate " +
                                  std::to_string(j) + " (add samples in every knot span)");
    const Eigen::VectorXd sol = qr.solve(rhs);
    for (std::size_t k = 0; k < vars.size(); ++k) x[vars[k]] = sol[k];
  }
  return x;
}

/// \brief Unconstrained least-squares control points (n x m) through the samples.
inline Eigen::MatrixXd fit_control_points(const KnotVector& t, const Eigen::VectorXd& s, const Eigen::MatrixXd& Y) {
  const ControlPointParameterization free(static_cast<int>(Y.rows()), t, {});
  return free.control_points(fit_free_control_points(free, t, s, Y));
}

}  // namespace mcmotion
