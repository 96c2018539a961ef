// Cases with a known answer: pendulums and a free-falling body.
#include "test_utils.hpp"

using namespace mcmotion;

TEST(ClosedForms, SinglePendulum) {
  const double m = 2.0, l = 0.7, Ic = 0.05, g = 9.81;
  const Model model = sample_models::pendulum(m, l, Ic);
  Data data(model);
  for (double q : {0.0, 0.4, -1.3, 2.9}) {
    const double qd = 0.8, qdd = -1.7;
    Eigen::VectorXd Q(1), V(1), A(1);
    Q << q;
    V << qd;
    A << qdd;
    // Hinge about +y at the origin, bob at (0, 0, -l) rotated by q: torque about +y.
    const double expected = (m * l * l + Ic) * qdd + m * g * l * std::sin(q);
    EXPECT_NEAR(rnea(model, data, Q, V, A)[0], expected, 1e-12);
    EXPECT_NEAR(crba(model, data, Q)(0, 0), m * l * l + Ic, 1e-12);
  }
}

TEST(ClosedForms, DoublePendulum) {
  const double m1 = 1.3, m2 = 0.8, l1 = 0.9, l2 = 0.6, g = 9.81;
  const Model model = sample_models::double_pendulum(m1, m2, l1, l2);
  Data data(model);
  std::mt19937 rng(3);
  for (int k = 0; k < 10; ++k) {
    const Eigen::VectorXd q = test::random_vector(2, rng, 3.0), v = test::random_vector(2, rng),
                          a = test::random_vector(2, rng);
    // Lagrange's equations for point masses; angles measured from the downward vertical, about +y.
    const double c2 = std::cos(q[1]), s2 = std::sin(q[1]);
    Eigen::Matrix2d M;
    M << m1 * l1 * l1 + m2 * (l1 * l1 + l2 * l2 + 2 * l1 * l2 * c2), m2 * (l2 * l2 + l1 * l2 * c2),
        m2 * (l2 * l2 + l1 * l2 * c2), m2 * l2 * l2;
    const Eigen::Vector2d C(-m2 * l1 * l2 * s2 * (2 * v[0] * v[1] + v[1] * v[1]), m2 * l1 * l2 * s2 * v[0] * v[0]);
    const Eigen::Vector2d G((m1 + m2) * g * l1 * std::sin(q[0]) + m2 * g * l2 * std::sin(q[0] + q[1]),
                            m2 * g * l2 * std::sin(q[0] + q[1]));
    EXPECT_LT((rnea(model, data, q, v, a) - (M * a + C + G)).norm(), 1e-12);
    EXPECT_LT((crba(model, data, q) - M).norm(), 1e-12);
  }
}

TEST(ClosedForms, FreeFallingBodyAcceleratesAtG) {
  std::mt19937 rng(9);
  for (const Eigen::Vector3d& com : {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.1, -0.2, 0.3)}) {
    const Model model = sample_models::free_body(3.0, com);
    Data data(model);
    const Eigen::VectorXd q = test::random_vector(6, rng), v = test::random_vector(6, rng);
    // Zero torque: qdd = -M^{-1} nle.
    const Eigen::VectorXd qdd = -crba(model, data, q).ldlt().solve(nonlinear_effects(model, data, q, v));
    EXPECT_LT(rnea(model, data, q, v, qdd).norm(), 1e-10);
    // Centre of mass acceleration = g: second time derivative of com(q(t)).
    auto com_at = [&](double t) {
      const Eigen::VectorXd qt = q + t * v + 0.5 * t * t * qdd;
      return Eigen::Vector3d(center_of_mass(model, data, qt));
    };
    const double h = 1e-4;
    const Eigen::Vector3d acc = (com_at(h) - 2 * com_at(0) + com_at(-h)) / (h * h);
    EXPECT_LT((acc - Eigen::Vector3d(0, 0, -9.81)).norm(), 1e-5);
    if (com.norm() == 0.0) {
      EXPECT_LT((qdd.head<3>() - Eigen::Vector3d(0, 0, -9.81)).norm(), 1e-12);
      // Gravity does no work on the angular coordinates when the com is at the body origin.
      EXPECT_LT(compute_generalized_gravity(model, data, q).tail<3>().norm(), 1e-12);
    }
  }
}
