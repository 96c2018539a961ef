#pragma once
/// \file
/// \brief Polynomial bases and bounds on τ ∈ [−1, 1], in one place for the interval rows
/// (nlp/interval_rows.hpp), the whole-motion certificate (nlp/certify.hpp) and the span polynomials
/// (trajectory/span_polynomial.hpp): monomial (Horner) evaluation, Chebyshev nodes and interpolation,
/// the monomial-to-Bernstein map and the Bernstein branch and bound (de Casteljau subdivision).

#include <Eigen/Core>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <vector>

namespace mcmotion {

/// Binomial coefficient C(n, k) as a double.
inline double binomial(int n, int k) {
  double r = 1.0;
  for (int i = 1; i <= k; ++i) r = r * (n - k + i) / i;
  return r;
}

/// Σ_m c_m τ^m (coefficients lowest first), by Horner's rule.
template <typename Coefficients>
inline double horner(const Coefficients& c, double tau) {
  double y = 0.0;
  for (Eigen::Index m = static_cast<Eigen::Index>(c.size()) - 1; m >= 0; --m) y = y * tau + c[m];
  return y;
}

/// Chebyshev nodes τ_n = cos((2n + 1)π / (2(order + 1))), n = 0..order, on [−1, 1].
inline Eigen::VectorXd chebyshev_nodes(int order) {
  Eigen::VectorXd t(order + 1);
  const double pi = std::acos(-1.0);
  for (int n = 0; n <= order; ++n) t[n] = std::cos((2.0 * n + 1.0) * pi / (2.0 * (order + 1)));
  return t;
}

/// Square matrix taking values at `nodes` to the monomial coefficients of their interpolant (inverse Vandermonde).
inline Eigen::MatrixXd interpolation_to_monomial_matrix(const Eigen::VectorXd& nodes) {
  const int n = static_cast<int>(nodes.size());
  Eigen::MatrixXd V(n, n);
  for (int i = 0; i < n; ++i)
    for (int m = 0; m < n; ++m) V(i, m) = std::pow(nodes[i], m);
  return V.fullPivLu().inverse();
}

/// \brief Bounds of a polynomial on τ ∈ [−1, 1] from its Bernstein coefficients: row i of the returned
/// (K+1) x (K+1) matrix M gives b_i = Σ_m M(i, m) c_m from the monomial coefficients c_m, and
/// min_i b_i <= f(τ) <= max_i b_i on [−1, 1] (convex-hull property). τ = 2w − 1 maps w ∈ [0, 1] onto it.
inline Eigen::MatrixXd taylor_to_bernstein_matrix(int K) {
  // τ^m = (2w − 1)^m = Σ_j C(m, j) 2^j (−1)^{m−j} w^j; then w^j = Σ_{i≥j} C(i, j)/C(K, j) B_i(w).
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(K + 1, K + 1);  // W(j, m): coefficient of w^j in τ^m
  for (int m = 0; m <= K; ++m)
    for (int j = 0; j <= m; ++j) W(j, m) = binomial(m, j) * std::pow(2.0, j) * ((m - j) % 2 ? -1.0 : 1.0);
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(K + 1, K + 1);  // B(i, j): Bernstein coefficient i of w^j
  for (int j = 0; j <= K; ++j)
    for (int i = j; i <= K; ++i) B(i, j) = binomial(i, j) / binomial(K, j);
  return B * W;
}

/// Bernstein coefficients of the two halves of a polynomial given by its Bernstein coefficients (de Casteljau at 1/2).
inline void de_casteljau_halves(const Eigen::VectorXd& b, Eigen::VectorXd& left, Eigen::VectorXd& right) {
  const int n = static_cast<int>(b.size());
  Eigen::VectorXd w = b;
  left.resize(n);
  right.resize(n);
  for (int k = 0; k < n; ++k) {
    left[k] = w[0];
    right[n - 1 - k] = w[n - 1 - k];
    for (int i = 0; i + 1 < n - k; ++i) w[i] = 0.5 * (w[i] + w[i + 1]);
  }
}

/// \brief Upper bound of the maximum over the interval of the polynomial with Bernstein coefficients b,
/// within `gap` of the true maximum unless `depth` halvings (or 4096 boxes) come first: branch and bound on
/// the hull property (the largest coefficient bounds a box; the end coefficients are attained values).
inline double bernstein_maximum(const Eigen::VectorXd& b, int depth, double gap) {
  struct Box {
    Eigen::VectorXd b;
    int depth;
  };
  const Eigen::Index n = b.size();
  double attained = std::max(b[0], b[n - 1]), upper = attained;
  std::vector<Box> stack{{b, 0}};
  for (int boxes = 0; !stack.empty(); ++boxes) {
    Box box = std::move(stack.back());
    stack.pop_back();
    const double hull = box.b.maxCoeff();
    if (hull <= attained + gap || box.depth >= depth || boxes >= 4096) {
      upper = std::max(upper, hull);
      continue;
    }
    Eigen::VectorXd l, r;
    de_casteljau_halves(box.b, l, r);
    attained = std::max(attained, l[n - 1]);
    stack.push_back({std::move(l), box.depth + 1});
    stack.push_back({std::move(r), box.depth + 1});
  }
  return upper;
}

}  // namespace mcmotion
