// Splines over a free duration: time scaling, derivative in T, boundary conditions, exact bounds,
// jerk integral, fitting and per-span polynomials.
#include "test_utils.hpp"

using namespace mcmotion;

namespace {
SplineTrajectory random_spline(std::mt19937& rng, int n = 4, int K = 5, int m = 10, double T = 1.7) {
  const KnotVector t = KnotVector::clamped_uniform(K, m);
  Eigen::MatrixXd P(n, m);
  for (int j = 0; j < n; ++j) P.row(j) = test::random_vector(m, rng).transpose();
  return SplineTrajectory(t, P, T);
}
}  // namespace

TEST(Spline, TimeDerivativesMatchFiniteDifferences) {
  std::mt19937 rng(1);
  const SplineTrajectory sp = random_spline(rng);
  for (double t : {0.1, 0.55, 1.2, 1.6}) {
    const double h = 1e-6;
    EXPECT_LT((sp.velocity(t) - (sp.position(t + h) - sp.position(t - h)) / (2 * h)).norm(), 1e-6);
    EXPECT_LT((sp.acceleration(t) - (sp.velocity(t + h) - sp.velocity(t - h)) / (2 * h)).norm(), 1e-5);
    EXPECT_LT((sp.jerk(t) - (sp.acceleration(t + h) - sp.acceleration(t - h)) / (2 * h)).norm(), 1e-4);
  }
}

TEST(Spline, DerivativeWithRespectToDurationMatchesFiniteDifferences) {
  // At a fixed time t, q depends on T through s = t / T: Jets on T against central differences.
  std::mt19937 rng(2);
  const SplineTrajectory sp = random_spline(rng);
  using Jet1 = ceres::Jet<double, 1>;
  const auto spj = sp.cast<Jet1>();
  const double t = 0.9, T = sp.duration(), h = 1e-6;
  auto at_T = [&](double TT) {
    SplineTrajectory s2 = sp;
    s2.set_duration(TT);
    Eigen::MatrixXd out(sp.n_coordinates(), 4);
    s2.evaluate(t, 3, out);
    return out;
  };
  SplineTrajectoryTpl<Jet1> sj = spj;
  sj.set_duration(Jet1(T, 0));
  Eigen::Matrix<Jet1, Eigen::Dynamic, Eigen::Dynamic> out(sp.n_coordinates(), 4);
  sj.evaluate(Jet1(t), 3, out);
  const Eigen::MatrixXd fd = (at_T(T + h) - at_T(T - h)) / (2 * h);
  for (int j = 0; j < sp.n_coordinates(); ++j)
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(out(j, k).v[0], fd(j, k), 1e-5 * (1 + std::abs(fd(j, k))));
}

TEST(Spline, BoundaryConditionsHoldForAnyFreeControlPoints) {
  const KnotVector t = KnotVector::clamped_uniform(5, 9);
  std::vector<CoordinateConditions> c(3);
  c[0].start = {0.4, true, true};
  c[0].end = {-0.2, true, true};
  c[1].start = {std::nullopt, true, false};  // free position, zero velocity
  c[2].end = {1.0, false, false};
  const ControlPointParameterization param(3, t, c);
  EXPECT_EQ(param.n_free(), (9 - 6) + (9 - 1) + (9 - 1));
  std::mt19937 rng(3);
  const SplineTrajectory sp(t, param.control_points(test::random_vector(param.n_free(), rng)), 2.0);
  Eigen::MatrixXd s0(3, 3), s1(3, 3);
  sp.evaluate(0.0, 2, s0);
  sp.evaluate(2.0, 2, s1);
  EXPECT_NEAR(s0(0, 0), 0.4, 1e-14);
  EXPECT_NEAR(s1(0, 0), -0.2, 1e-14);
  EXPECT_NEAR(s1(2, 0), 1.0, 1e-14);
  for (int k = 1; k <= 2; ++k) {
    EXPECT_NEAR(s0(0, k), 0.0, 1e-12);
    EXPECT_NEAR(s1(0, k), 0.0, 1e-12);
  }
  EXPECT_NEAR(s0(1, 1), 0.0, 1e-12);
  EXPECT_GT(std::abs(s0(1, 2)), 1e-6);  // acceleration left free
  // Round trip of the decision vector.
  const Eigen::VectorXd x = test::random_vector(param.n_free(), rng);
  EXPECT_LT((param.free_values(param.control_points(x)) - x).norm(), 1e-15);
}

