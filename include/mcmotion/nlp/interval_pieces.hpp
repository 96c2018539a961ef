#pragma once
/// \file
/// \brief Pieces of the motion for the whole-interval constraints (docs/interval.md): the motion is cut into pieces
/// (each knot span, or a part of it); on a piece [s0, s1] with centre s_c and radius r, s = s_c + r τ with τ ∈ [−1, 1],
/// and the spline gives q, q̇ = q'(s)/T and q̈ = q''(s)/T² as polynomials in τ. Their Taylor coefficients
///   q_m = Σ_i b_i^{(m)}(s_c) P_i r^m / m!,  (q̇)_m = Σ_i b_i^{(m+1)}(s_c) P_i r^m / (m! T),
///   (q̈)_m = Σ_i b_i^{(m+2)}(s_c) P_i r^m / (m! T²)
/// seed a Taylor-scalar run of the pipeline; every constraint comes out as a polynomial in τ, and its
/// Bernstein coefficients on [−1, 1] bound it over the whole piece (taylor_to_bernstein_matrix).

#include <algorithm>
#include <cmath>
#include <vector>

#include "mcmotion/math/polynomial.hpp"
#include "mcmotion/math/taylor.hpp"
#include "mcmotion/trajectory/basis.hpp"

namespace mcmotion {
namespace nlp {

struct IntervalPiece {
  int span = 0;           ///< knot span index
  double s0 = 0, s1 = 0;  ///< normalized-time interval
  /// G[k](m, i): coefficient of P_{first+i} in the order-m Taylor coefficient of the k-th s-derivative
  /// (k = 0, 1, 2), i.e. b_i^{(m+k)}(s_c) r^m / m!.
  Eigen::MatrixXd G[3];
  int first = 0;  ///< first active control point
  double center() const { return 0.5 * (s0 + s1); }
  double radius() const { return 0.5 * (s1 - s0); }
  double at(double tau) const { return center() + radius() * tau; }
};

/// \brief Taylor table of a spline basis on the piece with centre `center` and radius `radius`:
/// out(m, i) = b_{first+i}^{(m+k)}(center) radius^m / m!, m = 0..order, i = 0..degree (the coefficient of
/// control point first+i in the order-m Taylor coefficient of the k-th s-derivative). Returns `first`.
inline int basis_taylor_table(const KnotVector& knots, double center, double radius, int order, int k,
                              Eigen::MatrixXd& out) {
  const int K = knots.degree();
  BasisValues<double> b;
  basis_derivatives(knots, center, K, b);
  out.setZero(order + 1, K + 1);
  double scale = 1.0;  // radius^m / m!
  for (int m = 0; m <= order; ++m) {
    if (m > 0) scale *= radius / m;
    if (m + k <= K) out.row(m) = scale * b.d.row(m + k).head(K + 1);
  }
  return b.first;
}

/// \brief Pieces [s0, s1] (each inside one knot span) with their Taylor coefficient tables up to `order`.
inline IntervalPiece make_piece(const KnotVector& knots, int span, double s0, double s1, int order) {
  if (!(s1 > s0) || s0 < knots[span] || s1 > knots[span + 1])
    throw std::invalid_argument("interval piece: [" + std::to_string(s0) + ", " + std::to_string(s1) +
                                "] is not inside knot span " + std::to_string(span));
  IntervalPiece p;
  p.span = span;
  p.s0 = s0;
  p.s1 = s1;
  for (int k = 0; k < 3; ++k) p.first = basis_taylor_table(knots, p.center(), p.radius(), order, k, p.G[k]);
  return p;
}

/// \brief Knot span `span` cut into `n` equal pieces, and also at every `breaks` value inside it (the
/// interior knots of another spline, e.g. a time-varying β, so that it too is one polynomial per piece).
inline std::vector<IntervalPiece> split_span(const KnotVector& knots, int span, int n,
                                             const std::vector<double>& breaks, int order) {
  if (n < 1) throw std::invalid_argument("interval pieces: need at least one piece per knot span");
  const double lo = knots[span], hi = knots[span + 1];
  std::vector<double> at;
  for (int k = 0; k <= n; ++k) at.push_back(k == n ? hi : lo + (hi - lo) * k / n);
  for (double b : breaks)
    if (b > lo && b < hi) at.push_back(b);
  std::sort(at.begin(), at.end());
  std::vector<IntervalPiece> out;
  for (std::size_t k = 0; k + 1 < at.size(); ++k)
    if (at[k + 1] - at[k] > 1e-12 * (hi - lo)) out.push_back(make_piece(knots, span, at[k], at[k + 1], order));
  return out;
}

/// \brief How a piece's rows become a polynomial of degree `order` in τ.
enum class IntervalPolynomial {
  /// the pipeline on Taylor<Jet> scalars, expanded at the piece centre (Taylor coefficients)
  Taylor,
  /// the double pipeline and its sample derivatives at order + 1 Chebyshev nodes of the piece,
  /// interpolated: the same kind of approximation (its error is measured the same way), at the cost of
  /// order + 1 samples instead of a Taylor<Jet> pass per chunk of 8 variables
  Chebyshev,
};

/// \brief Taylor coefficients (values) of q, q̇, q̈ on a piece from the control points P (nv x n) and T.
template <typename TS>
inline void piece_series(const IntervalPiece& p, const Eigen::MatrixXd& P, double T,
                         Eigen::Matrix<TS, Eigen::Dynamic, 1>& q, Eigen::Matrix<TS, Eigen::Dynamic, 1>& v,
                         Eigen::Matrix<TS, Eigen::Dynamic, 1>& a) {
  constexpr int N = TS::order;
  using C = typename TS::Coefficient;
  const int nv = static_cast<int>(P.rows()), K1 = static_cast<int>(p.G[0].cols());
  const Eigen::MatrixXd Pl = P.middleCols(p.first, K1);  // nv x (K+1)
  const double scale[3] = {1.0, 1.0 / T, 1.0 / (T * T)};
  Eigen::Matrix<TS, Eigen::Dynamic, 1>* out[3] = {&q, &v, &a};
  for (int k = 0; k < 3; ++k) {
    out[k]->resize(nv);
    const Eigen::MatrixXd coef = Pl * p.G[k].transpose() * scale[k];  // nv x (N+1)
    for (int j = 0; j < nv; ++j)
      for (int m = 0; m <= N; ++m) (*out[k])[j].c[m] = C(coef(j, m));
  }
}

}  // namespace nlp
}  // namespace mcmotion
