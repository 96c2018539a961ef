#pragma once
/// \file
/// \brief The jerk integral of eq. 14, exactly: with s = t / T,
///   int_0^T sum_j qdddot_j^2 dt = T^-5 sum_j p_j^T G p_j,   G_ab = int_0^1 b_a'''(s) b_b'''(s) ds,
/// G assembled span by span with Gauss-Legendre rules exact for the degree-2(K-3) integrand.

#include "mcmotion/math/gauss_legendre.hpp"
#include "mcmotion/trajectory/basis.hpp"

namespace mcmotion {

/// \brief Gram matrix of the derivatives of order `order` of the basis (m x m, banded), exact.
inline Eigen::MatrixXd derivative_gram_matrix(const KnotVector& t, int order = 3) {
  const int K = t.degree(), m = t.n_ctrl();
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(m, m);
  if (order > K) return G;
  const GaussLegendre gl(std::max(1, K - order + 1));  // exact for degree 2(K - order)
  BasisValues<double> b;
  for (int span : t.spans()) {
    const double a = t[span], h = t[span + 1] - a;
    for (int q = 0; q < gl.nodes.size(); ++q) {
      basis_derivatives(t, a + h * gl.nodes[q], order, b);
      for (int i = 0; i <= K; ++i)
        for (int j = 0; j <= K; ++j) G(b.first + i, b.first + j) += gl.weights[q] * h * b.d(order, i) * b.d(order, j);
    }
  }
  return G;
}

/// \brief int_0^T sum_j qdddot_j^2 dt for control points P (n x m) and duration T; optional gradients
/// dJ/dP (n x m) and dJ/dT.
template <typename Scalar>
inline Scalar jerk_integral(const Eigen::MatrixXd& G, const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& P,
                            const Scalar& T, Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>* dP = nullptr,
                            Scalar* dT = nullptr) {
  if (G.rows() != P.cols()) throw std::invalid_argument("jerk_integral: Gram matrix and control points disagree");
  if (!(scalar_value(T) > 0.0)) throw std::invalid_argument("jerk_integral: T must be positive");
  const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> PG = P * G.template cast<Scalar>();
  const Scalar quad = PG.cwiseProduct(P).sum();
  const Scalar T2 = T * T, inv_T5 = Scalar(1) / (T2 * T2 * T);
  if (dP) *dP = Scalar(2) * inv_T5 * PG;
  if (dT) *dT = Scalar(-5) * quad * inv_T5 / T;
  return inv_T5 * quad;
}

}  // namespace mcmotion
