#pragma once
/// \file
/// \brief Bounds that hold for every t in [0, T], from the convex-hull property of B-splines.
///
/// The basis functions are nonnegative and sum to one, so q(s) is a convex combination of the K+1
/// control points active at s: bounding every control point bounds q(t) for all t. The derivative of a
/// spline is a spline of degree K-1 on the same knots (without the end ones) with control points
///   d_i = K (p_{i+1} - p_i) / (t_{i+K+1} - t_{i+1}),   i = 0..m-2,
/// and the second derivative one of degree K-2 with
///   e_i = (K-1) (d_{i+1} - d_i) / (t_{i+K+1} - t_{i+2}),   i = 0..m-3.
/// Since qdot = q'(s)/T and qddot = q''(s)/T^2, |qdot| <= vmax for all t follows from |d_i| <= vmax T,
/// which is linear in (p, T), and |qddot| <= amax from |e_i| <= amax T^2, linear in (p, T^2).
/// The bounds are sufficient, not necessary (conservative): the control polygon encloses the curve, and
/// it touches it only at the ends and where K consecutive control points are equal or collinear (e.g. a
/// straight line, where the bound is tight).
///
/// Layout: the columns are the control points flattened coordinate-major (column j*m + i is p_{j,i}),
/// then one column for T (velocity rows) or T^2 (acceleration rows).

#include <Eigen/Sparse>
#include <limits>
#include <vector>

#include "mcmotion/trajectory/knot_vector.hpp"

namespace mcmotion {

/// \brief Rows lower <= A [p; T^power] <= upper, with the coordinate and derivative index of each row.
struct SplineLinearBounds {
  Eigen::SparseMatrix<double, Eigen::RowMajor> A;
  Eigen::VectorXd lower, upper;
  int duration_power = 1;       ///< the last column multiplies T^duration_power
  std::vector<int> coordinate;  ///< coordinate of each row
  std::vector<int> index;       ///< derivative control point of each row
};

namespace detail {
/// Rows of the control points of the `order`-th derivative (in s) as combinations of the p_i.
inline std::vector<std::vector<std::pair<int, double>>> derivative_control_points(const KnotVector& t, int order) {
  const int K = t.degree(), m = t.n_ctrl();
  std::vector<std::vector<std::pair<int, double>>> rows(m);
  for (int i = 0; i < m; ++i) rows[i] = {{i, 1.0}};
  for (int r = 1; r <= order; ++r) {
    std::vector<std::vector<std::pair<int, double>>> next(m - r);
    const double k = K - r + 1;
    for (int i = 0; i < m - r; ++i) {
      const double h = t[i + K + 1] - t[i + r];
      if (h <= 0) continue;  // zero-length support: that derivative control point does not exist
      for (const auto& e : rows[i + 1]) next[i].push_back({e.first, k * e.second / h});
      for (const auto& e : rows[i]) next[i].push_back({e.first, -k * e.second / h});
    }
    rows = std::move(next);
  }
  return rows;
}

inline SplineLinearBounds derivative_bounds(const KnotVector& t, const Eigen::VectorXd& limit, int order) {
  const int n = static_cast<int>(limit.size()), m = t.n_ctrl();
  if (t.degree() < order) throw std::invalid_argument("spline bounds: degree below the derivative order");
  if ((limit.array() < 0).any() || limit.hasNaN()) throw std::invalid_argument("spline bounds: negative or NaN limit");
  const auto d = derivative_control_points(t, order);
  std::vector<Eigen::Triplet<double>> trip;
  SplineLinearBounds b;
  b.duration_power = order;
  int row = 0;
  for (int j = 0; j < n; ++j) {
    if (!std::isfinite(limit[j])) continue;
    for (int i = 0; i < static_cast<int>(d.size()); ++i) {
      if (d[i].empty()) continue;
      // d_i - limit T^order <= 0  and  d_i + limit T^order >= 0
      for (int sign : {1, -1}) {
        for (const auto& e : d[i]) trip.emplace_back(row, j * m + e.first, sign * e.second);
        trip.emplace_back(row, n * m, -limit[j]);
        b.coordinate.push_back(j);
        b.index.push_back(i);
        ++row;
      }
    }
  }
  b.A.resize(row, n * m + 1);
  b.A.setFromTriplets(trip.begin(), trip.end());
  b.lower = Eigen::VectorXd::Constant(row, -std::numeric_limits<double>::infinity());
  b.upper = Eigen::VectorXd::Zero(row);
  return b;
}
}  // namespace detail

/// \brief Control-point bounds (n x m matrices) giving lower <= q_j(t) <= upper for all t.
inline std::pair<Eigen::MatrixXd, Eigen::MatrixXd> position_bounds(const KnotVector& t, const Eigen::VectorXd& lower,
                                                                   const Eigen::VectorXd& upper) {
  if (lower.size() != upper.size()) throw std::invalid_argument("spline bounds: lower and upper sizes differ");
  if ((lower.array() > upper.array()).any()) throw std::invalid_argument("spline bounds: lower above upper");
  return {lower.replicate(1, t.n_ctrl()), upper.replicate(1, t.n_ctrl())};
}

/// \brief |qdot_j(t)| <= vmax_j for all t, as rows in (p, T). Infinite limits give no rows.
inline SplineLinearBounds velocity_bounds(const KnotVector& t, const Eigen::VectorXd& vmax) {
  return detail::derivative_bounds(t, vmax, 1);
}

/// \brief |qddot_j(t)| <= amax_j for all t, as rows in (p, T^2).
inline SplineLinearBounds acceleration_bounds(const KnotVector& t, const Eigen::VectorXd& amax) {
  return detail::derivative_bounds(t, amax, 2);
}

}  // namespace mcmotion
