#pragma once
/// \file
/// \brief Spline trajectories q_j(t) = sum_i b_i(t / T) p_{j,i} (paper eq. 3) of n coordinates with m
/// control points each, over a duration T. With s = t / T:
///   qdot = q'(s) / T,  qddot = q''(s) / T^2,  qdddot = q'''(s) / T^3.
/// Control points, T and t may be Jets (derivatives with respect to them flow through).

#include "mcmotion/trajectory/basis.hpp"

namespace mcmotion {

template <typename Scalar_>
class SplineTrajectoryTpl {
 public:
  using Scalar = Scalar_;
  using MatrixX = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using VectorX = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;

  /// \param control_points n x m (row j: the control points of coordinate j)
  SplineTrajectoryTpl(KnotVector knots, MatrixX control_points, Scalar duration)
      : knots_(std::move(knots)), P_(std::move(control_points)), T_(duration) {
    if (P_.cols() != knots_.n_ctrl())
      throw std::invalid_argument("spline: " + std::to_string(P_.cols()) +
                                  " control points per coordinate, the knots need " + std::to_string(knots_.n_ctrl()));
    check_duration(T_);
  }

  const KnotVector& knots() const { return knots_; }
  int degree() const { return knots_.degree(); }
  int n_coordinates() const { return static_cast<int>(P_.rows()); }
  int n_ctrl() const { return static_cast<int>(P_.cols()); }
  const MatrixX& control_points() const { return P_; }
  MatrixX& control_points() { return P_; }
  const Scalar& duration() const { return T_; }
  void set_duration(const Scalar& T) {
    check_duration(T);
    T_ = T;
  }

  /// \brief d^k q / ds^k at normalized time s for k = 0..order, into the columns of `out` (n x (order+1)).
  template <typename Derived>
  void evaluate_normalized(const Scalar& s, int order, const Eigen::MatrixBase<Derived>& out_) const {
    auto& out = const_cast<Eigen::MatrixBase<Derived>&>(out_);
    if (out.rows() != n_coordinates() || out.cols() < order + 1)
      throw std::invalid_argument("spline: output must be n x (order + 1)");
    BasisValues<Scalar> b;
    basis_derivatives(knots_, s, order, b);
    out.leftCols(order + 1).setZero();
    for (int k = 0; k <= order; ++k)
      for (int j = 0; j <= degree(); ++j) out.col(k) += b.d(k, j) * P_.col(b.first + j);
  }

  /// \brief q, qdot, qddot, qdddot at time t in [0, T] (the columns of `out`, n x (order + 1), order <= 3).
  template <typename Derived>
  void evaluate(const Scalar& t, int order, const Eigen::MatrixBase<Derived>& out_) const {
    auto& out = const_cast<Eigen::MatrixBase<Derived>&>(out_);
    evaluate_normalized(normalized_time(t), order, out);
    const Scalar inv_T = Scalar(1) / T_;
    Scalar f = inv_T;
    for (int k = 1; k <= order; ++k, f *= inv_T) out.col(k) *= f;
  }

  VectorX position(const Scalar& t) const { return derivative(t, 0); }
  VectorX velocity(const Scalar& t) const { return derivative(t, 1); }
  VectorX acceleration(const Scalar& t) const { return derivative(t, 2); }
  VectorX jerk(const Scalar& t) const { return derivative(t, 3); }

  /// \brief s = t / T, checked to lie in [0, 1] (a rounding excess of 1e-12 is clamped).
  Scalar normalized_time(const Scalar& t) const {
    Scalar s = t / T_;
    const double sv = scalar_value(s);
    if (sv > 1.0 && sv < 1.0 + 1e-12) s = s - Scalar(sv - 1.0);
    if (sv < 0.0 && sv > -1e-12) s = s - Scalar(sv);
    return s;
  }

  template <typename NewScalar>
  SplineTrajectoryTpl<NewScalar> cast() const {
    return SplineTrajectoryTpl<NewScalar>(knots_, P_.template cast<NewScalar>(), NewScalar(T_));
  }

 private:
  VectorX derivative(const Scalar& t, int k) const {
    MatrixX out(n_coordinates(), k + 1);
    evaluate(t, k, out);
    return out.col(k);
  }
  static void check_duration(const Scalar& T) {
    if (!(scalar_value(T) > 0.0) || !is_finite_value(T))
      throw std::invalid_argument("spline: duration T = " + std::to_string(scalar_value(T)) + " must be positive");
  }

  KnotVector knots_;
  MatrixX P_;
  Scalar T_;
};

using SplineTrajectory = SplineTrajectoryTpl<double>;

}  // namespace mcmotion
