#pragma once
// Shared helpers for the tests: models, random states, scalar-generic comparisons.
#include <gtest/gtest.h>

#include <mcmotion/mcmotion.hpp>
#include <random>
#include <string>

namespace mcmotion::test {

using Jet8 = ceres::Jet<double, 8>;

inline std::string data_path(const std::string& f) { return std::string(MCMOTION_TEST_DATA_DIR) + "/" + f; }
inline Model human38() { return urdf::load(data_path("human38.urdf")); }
/// For EXPECT_PRED2(test::contains, text, fragment): the failure prints both.
inline bool contains(const std::string& text, const std::string& fragment) {
  return text.find(fragment) != std::string::npos;
}

/// Random vector in [-s, s]^n with a fixed seed per call site.
inline Eigen::VectorXd random_vector(int n, std::mt19937& rng, double s = 1.0) {
  std::uniform_real_distribution<double> u(-s, s);
  Eigen::VectorXd x(n);
  for (int i = 0; i < n; ++i) x[i] = u(rng);
  return x;
}

/// A scalar of type S from a double value and (for Jets) a random derivative part.
template <typename S>
struct Seed {
  static S make(double x, std::mt19937&) { return S(x); }
};
template <int N>
struct Seed<ceres::Jet<double, N>> {
  static ceres::Jet<double, N> make(double x, std::mt19937& rng) {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    ceres::Jet<double, N> j(x);
    for (int k = 0; k < N; ++k) j.v[k] = u(rng);
    return j;
  }
};

template <typename S>
Eigen::Matrix<S, Eigen::Dynamic, 1> seeded(const Eigen::VectorXd& x, std::mt19937& rng) {
  Eigen::Matrix<S, Eigen::Dynamic, 1> r(x.size());
  for (int i = 0; i < x.size(); ++i) r[i] = Seed<S>::make(x[i], rng);
  return r;
}

/// Max |a - b| over values and, for Jets, over derivative parts too.
inline double scalar_diff(double a, double b) { return std::abs(a - b); }
template <int N>
double scalar_diff(const ceres::Jet<double, N>& a, const ceres::Jet<double, N>& b) {
  return std::max(std::abs(a.a - b.a), (a.v - b.v).cwiseAbs().maxCoeff());
}
template <typename DA, typename DB>
double max_diff(const Eigen::MatrixBase<DA>& A, const Eigen::MatrixBase<DB>& B) {
  EXPECT_EQ(A.rows(), B.rows());
  EXPECT_EQ(A.cols(), B.cols());
  double m = 0;
  for (int i = 0; i < A.rows(); ++i)
    for (int j = 0; j < A.cols(); ++j) m = std::max(m, scalar_diff(A(i, j), B(i, j)));
  return m;
}

inline Eigen::VectorXd values(const Eigen::VectorXd& x) { return x; }
template <int N>
Eigen::VectorXd values(const Eigen::Matrix<ceres::Jet<double, N>, Eigen::Dynamic, 1>& x) {
  Eigen::VectorXd r(x.size());
  for (int i = 0; i < x.size(); ++i) r[i] = x[i].a;
  return r;
}

/// Central finite difference of a vector function f(double t) at t = 0.
template <typename F>
Eigen::VectorXd central_difference(F f, double h = 1e-6) {
  return (f(h) - f(-h)) / (2 * h);
}

/// World-frame angular velocity from a central difference of rotations R(t).
inline Eigen::Vector3d angular_from_rotations(const Eigen::Matrix3d& Rp, const Eigen::Matrix3d& Rm, double h) {
  const Eigen::Matrix3d W = (Rp - Rm) / (2 * h) * ((Rp + Rm) / 2).transpose();  // Rdot R^T = [w]x
  return Eigen::Vector3d(W(2, 1) - W(1, 2), W(0, 2) - W(2, 0), W(1, 0) - W(0, 1)) / 2;
}

}  // namespace mcmotion::test
