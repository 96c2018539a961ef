// The truncated Taylor-series scalar: known expansions, truncation order, Eigen solves, nested Jets.
#include <mcmotion/math/polynomial.hpp>
#include <mcmotion/math/taylor.hpp>

#include "test_utils.hpp"

using namespace mcmotion;
constexpr int K = 7;
using T7 = Taylor<double, K>;

namespace {
double factorial(int m) { return m <= 1 ? 1.0 : m * factorial(m - 1); }
double binom(double a, int m) {
  double r = 1.0;
  for (int i = 0; i < m; ++i) r *= (a - i) / (i + 1);
  return r;
}
void expect_coefficients(const T7& f, const std::vector<double>& c, const char* what) {
  for (int m = 0; m <= K; ++m) EXPECT_NEAR(f.c[m], c[m], 1e-13) << what << " order " << m;
}
const T7 tau(0.0, 1.0);
}  // namespace

TEST(Taylor, KnownExpansions) {
  std::vector<double> e, l, s, co, sq, pw, geo;
  for (int m = 0; m <= K; ++m) {
    e.push_back(1.0 / factorial(m));
    l.push_back(m == 0 ? 0.0 : (m % 2 ? 1.0 : -1.0) / m);
    s.push_back(m % 2 ? (m % 4 == 1 ? 1.0 : -1.0) / factorial(m) : 0.0);
    co.push_back(m % 2 ? 0.0 : (m % 4 == 0 ? 1.0 : -1.0) / factorial(m));
    sq.push_back(binom(0.5, m));
    pw.push_back(binom(2.5, m));
    geo.push_back(1.0);
  }
  expect_coefficients(exp(tau), e, "exp");
  expect_coefficients(log(1.0 + tau), l, "log");
  expect_coefficients(sin(tau), s, "sin");
  expect_coefficients(cos(tau), co, "cos");
  expect_coefficients(sqrt(1.0 + tau), sq, "sqrt");
  expect_coefficients(pow(1.0 + tau, 2.5), pw, "pow");
  expect_coefficients(1.0 / (1.0 - tau), geo, "1/(1-t)");
  expect_coefficients(tan(tau), {0, 1, 0, 1.0 / 3, 0, 2.0 / 15, 0, 17.0 / 315}, "tan");
  expect_coefficients(atan2(tau, T7(1.0)), {0, 1, 0, -1.0 / 3, 0, 1.0 / 5, 0, -1.0 / 7}, "atan2");
  expect_coefficients(atan(tau), {0, 1, 0, -1.0 / 3, 0, 1.0 / 5, 0, -1.0 / 7}, "atan");
  expect_coefficients(asin(tau), {0, 1, 0, 1.0 / 6, 0, 3.0 / 40, 0, 5.0 / 112}, "asin");
  expect_coefficients(acos(tau), {M_PI / 2, -1, 0, -1.0 / 6, 0, -3.0 / 40, 0, -5.0 / 112}, "acos");
  expect_coefficients(abs(tau - 1.0), {1, -1, 0, 0, 0, 0, 0, 0}, "abs");
  // Polynomial arithmetic is exact below the truncation order: (1 + τ)^3 / (1 + τ) = (1 + τ)^2.
  const T7 p = (1.0 + tau) * (1.0 + tau) * (1.0 + tau) / (1.0 + tau);
  expect_coefficients(p, {1, 2, 1, 0, 0, 0, 0, 0}, "polynomial");
  EXPECT_TRUE(tau < T7(0.5));
  EXPECT_FALSE(isfinite(log(tau)));
}

// f(x0 + τ) − P(τ) = O(τ^{K+1}): halving τ divides the error by about 2^{K+1}, in every quadrant of atan2.
TEST(Taylor, TruncationErrorHasOrderKPlusOne) {
  auto f = [](const auto& x) {
    using std::atan2;
    using std::cos;
    using std::exp;
    using std::log;
    using std::pow;
    using std::sin;
    using std::sqrt;
    return atan2(sin(x) * exp(x / 3.0), -sqrt(1.0 + x * x)) / (2.0 + cos(x)) + pow(1.5 + x, 0.7) - log(2.0 + x) +
           asin(x / 4.0);
  };
  for (double x0 : {-0.7, 0.3, 1.1}) {
    const T7 P = f(x0 + tau);
    EXPECT_NEAR(P.c[0], f(x0), 1e-14);
    double prev = 0.0;
    for (double h : {0.1, 0.05}) {
      const double err = std::abs(f(x0 + h) - P(h));
      if (prev > 0.0) {
        EXPECT_GT(prev / err, 0.5 * std::pow(2.0, K + 1))
            << "x0 " << x0 << " h " << h << " err " << err << " prev " << prev;
      }
      prev = err;
    }
  }
}

