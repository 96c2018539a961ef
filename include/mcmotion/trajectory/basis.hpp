#pragma once
/// \file
/// \brief B-spline basis functions and their derivatives (Cox-de Boor recursion; the derivative
/// scheme of Piegl & Tiller, The NURBS Book, algorithm A2.3). At any s only K+1 functions are nonzero:
/// b_{first}, ..., b_{first+K}; their values are the exact, sparse derivative of q(s) with respect to
/// the control points.

#include <array>

#include "mcmotion/trajectory/knot_vector.hpp"

namespace mcmotion {

/// \brief The K+1 nonzero basis functions at s and their derivatives up to `order` (rows = order).
template <typename Scalar>
struct BasisValues {
  using Table = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor, kMaxSplineDegree + 1,
                              kMaxSplineDegree + 1>;
  int first = 0;  ///< index of the first nonzero basis function (= span - degree)
  Table d;        ///< d(k, j) = d^k b_{first + j} / ds^k
};

/// \brief Nonzero basis functions at s with derivatives up to `order` (derivatives above the degree are 0).
template <typename Scalar>
inline void basis_derivatives(const KnotVector& knots, const Scalar& s, int order, BasisValues<Scalar>& out) {
  const int p = knots.degree();
  if (order < 0) throw std::invalid_argument("basis_derivatives: negative derivative order");
  if (order > kMaxSplineDegree)
    throw std::invalid_argument("basis_derivatives: derivative order above the maximum degree");
  const int span = knots.span(s);
  out.first = span - p;
  out.d.setZero(order + 1, p + 1);
  constexpr int M = kMaxSplineDegree + 1;
  std::array<std::array<Scalar, M>, M> ndu;  // upper triangle: basis of each degree; lower: knot differences
  std::array<Scalar, M> left, right;
  ndu[0][0] = Scalar(1);
  for (int j = 1; j <= p; ++j) {
    left[j] = s - knots[span + 1 - j];
    right[j] = knots[span + j] - s;
    Scalar saved(0);
    for (int r = 0; r < j; ++r) {
      ndu[j][r] = right[r + 1] + left[j - r];
      const Scalar temp = ndu[r][j - 1] / ndu[j][r];
      ndu[r][j] = saved + right[r + 1] * temp;
      saved = left[j - r] * temp;
    }
    ndu[j][j] = saved;
  }
  for (int j = 0; j <= p; ++j) out.d(0, j) = ndu[j][p];
  const int n = std::min(order, p);
  std::array<std::array<Scalar, M>, 2> a;
  for (int r = 0; r <= p; ++r) {
    int s1 = 0, s2 = 1;
    a[0][0] = Scalar(1);
    for (int k = 1; k <= n; ++k) {
      Scalar d(0);
      const int rk = r - k, pk = p - k;
      if (r >= k) {
        a[s2][0] = a[s1][0] / ndu[pk + 1][rk];
        d = a[s2][0] * ndu[rk][pk];
      }
      const int j1 = rk >= -1 ? 1 : -rk;
      const int j2 = (r - 1 <= pk) ? k - 1 : p - r;
      for (int j = j1; j <= j2; ++j) {
        a[s2][j] = (a[s1][j] - a[s1][j - 1]) / ndu[pk + 1][rk + j];
        d += a[s2][j] * ndu[rk + j][pk];
      }
      if (r <= pk) {
        a[s2][k] = -a[s1][k - 1] / ndu[pk + 1][r];
        d += a[s2][k] * ndu[r][pk];
      }
      out.d(k, r) = d;
      std::swap(s1, s2);
    }
  }
  double factor = p;
  for (int k = 1; k <= n; ++k) {
    for (int j = 0; j <= p; ++j) out.d(k, j) *= Scalar(factor);
    factor *= (p - k);
  }
}

/// \brief Values of the K+1 nonzero basis functions at s.
template <typename Scalar>
inline void basis_functions(const KnotVector& knots, const Scalar& s, BasisValues<Scalar>& out) {
  basis_derivatives(knots, s, 0, out);
}

}  // namespace mcmotion
