#pragma once
/// \file
/// \brief On one knot span [t_i, t_{i+1}] a spline is a polynomial of degree K: its power coefficients in
/// the local variable u = s - t_i, and its Bernstein coefficients in w = u / h (h = span length), whose
/// minimum and maximum bound the polynomial on the span (used for whole-interval constraints).

#include "mcmotion/math/polynomial.hpp"
#include "mcmotion/trajectory/basis.hpp"

namespace mcmotion {

/// \brief C (n x (K+1)) with q(s) = sum_k C(:, k) (s - t_span)^k on [t_span, t_span+1].
template <typename Scalar>
inline Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> span_power_coefficients(
    const KnotVector& t, const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& P, int span) {
  const int K = t.degree();
  if (span < K || span >= t.n_ctrl() || !(t[span + 1] > t[span]))
    throw std::invalid_argument("span_power_coefficients: " + std::to_string(span) + " is not a nonempty knot span");
  if (P.cols() != t.n_ctrl()) throw std::invalid_argument("span_power_coefficients: wrong number of control points");
  BasisValues<Scalar> b;
  basis_derivatives(t, Scalar(t[span]), K, b);  // right-hand derivatives at the span start
  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> C =
      Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>::Zero(P.rows(), K + 1);
  double fact = 1.0;
  for (int k = 0; k <= K; ++k) {
    if (k > 0) fact *= k;
    for (int j = 0; j <= K; ++j) C.col(k) += b.d(k, j) * P.col(b.first + j) / Scalar(fact);
  }
  return C;
}

/// \brief Bernstein coefficients (n x (K+1)) on the span from power coefficients C in u = s - t_span.
template <typename Scalar>
inline Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> power_to_bernstein(
    const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& C, double h) {
  const int K = static_cast<int>(C.cols()) - 1;
  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> B =
      Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>::Zero(C.rows(), K + 1);
  double hk = 1.0;
  for (int k = 0; k <= K; ++k, hk *= h)
    for (int j = k; j <= K; ++j) B.col(j) += C.col(k) * Scalar(hk * binomial(j, k) / binomial(K, k));
  return B;
}

}  // namespace mcmotion