TEST(Spline, ContradictoryBoundaryConditionsAreReported) {
  const KnotVector t = KnotVector::clamped_uniform(3, 4);
  std::vector<CoordinateConditions> c(1);
  c[0].start = {0.0, true, true};  // ties p0..p2
  c[0].end = {1.0, true, true};    // ties p3..p1: the same group, another position
  EXPECT_THROW(ControlPointParameterization(1, t, c), std::invalid_argument);
  c[0].end = {0.0, true, true};  // consistent: a constant spline
  EXPECT_EQ(ControlPointParameterization(1, t, c).n_free(), 0);
  c[0].start = {0.0, false, true};
  EXPECT_THROW(ControlPointParameterization(1, t, c), std::invalid_argument);
  EXPECT_THROW(ControlPointParameterization(2, t, c), std::invalid_argument);  // wrong count
  EXPECT_THROW(SplineTrajectory(t, Eigen::MatrixXd::Zero(1, 4), 0.0), std::invalid_argument);
  EXPECT_THROW(SplineTrajectory(t, Eigen::MatrixXd::Zero(1, 4), -1.0), std::invalid_argument);
  EXPECT_THROW(SplineTrajectory(t, Eigen::MatrixXd::Zero(1, 5), 1.0), std::invalid_argument);
  const SplineTrajectory sp(t, Eigen::MatrixXd::Zero(1, 4), 1.0);
  EXPECT_THROW(sp.position(1.5), std::invalid_argument);
}

TEST(Bounds, HoldOnADenseSampleAndAreTightOnALine) {
  std::mt19937 rng(4);
  for (const KnotVector& t : {KnotVector::clamped_uniform(5, 10), KnotVector::clamped(4, {0.1, 0.4, 0.45, 0.8})}) {
    const int n = 3, m = t.n_ctrl();
    const Eigen::Vector3d vmax(1.0, 2.0, 0.5), amax(3.0, 5.0, 2.0), lo(-1, -0.5, 0), hi(1, 0.5, 2);
    const SplineLinearBounds vb = velocity_bounds(t, vmax), ab = acceleration_bounds(t, amax);
    EXPECT_EQ(vb.A.rows(), 2 * n * (m - 1));
    EXPECT_EQ(vb.A.cols(), n * m + 1);
    int satisfied = 0;
    for (int trial = 0; trial < 20; ++trial) {
      Eigen::MatrixXd P(n, m);
      for (int j = 0; j < n; ++j)
        P.row(j) = (lo[j] + (hi[j] - lo[j]) * (test::random_vector(m, rng).array() + 1) / 2).transpose();
      Eigen::VectorXd z = Eigen::VectorXd::Zero(n * m + 1);
      for (int j = 0; j < n; ++j) z.segment(j * m, m) = P.row(j).transpose();
      // Smallest T the rows allow (row r: a_r . p + c_r T^k <= 0 with c_r < 0), with a small margin.
      const Eigen::VectorXd rv = vb.A * z, ra = ab.A * z;
      double Tv = 0, Ta = 0;
      for (int r = 0; r < rv.size(); ++r) Tv = std::max(Tv, rv[r] / -vb.A.coeff(r, n * m));
      for (int r = 0; r < ra.size(); ++r) Ta = std::max(Ta, std::sqrt(std::max(0.0, ra[r] / -ab.A.coeff(r, n * m))));
      const double T = std::max(Tv, Ta) * (1.0 + 0.01 * trial);
      z[n * m] = T;
      Eigen::VectorXd z2 = z;
      z2[n * m] = T * T;
      ASSERT_LE((vb.A * z).maxCoeff(), 1e-12);
      ASSERT_LE((ab.A * z2).maxCoeff(), 1e-12);
      ++satisfied;
      const SplineTrajectory sp(t, P, T);
      Eigen::MatrixXd out(n, 3);
      double worst = 0;
      for (int k = 0; k <= 2000; ++k) {
        sp.evaluate(T * k / 2000.0, 2, out);
        for (int j = 0; j < n; ++j) {
          EXPECT_LE(out(j, 0), hi[j] + 1e-12);
          EXPECT_GE(out(j, 0), lo[j] - 1e-12);
          EXPECT_LE(std::abs(out(j, 1)), vmax[j] + 1e-12);
          EXPECT_LE(std::abs(out(j, 2)), amax[j] + 1e-12);
          worst = std::max({worst, std::abs(out(j, 1)) / vmax[j], std::abs(out(j, 2)) / amax[j]});
        }
      }
      EXPECT_GT(worst, 0.2);  // the sample does come near the limits (the bounds are not vacuous)
    }
    EXPECT_GE(satisfied, 20);
    // Tight: q(s) = vmax T s (control points at the Greville abscissae) has |qdot| = vmax exactly, and every
    // velocity row of the + sign is active.
    const double T = 2.0;
    Eigen::MatrixXd P(n, m);
    for (int i = 0; i < m; ++i) {
      double g = 0;
      for (int k = 1; k <= t.degree(); ++k) g += t[i + k];
      P.col(i) = vmax * T * g / t.degree();
    }
    Eigen::VectorXd z(n * m + 1);
    for (int j = 0; j < n; ++j) z.segment(j * m, m) = P.row(j).transpose();
    z[n * m] = T;
    const Eigen::VectorXd r = vb.A * z;
    EXPECT_LT(r.maxCoeff(), 1e-12);
    EXPECT_GT(r.maxCoeff(), -1e-12);  // active
    const SplineTrajectory sp(t, P, T);
    EXPECT_NEAR(sp.velocity(0.37 * T)[1], vmax[1], 1e-12);
  }
  EXPECT_THROW(velocity_bounds(KnotVector::clamped_uniform(3, 5), Eigen::Vector2d(-1, 1)), std::invalid_argument);
}

