// Analytic RNEA derivatives against three independent computations: the body-frame RNEA and CRBA
// (values, M), Jet derivatives of the RNEA (exact to rounding) and central finite differences; Jet
// placements and Jacobians seeded from the twists against a Jet kinematics pass.
#include "test_utils.hpp"

using namespace mcmotion;
using test::Jet8;
using VectorJ = Eigen::Matrix<Jet8, Eigen::Dynamic, 1>;

namespace {
std::vector<Model> models() {
  return {test::human38(), sample_models::all_joints_tree(17, 5), sample_models::all_joints_tree(23, 8),
          sample_models::double_pendulum(1.3, 0.7, 0.9, 1.1)};
}

// Jacobian of τ(q, v, a) w.r.t. one of the three arguments (which = 0, 1, 2) by chunks of Jet directions.
Eigen::MatrixXd jet_rnea_jacobian(const Model& model, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                  const Eigen::VectorXd& a, int which) {
  const int nv = model.nv();
  const auto mj = model.cast<Jet8>();
  DataTpl<Jet8> dj(mj);
  Eigen::MatrixXd J(nv, nv);
  for (int c0 = 0; c0 < nv; c0 += 8) {
    VectorJ x[3] = {q.cast<Jet8>(), v.cast<Jet8>(), a.cast<Jet8>()};
    for (int d = 0; d < 8 && c0 + d < nv; ++d) x[which][c0 + d].v[d] = 1.0;
    const VectorJ tau = rnea(mj, dj, x[0], x[1], x[2]);
    for (int d = 0; d < 8 && c0 + d < nv; ++d)
      for (int i = 0; i < nv; ++i) J(i, c0 + d) = tau[i].v[d];
  }
  return J;
}

double max_abs(const Eigen::MatrixXd& m) { return m.cwiseAbs().maxCoeff(); }
}  // namespace

TEST(RneaDerivatives, ValuesMatchRneaAndCrba) {
  std::mt19937 rng(3);
  for (const Model& model : models()) {
    const int nv = model.nv();
    Data data(model), ref(model);
    RneaDerivatives rd(model);
    const Eigen::VectorXd q = test::random_vector(nv, rng, 1.2), v = test::random_vector(nv, rng, 2.0),
                          a = test::random_vector(nv, rng, 3.0);
    compute_rnea_derivatives(model, data, q, v, a, rd);
    const Eigen::VectorXd tau = rnea(model, ref, q, v, a);
    EXPECT_LT((rd.tau - tau).cwiseAbs().maxCoeff(), 1e-10 * (1.0 + tau.cwiseAbs().maxCoeff())) << model.name;
    EXPECT_LT(max_abs(rd.M - crba(model, ref, q)), 1e-11) << model.name;
    // The placements and joint Jacobian are those of rnea_and_jacobians, bit for bit.
    rnea_and_jacobians(model, ref, q, v, a);
    EXPECT_EQ(data.J, ref.J) << model.name;
    for (int i = 1; i < model.nbodies(); ++i) EXPECT_EQ(data.oMi[i].translation, ref.oMi[i].translation);
  }
}

TEST(RneaDerivatives, MatchJetDerivativesAndFiniteDifferences) {
  std::mt19937 rng(4);
  for (const Model& model : models()) {
    const int nv = model.nv();
    Data data(model), fd(model);
    RneaDerivatives rd(model);
    const Eigen::VectorXd q = test::random_vector(nv, rng, 1.2), v = test::random_vector(nv, rng, 2.0),
                          a = test::random_vector(nv, rng, 3.0);
    compute_rnea_derivatives(model, data, q, v, a, rd);
    const Eigen::MatrixXd Jq = jet_rnea_jacobian(model, q, v, a, 0), Jv = jet_rnea_jacobian(model, q, v, a, 1);
    const double sq = 1.0 + max_abs(Jq), sv = 1.0 + max_abs(Jv);
    EXPECT_LT(max_abs(rd.dtau_dq - Jq), 1e-11 * sq) << model.name;
    EXPECT_LT(max_abs(rd.dtau_dv - Jv), 1e-11 * sv) << model.name;
    // Central differences of the double RNEA (an independent check of the Jet reference as well).
    const double h = 1e-6;
    Eigen::MatrixXd Fq(nv, nv), Fv(nv, nv);
    for (int k = 0; k < nv; ++k) {
      Eigen::VectorXd qp = q, qm = q, vp = v, vm = v;
      qp[k] += h, qm[k] -= h, vp[k] += h, vm[k] -= h;
      const auto tau = [&](const Eigen::VectorXd& qq, const Eigen::VectorXd& vv) {
        return Eigen::VectorXd(rnea(model, fd, qq, vv, a));
      };
      Fq.col(k) = (tau(qp, v) - tau(qm, v)) / (2 * h);
      Fv.col(k) = (tau(q, vp) - tau(q, vm)) / (2 * h);
    }
    EXPECT_LT(max_abs(rd.dtau_dq - Fq), 1e-6 * sq) << model.name;
    EXPECT_LT(max_abs(rd.dtau_dv - Fv), 1e-6 * sv) << model.name;
  }
}

