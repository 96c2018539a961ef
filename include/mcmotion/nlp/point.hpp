#pragma once
/// \file
/// \brief A point of one phase at a fixed normalized time s ∈ [0, 1] (its spline basis and β weights) and
/// the state q, q̇, q̈ there. With s = (t − t_start) / T: q̇ = q'(s)/T, q̈ = q''(s)/T² (time_map.hpp).

#include <Eigen/Core>

#include "mcmotion/nlp/decision_vector.hpp"

namespace mcmotion {
namespace nlp {

/// A point of the motion with its spline basis (up to the second derivative) and β weights; w: its
/// quadrature weight (0 off the quadrature), node: its Gauss node in the span (−1 elsewhere).
struct Point {
  double s = 0.0, w = 0.0;
  int node = -1;
  BasisValues<double> basis;
  Eigen::VectorXd beta_weights;
};

inline Point make_point(const DecisionVector& X, double s, double w = 0.0, int node = -1) {
  Point p;
  p.s = s;
  p.w = w;
  p.node = node;
  basis_derivatives(X.knots(), s, 2, p.basis);
  p.beta_weights = X.beta_weights(s);
  return p;
}

/// q, q̇, q̈ at a point from the control points and T (the one place the spline is evaluated for samples).
inline void spline_state(const Point& pt, const Motion& m, Eigen::VectorXd& q, Eigen::VectorXd& v, Eigen::VectorXd& a) {
  const int nv = static_cast<int>(m.P.rows()), K1 = static_cast<int>(pt.basis.d.cols());
  q.setZero(nv);
  v.setZero(nv);
  a.setZero(nv);
  for (int i = 0; i < K1; ++i) {
    q += pt.basis.d(0, i) * m.P.col(pt.basis.first + i);
    v += pt.basis.d(1, i) * m.P.col(pt.basis.first + i);
    a += pt.basis.d(2, i) * m.P.col(pt.basis.first + i);
  }
  v /= m.T;  // q̇ = q'(s)/T, q̈ = q''(s)/T² (time_map.hpp: physical time in one phase)
  a /= m.T * m.T;
}

}  // namespace nlp
}  // namespace mcmotion