TEST(Jerk, GramIntegralMatchesQuadratureAndItsGradient) {
  std::mt19937 rng(5);
  for (const KnotVector& t : {KnotVector::clamped_uniform(5, 10), KnotVector::clamped(4, {0.2, 0.25, 0.7}),
                              KnotVector::clamped_uniform(3, 7)}) {
    Eigen::MatrixXd P(3, t.n_ctrl());
    for (int j = 0; j < 3; ++j) P.row(j) = test::random_vector(t.n_ctrl(), rng).transpose();
    const double T = 1.3;
    const SplineTrajectory sp(t, P, T);
    const Eigen::MatrixXd G = derivative_gram_matrix(t, 3);
    Eigen::MatrixXd dP;
    double dT;
    const double J = jerk_integral<double>(G, P, T, &dP, &dT);
    // Fine composite Simpson rule per span (the integrand is smooth inside a span).
    double ref = 0;
    for (int span : t.spans()) {
      const int N = 400;
      const double a = t[span] * T, b = t[span + 1] * T, h = (b - a) / N;
      for (int k = 0; k <= N; ++k) {
        const double w = (k == 0 || k == N) ? 1 : (k % 2 ? 4 : 2);
        const double tk = std::min(a + k * h, b - 1e-13);
        ref += w * h / 3 * sp.jerk(std::max(tk, a)).squaredNorm();
      }
    }
    EXPECT_NEAR(J, ref, 1e-8 * ref);
    const double h = 1e-6;
    EXPECT_NEAR(dT, (jerk_integral<double>(G, P, T + h) - jerk_integral<double>(G, P, T - h)) / (2 * h),
                1e-6 * std::abs(dT));
    Eigen::MatrixXd Pp = P, Pm = P;
    Pp(1, 3) += h;
    Pm(1, 3) -= h;
    EXPECT_NEAR(dP(1, 3), (jerk_integral<double>(G, Pp, T) - jerk_integral<double>(G, Pm, T)) / (2 * h),
                1e-6 * (1 + std::abs(dP(1, 3))));
  }
}

TEST(Fit, RecoversASplineFromItsSamples) {
  std::mt19937 rng(6);
  const SplineTrajectory sp = random_spline(rng, 3, 5, 12, 1.0);
  const Eigen::VectorXd s = Eigen::VectorXd::LinSpaced(60, 0.0, 1.0);
  Eigen::MatrixXd Y(3, s.size());
  for (int k = 0; k < s.size(); ++k) Y.col(k) = sp.position(s[k]);
  EXPECT_LT((fit_control_points(sp.knots(), s, Y) - sp.control_points()).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_THROW(fit_control_points(sp.knots(), Eigen::VectorXd::LinSpaced(3, 0.0, 1.0), Y.leftCols(3)),
               std::invalid_argument);
}

TEST(SpanPolynomial, ReproducesTheSplineAndBernsteinBoundsIt) {
  std::mt19937 rng(7);
  const SplineTrajectory sp = random_spline(rng, 2, 5, 9, 1.0);
  const KnotVector& t = sp.knots();
  for (int span : t.spans()) {
    const Eigen::MatrixXd C = span_power_coefficients<double>(t, sp.control_points(), span);
    const double a = t[span], h = t[span + 1] - a;
    const Eigen::MatrixXd B = power_to_bernstein<double>(C, h);
    for (int k = 0; k <= 50; ++k) {
      const double u = h * k / 50.0;
      Eigen::Vector2d poly = Eigen::Vector2d::Zero();
      for (int d = 0; d <= t.degree(); ++d) poly += C.col(d) * std::pow(u, d);
      const Eigen::VectorXd q = sp.position(std::min(a + u, 1.0));
      EXPECT_LT((poly - q).norm(), 1e-12);
      for (int j = 0; j < 2; ++j) {
        EXPECT_LE(q[j], B.row(j).maxCoeff() + 1e-12);
        EXPECT_GE(q[j], B.row(j).minCoeff() - 1e-12);
      }
    }
    // Bernstein end coefficients are the end values.
    EXPECT_LT((B.col(0) - sp.position(a)).norm(), 1e-12);
    EXPECT_LT((B.col(t.degree()) - sp.position(t[span + 1])).norm(), 1e-12);
  }
  EXPECT_THROW(span_power_coefficients<double>(t, sp.control_points(), 0), std::invalid_argument);
}
