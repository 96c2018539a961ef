#pragma once
// Scalar-generic identities of the dynamics, instantiated for double (test_dynamics.cpp) and for a Jet
// (test_dynamics_jet.cpp), where they must hold for the derivative parts as well.
#include "test_utils.hpp"

namespace mcmotion::test {

template <typename S>
class DynamicsIdentities : public ::testing::Test {
 protected:
  using VectorX = Eigen::Matrix<S, Eigen::Dynamic, 1>;
  void SetUp() override {
    models_ = {human38().template cast<S>(), sample_models::all_joints_tree(21, 5).template cast<S>()};
  }
  std::vector<ModelTpl<S>> models_;
  std::mt19937 rng_{42};
  VectorX random(int n, double s = 1.0) { return seeded<S>(random_vector(n, rng_, s), rng_); }
};
TYPED_TEST_SUITE_P(DynamicsIdentities);

TYPED_TEST_P(DynamicsIdentities, RneaEqualsCrbaTimesAPlusNonlinearEffects) {
  using S = TypeParam;
  for (const auto& model : this->models_) {
    DataTpl<S> data(model);
    const auto q = this->random(model.nv(), 1.5), v = this->random(model.nv()), a = this->random(model.nv());
    const typename DataTpl<S>::VectorX tau = rnea(model, data, q, v, a);
    const typename DataTpl<S>::VectorX nle = nonlinear_effects(model, data, q, v);
    const typename DataTpl<S>::MatrixX M = crba(model, data, q);
    EXPECT_LT(max_diff(tau, M * a + nle), 1e-9) << model.name;
    EXPECT_LT(max_diff(M, M.transpose()), 1e-12);
    const typename DataTpl<S>::VectorX g = compute_generalized_gravity(model, data, q);
    EXPECT_LT(max_diff(g, rnea(model, data, q, data.zero_v, data.zero_v)), 1e-12);
  }
}

TYPED_TEST_P(DynamicsIdentities, CrbaColumnsAreRneaOfUnitAccelerations) {
  using S = TypeParam;
  for (const auto& model : this->models_) {
    DataTpl<S> data(model);
    const auto q = this->random(model.nv(), 1.5);
    const typename DataTpl<S>::MatrixX M = crba(model, data, q);
    const typename DataTpl<S>::VectorX g = compute_generalized_gravity(model, data, q);
    typename DataTpl<S>::VectorX e = data.zero_v;
    for (int k = 0; k < model.nv(); ++k) {
      e.setZero();
      e[k] = S(1);
      EXPECT_LT(max_diff(rnea(model, data, q, data.zero_v, e) - g, M.col(k)), 1e-10) << model.name << " column " << k;
    }
  }
}

TYPED_TEST_P(DynamicsIdentities, ExternalForcesEnterThroughBodyJacobians) {
  using S = TypeParam;
  for (const auto& model : this->models_) {
    DataTpl<S> data(model);
    const auto q = this->random(model.nv(), 1.5), v = this->random(model.nv()), a = this->random(model.nv());
    std::vector<ForceTpl<S>> fext(model.nbodies(), ForceTpl<S>::Zero());
    for (int b = 1; b < model.nbodies(); ++b) fext[b] = ForceTpl<S>(this->random(6, 10.0));
    const typename DataTpl<S>::VectorX tau_free = rnea(model, data, q, v, a);
    const typename DataTpl<S>::VectorX tau_ext = rnea(model, data, q, v, a, fext);
    compute_joint_jacobians(model, data, q);
    typename DataTpl<S>::VectorX expected = tau_free;
    Eigen::Matrix<S, 6, Eigen::Dynamic> J(6, model.nv());
    for (int b = 1; b < model.nbodies(); ++b) {
      frame_jacobian(model, data, model.frame_id(model.body_name(b)), ReferenceFrame::Local, J);
      expected -= J.transpose() * fext[b].toVector();
    }
    EXPECT_LT(max_diff(tau_ext, expected), 1e-9) << model.name;
  }
}

TYPED_TEST_P(DynamicsIdentities, PowerBalanceAlongATrajectory) {
  // d/dt (1/2 v^T M v) = v^T (tau - g) along q(t) = q0 + t v0 + t^2/2 a0, v(t) = v0 + t a0.
  using S = TypeParam;
  for (const auto& model : this->models_) {
    DataTpl<S> data(model);
    const auto q0 = this->random(model.nv(), 1.5), v0 = this->random(model.nv()), a0 = this->random(model.nv());
    auto kinetic = [&](double t) {
      const typename DataTpl<S>::VectorX q = q0 + S(t) * v0 + S(0.5 * t * t) * a0, v = v0 + S(t) * a0;
      return S(0.5) * v.dot(crba(model, data, q) * v);
    };
    const double h = 1e-4;  // fourth-order central difference
    const S dK = (S(8) * (kinetic(h) - kinetic(-h)) - (kinetic(2 * h) - kinetic(-2 * h))) / S(12 * h);
    const typename DataTpl<S>::VectorX tau = rnea(model, data, q0, v0, a0);
    const typename DataTpl<S>::VectorX g = compute_generalized_gravity(model, data, q0);
    const S power = v0.dot(tau - g);
    EXPECT_LT(scalar_diff(dK, power), 1e-7 * (1.0 + std::abs(scalar_value(power)))) << model.name;
  }
}

REGISTER_TYPED_TEST_SUITE_P(DynamicsIdentities, RneaEqualsCrbaTimesAPlusNonlinearEffects,
                            CrbaColumnsAreRneaOfUnitAccelerations, ExternalForcesEnterThroughBodyJacobians,
                            PowerBalanceAlongATrajectory);

}  // namespace mcmotion::test
