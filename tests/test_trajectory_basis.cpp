// B-spline basis: partition of unity, polynomial reproduction, derivatives (finite differences, Jets).
#include "test_utils.hpp"

using namespace mcmotion;

namespace {
std::vector<KnotVector> knot_vectors() {
  std::vector<KnotVector> k;
  for (int p = 1; p <= kMaxSplineDegree; ++p) k.push_back(KnotVector::clamped_uniform(p, p + 6));
  k.push_back(KnotVector::clamped(3, {0.1, 0.15, 0.5, 0.5, 0.9}));  // nonuniform with a double knot
  k.push_back(KnotVector::clamped(5, {0.3, 0.31, 0.7}));
  return k;
}
}  // namespace

TEST(Basis, PartitionOfUnityAndNonnegativity) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  BasisValues<double> b;
  for (const auto& t : knot_vectors())
    for (int k = 0; k < 200; ++k) {
      const double s = k == 0 ? 0.0 : (k == 1 ? 1.0 : u(rng));
      basis_derivatives(t, s, t.degree(), b);
      EXPECT_NEAR(b.d.row(0).sum(), 1.0, 1e-14);
      EXPECT_GE(b.d.row(0).minCoeff(), -1e-15);
      for (int r = 1; r <= t.degree(); ++r) EXPECT_NEAR(b.d.row(r).sum(), 0.0, 1e-8 * std::pow(10.0, r));
      EXPECT_GE(b.first, 0);
      EXPECT_LE(b.first + t.degree(), t.n_ctrl() - 1);
    }
}

TEST(Basis, ReproducesPolynomialsUpToTheDegree) {
  std::mt19937 rng(2);
  for (const auto& t : knot_vectors()) {
    const int K = t.degree();
    const Eigen::VectorXd coef = test::random_vector(K + 1, rng);
    auto poly = [&](double s, int der) {  // der-th derivative of sum coef_k s^k
      double v = 0;
      for (int k = der; k <= K; ++k) {
        double f = 1;
        for (int r = 0; r < der; ++r) f *= (k - r);
        v += coef[k] * f * std::pow(s, k - der);
      }
      return v;
    };
    Eigen::VectorXd s = Eigen::VectorXd::LinSpaced(8 * t.n_ctrl(), 0.0, 1.0);
    Eigen::MatrixXd Y(1, s.size());
    for (int k = 0; k < s.size(); ++k) Y(0, k) = poly(s[k], 0);
    const SplineTrajectory spline(t, fit_control_points(t, s, Y), 1.0);
    Eigen::MatrixXd out(1, 4);
    for (double x : {0.0, 0.123, 0.5, 0.77, 1.0}) {
      spline.evaluate_normalized(x, std::min(3, K), out);
      for (int d = 0; d <= std::min(3, K); ++d)
        EXPECT_NEAR(out(0, d), poly(x, d), 1e-8) << "degree " << K << " derivative " << d;
    }
  }
}

TEST(Basis, DerivativesMatchFiniteDifferencesAndJets) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.02, 0.98);
  using Jet1 = ceres::Jet<double, 1>;
  for (const auto& t : knot_vectors()) {
    const int K = t.degree();
    BasisValues<double> b, bp, bm;
    BasisValues<Jet1> bj;
    for (int trial = 0; trial < 20; ++trial) {
      const double s = u(rng), h = 1e-6;
      basis_derivatives(t, s, K, b);
      if (t.span(s + h) != t.span(s - h)) continue;  // straddles a knot
      basis_derivatives(t, s + h, K, bp);
      basis_derivatives(t, s - h, K, bm);
      basis_derivatives(t, Jet1(s, 0), K, bj);
      for (int r = 0; r < K; ++r)
        for (int j = 0; j <= K; ++j) {
          const double fd = (bp.d(r, j) - bm.d(r, j)) / (2 * h);
          EXPECT_NEAR(b.d(r + 1, j), fd, 1e-5 * (1 + std::abs(fd))) << "degree " << K << " order " << r + 1;
          EXPECT_NEAR(bj.d(r, j).v[0], b.d(r + 1, j), 1e-9 * (1 + std::abs(b.d(r + 1, j))));
          EXPECT_NEAR(bj.d(r, j).a, b.d(r, j), 1e-12 * (1 + std::abs(b.d(r, j))));  // Jet divides by reciprocals
        }
    }
  }
}

TEST(Basis, BadInputIsRejected) {
  EXPECT_THROW(KnotVector::clamped_uniform(0, 5), std::invalid_argument);
  EXPECT_THROW(KnotVector::clamped_uniform(kMaxSplineDegree + 1, 20), std::invalid_argument);
  EXPECT_THROW(KnotVector::clamped_uniform(3, 3), std::invalid_argument);
  EXPECT_THROW(KnotVector(3, {0, 0, 0, 0, 0.6, 0.4, 1, 1, 1, 1}), std::invalid_argument);  // non-monotone
  EXPECT_THROW(KnotVector(3, {0, 0, 0, 0.1, 0.6, 1, 1, 1, 1}), std::invalid_argument);     // not clamped
  EXPECT_THROW(KnotVector::clamped(3, {0.5, 1.2}), std::invalid_argument);
  EXPECT_THROW(KnotVector::clamped(2, {0.5, 0.5, 0.5}), std::invalid_argument);  // multiplicity above degree
  const KnotVector t = KnotVector::clamped_uniform(3, 6);
  BasisValues<double> b;
  EXPECT_THROW(basis_functions(t, 1.5, b), std::invalid_argument);
  EXPECT_THROW(basis_functions(t, -0.1, b), std::invalid_argument);
  EXPECT_THROW(basis_functions(t, std::nan(""), b), std::invalid_argument);
  try {
    KnotVector::clamped_uniform(4, 3);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("too few"), std::string::npos) << e.what();
  }
}