TEST(RneaDerivatives, ZeroVelocityIdentities) {
  // At v = 0 the Coriolis terms are quadratic in v: ∂τ/∂v = 0. And τ(q, 0, a) − τ(q, 0, 0) = M(q) a, so
  // the difference of the two ∂τ/∂q is ∂(M a)/∂q: checked against differences of CRBA.
  std::mt19937 rng(5);
  const Model model = sample_models::all_joints_tree(29, 5);
  const int nv = model.nv();
  Data data(model), ref(model);
  RneaDerivatives rd(model), rd0(model);
  const Eigen::VectorXd q = test::random_vector(nv, rng, 1.0), a = test::random_vector(nv, rng, 2.0),
                        z = Eigen::VectorXd::Zero(nv);
  compute_rnea_derivatives(model, data, q, z, a, rd);
  compute_rnea_derivatives(model, data, q, z, z, rd0);
  EXPECT_LT(max_abs(rd.dtau_dv), 1e-12);
  const double h = 1e-6;
  Eigen::MatrixXd dMa(nv, nv);
  for (int k = 0; k < nv; ++k) {
    Eigen::VectorXd qp = q, qm = q;
    qp[k] += h, qm[k] -= h;
    const Eigen::MatrixXd Mp = crba(model, ref, qp);  // a copy: crba returns data.M
    const Eigen::MatrixXd Mm = crba(model, ref, qm);
    dMa.col(k) = (Mp - Mm) * a / (2 * h);
  }
  EXPECT_LT(max_abs(rd.dtau_dq - rd0.dtau_dq - dMa), 1e-6 * (1.0 + max_abs(dMa)));
}

TEST(RneaDerivatives, RejectsMismatchedInput) {
  const Model model = test::human38(), other = sample_models::double_pendulum();
  Data data(model);
  RneaDerivatives rd(other);
  const Eigen::VectorXd z = Eigen::VectorXd::Zero(model.nv());
  EXPECT_THROW(compute_rnea_derivatives(model, data, z, z, z, rd), std::invalid_argument);
  RneaDerivatives ok(model);
  EXPECT_THROW(compute_rnea_derivatives(model, data, Eigen::VectorXd::Zero(3), z, z, ok), std::invalid_argument);
}

TEST(KinematicsDerivatives, SeededJacobiansMatchAJetKinematicsPass) {
  std::mt19937 rng(6);
  for (const Model& model : models()) {
    const int nv = model.nv();
    const auto mj = model.cast<Jet8>();
    Data data(model);
    DataTpl<Jet8> seeded(mj), ref(mj);
    const Eigen::VectorXd q = test::random_vector(nv, rng, 1.2);
    compute_joint_jacobians(model, data, q);
    for (int c0 = 0; c0 < nv; c0 += 7) {  // 7 coordinates per chunk and one unused direction
      std::array<int, 8> coordinate;
      VectorJ qj = q.cast<Jet8>();
      for (int d = 0; d < 8; ++d) {
        coordinate[d] = d < 7 && c0 + d < nv ? c0 + d : -1;
        if (coordinate[d] >= 0) qj[coordinate[d]].v[d] = 1.0;
      }
      seed_joint_jacobians<8>(model, data, coordinate, seeded);
      compute_joint_jacobians(mj, ref, qj);
      double err = 0.0;
      for (int r = 0; r < 6; ++r)
        for (int k = 0; k < nv; ++k)
          err = std::max(err, std::abs(seeded.J(r, k).a - ref.J(r, k).a) +
                                  (seeded.J(r, k).v - ref.J(r, k).v).cwiseAbs().maxCoeff());
      for (int b = 1; b < model.nbodies(); ++b)
        for (int c = 0; c < 3; ++c) {
          err = std::max(err, (seeded.oMi[b].translation[c].v - ref.oMi[b].translation[c].v).cwiseAbs().maxCoeff());
          for (int r = 0; r < 3; ++r)
            err = std::max(err, (seeded.oMi[b].rotation(r, c).v - ref.oMi[b].rotation(r, c).v).cwiseAbs().maxCoeff());
        }
      EXPECT_LT(err, 1e-12) << model.name << " chunk " << c0;
    }
  }
  const Model model = test::human38();
  Data data(model);
  DataTpl<Jet8> dj(model.cast<Jet8>());
  std::array<int, 8> bad;
  bad.fill(-1);
  bad[3] = model.nv();
  EXPECT_THROW(seed_joint_jacobians<8>(model, data, bad, dj), std::invalid_argument);
}