// Inverse pairs give the identity to order K for any series, at any expansion point and in any quadrant.
TEST(Taylor, InverseFunctionsComposeToIdentity) {
  const T7 a = 0.3 + tau * 0.8 - tau * tau * 0.5 + tau * tau * tau * 0.2;  // a(0) = 0.3
  const T7 pos = 2.0 + a;
  auto expect_same = [](const T7& x, const T7& y, const char* what) {
    for (int m = 0; m <= K; ++m) EXPECT_NEAR(x.c[m], y.c[m], 1e-12) << what << " order " << m;
  };
  expect_same(exp(log(pos)), pos, "exp(log)");
  expect_same(sqrt(pos) * sqrt(pos), pos, "sqrt^2");
  expect_same(pow(pos, 1.7) * pow(pos, -1.7), T7(1.0), "pow");
  expect_same(pow(pos, 3.0), pos * pos * pos, "pow 3");
  expect_same(sin(a) * sin(a) + cos(a) * cos(a), T7(1.0), "sin^2 + cos^2");
  expect_same(tan(atan(a)), a, "tan(atan)");
  expect_same(sin(asin(a)), a, "sin(asin)");
  expect_same(cos(acos(a)), a, "cos(acos)");
  for (double theta0 : {0.4, 2.0, -2.5, -0.9}) {
    const T7 th = theta0 + a, r = 1.5 + 0.3 * a;
    expect_same(atan2(r * sin(th), r * cos(th)), th, "atan2");
  }
}

// Eigen's LDLT and LU work on Taylor matrices, and the solution satisfies A(τ) x(τ) = b(τ) to order K.
TEST(Taylor, EigenSolvesArePolynomialIdentities) {
  using M = Eigen::Matrix<T7, Eigen::Dynamic, Eigen::Dynamic>;
  using V = Eigen::Matrix<T7, Eigen::Dynamic, 1>;
  std::mt19937 rng(3);
  const int n = 6;
  Eigen::MatrixXd R0 = Eigen::MatrixXd::Random(n, n), R1 = Eigen::MatrixXd::Random(n, n);
  const Eigen::MatrixXd A0 = R0 * R0.transpose() + n * Eigen::MatrixXd::Identity(n, n), A1 = R1 + R1.transpose();
  const Eigen::VectorXd b0 = test::random_vector(n, rng), b1 = test::random_vector(n, rng);
  M A(n, n);
  V b(n);
  for (int i = 0; i < n; ++i) {
    b[i] = b0[i] + b1[i] * tau;
    for (int j = 0; j < n; ++j) A(i, j) = A0(i, j) + A1(i, j) * tau;
  }
  const V x = A.ldlt().solve(b), y = A.partialPivLu().solve(b);
  const V r = A * x - b;
  for (int i = 0; i < n; ++i)
    for (int m = 0; m <= K; ++m) {
      EXPECT_NEAR(r[i].c[m], 0.0, 1e-12);
      EXPECT_NEAR(x[i].c[m], y[i].c[m], 1e-12);
    }
  const double h = 0.05;
  const Eigen::VectorXd xd = (A0 + h * A1).ldlt().solve(b0 + h * b1);
  for (int i = 0; i < n; ++i) EXPECT_NEAR(x[i](h), xd[i], 1e-10);
  EXPECT_NEAR(x.norm().c[0], xd.norm() + 0.0 * h, 0.1);  // norm, sqrt through Eigen
}

// Taylor<Jet>: the gradient of every coefficient with respect to a parameter matches central differences.
TEST(Taylor, NestedJetGivesCoefficientGradients) {
  using J = ceres::Jet<double, 2>;
  using TJ = Taylor<J, K>;
  auto f = [](const auto& p0, const auto& p1, const auto& t) {
    return sin(p0 * t + p1) * sqrt(2.0 + t * p1) / (1.5 + cos(t * p0)) + atan2(t + p1, 2.0 + p0 * t);
  };
  const double p0 = 0.7, p1 = -0.4;
  const TJ tj(J(0.0), J(1.0));
  const TJ out = f(TJ(J(p0, 0)), TJ(J(p1, 1)), tj);
  const double h = 1e-6;
  const T7 a = f(T7(p0 + h), T7(p1), tau), b = f(T7(p0 - h), T7(p1), tau);
  const T7 c = f(T7(p0), T7(p1 + h), tau), d = f(T7(p0), T7(p1 - h), tau);
  const T7 v = f(T7(p0), T7(p1), tau);
  for (int m = 0; m <= K; ++m) {
    EXPECT_NEAR(out.c[m].a, v.c[m], 1e-14);
    EXPECT_NEAR(out.c[m].v[0], (a.c[m] - b.c[m]) / (2 * h), 1e-7) << "order " << m;
    EXPECT_NEAR(out.c[m].v[1], (c.c[m] - d.c[m]) / (2 * h), 1e-7) << "order " << m;
  }
}

// Bernstein coefficients bound the polynomial on [−1, 1] and equal it at the ends.
TEST(Taylor, BernsteinCoefficientsBoundThePolynomial) {
  const Eigen::MatrixXd M = taylor_to_bernstein_matrix(K);
  std::mt19937 rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd c = test::random_vector(K + 1, rng);
    const Eigen::VectorXd b = M * c;
    T7 p;
    for (int m = 0; m <= K; ++m) p.c[m] = c[m];
    EXPECT_NEAR(b[0], p(-1.0), 1e-12);
    EXPECT_NEAR(b[K], p(1.0), 1e-12);
    for (int i = 0; i <= 200; ++i) {
      const double t = -1.0 + i / 100.0;
      EXPECT_LE(p(t), b.maxCoeff() + 1e-12);
      EXPECT_GE(p(t), b.minCoeff() - 1e-12);
    }
  }
}
