#pragma once
/// \file
/// \brief Clamped knot vectors on the normalized time s in [0, 1] (paper eq. 3). Knots are plain doubles;
/// the evaluation point s may be any scalar (Jet, Taylor).

#include <Eigen/Core>
#include <stdexcept>
#include <string>
#include <vector>

#include "mcmotion/math/scalar.hpp"

namespace mcmotion {

/// Largest supported spline degree (fixed-size workspaces: evaluation never allocates).
constexpr int kMaxSplineDegree = 7;

class KnotVector {
 public:
  /// \brief Clamped knots with `n_ctrl - degree - 1` uniform interior knots.
  static KnotVector clamped_uniform(int degree, int n_ctrl) {
    check_degree(degree);
    check_count(degree, n_ctrl);
    const int n_interior = n_ctrl - degree - 1;
    std::vector<double> interior(n_interior);
    for (int i = 0; i < n_interior; ++i) interior[i] = double(i + 1) / double(n_interior + 1);
    return clamped(degree, interior);
  }

  /// \brief Clamped knots with the given interior knots (nondecreasing, strictly inside (0, 1),
  /// multiplicity at most `degree`); the number of control points is interior.size() + degree + 1.
  static KnotVector clamped(int degree, const std::vector<double>& interior) {
    check_degree(degree);
    std::vector<double> t(degree + 1, 0.0);
    for (double x : interior) {
      if (!(x > 0.0 && x < 1.0))
        throw std::invalid_argument("knot vector: interior knot " + std::to_string(x) + " not in (0, 1)");
      t.push_back(x);
    }
    t.insert(t.end(), degree + 1, 1.0);
    return KnotVector(degree, t);
  }

  /// \brief General clamped knot vector (first and last knots repeated degree + 1 times, at 0 and 1).
  KnotVector(int degree, std::vector<double> knots) : degree_(degree), t_(std::move(knots)) {
    check_degree(degree);
    const int n = static_cast<int>(t_.size());
    if (n < 2 * (degree + 1))
      throw std::invalid_argument("knot vector: too few knots for degree " + std::to_string(degree));
    for (int i = 0; i + 1 < n; ++i) {
      if (!std::isfinite(t_[i]) || t_[i + 1] < t_[i])
        throw std::invalid_argument("knot vector: knots are not nondecreasing at index " + std::to_string(i));
    }
    for (int i = 0; i <= degree; ++i)
      if (t_[i] != 0.0 || t_[n - 1 - i] != 1.0) throw std::invalid_argument("knot vector: not clamped on [0, 1]");
    for (int i = degree + 1; i + degree + 1 < n; ++i) {
      int mult = 1;
      while (i + mult < n - degree - 1 && t_[i + mult] == t_[i]) ++mult;
      if (mult > degree) throw std::invalid_argument("knot vector: interior knot multiplicity above the degree");
    }
  }

  int degree() const { return degree_; }
  int n_ctrl() const { return static_cast<int>(t_.size()) - degree_ - 1; }
  const std::vector<double>& knots() const { return t_; }
  double operator[](int i) const { return t_[i]; }

  /// \brief Index i of the span [t_i, t_{i+1}) containing s (the last nonempty span for s = 1).
  template <typename Scalar>
  int span(const Scalar& s_) const {
    const double s = scalar_value(s_);
    if (!(s >= 0.0 && s <= 1.0))
      throw std::invalid_argument("spline: normalized time " + std::to_string(s) + " outside [0, 1]");
    const int last = n_ctrl() - 1;  // span of s = 1
    if (s >= t_[last + 1]) return last;
    int lo = degree_, hi = last + 1;  // t_lo <= s < t_hi
    while (hi - lo > 1) {
      const int mid = (lo + hi) / 2;
      (s < t_[mid] ? hi : lo) = mid;
    }
    return lo;
  }

  /// \brief Nonempty spans [t_i, t_{i+1}): their first-knot indices i.
  std::vector<int> spans() const {
    std::vector<int> s;
    for (int i = degree_; i < n_ctrl(); ++i)
      if (t_[i + 1] > t_[i]) s.push_back(i);
    return s;
  }

 private:
  static void check_degree(int degree) {
    if (degree < 1 || degree > kMaxSplineDegree)
      throw std::invalid_argument("spline: degree " + std::to_string(degree) + " not in [1, " +
                                  std::to_string(kMaxSplineDegree) + "]");
  }
  static void check_count(int degree, int n_ctrl) {
    if (n_ctrl < degree + 1)
      throw std::invalid_argument("spline: " + std::to_string(n_ctrl) + " control points are too few for degree " +
                                  std::to_string(degree) + " (need at least " + std::to_string(degree + 1) + ")");
  }
  int degree_;
  std::vector<double> t_;
};

}  // namespace mcmotion
