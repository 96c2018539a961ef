// Jet derivatives of forward kinematics and RNEA against central finite differences.
#include "test_utils.hpp"

using namespace mcmotion;
using test::Jet8;
using VectorJ = Eigen::Matrix<Jet8, Eigen::Dynamic, 1>;

namespace {
// Jacobian of f: R^n -> R^m by chunks of 8 Jet directions; f takes and returns Jet vectors.
template <typename F>
Eigen::MatrixXd jet_jacobian(F f, const Eigen::VectorXd& x, int m) {
  const int n = static_cast<int>(x.size());
  Eigen::MatrixXd J(m, n);
  for (int c0 = 0; c0 < n; c0 += 8) {
    VectorJ xj = x.cast<Jet8>();
    for (int k = 0; k < 8 && c0 + k < n; ++k) xj[c0 + k].v[k] = 1.0;
    const VectorJ y = f(xj);
    for (int k = 0; k < 8 && c0 + k < n; ++k)
      for (int i = 0; i < m; ++i) J(i, c0 + k) = y[i].v[k];
  }
  return J;
}
template <typename F>
Eigen::MatrixXd fd_jacobian(F f, const Eigen::VectorXd& x, int m, double h = 1e-6) {
  Eigen::MatrixXd J(m, x.size());
  for (int k = 0; k < x.size(); ++k) {
    Eigen::VectorXd xp = x, xm = x;
    xp[k] += h;
    xm[k] -= h;
    J.col(k) = (f(xp) - f(xm)) / (2 * h);
  }
  return J;
}
}  // namespace

TEST(JetDerivatives, RneaWithRespectToQVA) {
  std::mt19937 rng(1);
  for (const Model& model : {test::human38(), sample_models::all_joints_tree(17, 5)}) {
    const int nv = model.nv();
    const auto mj = model.cast<Jet8>();
    DataTpl<Jet8> dj(mj);
    Data data(model);
    Eigen::VectorXd x(3 * nv);
    x << test::random_vector(nv, rng, 1.5), test::random_vector(nv, rng), test::random_vector(nv, rng);
    const Eigen::MatrixXd Jj = jet_jacobian(
        [&](const VectorJ& y) {
          return VectorJ(rnea(mj, dj, y.segment(0, nv), y.segment(nv, nv), y.segment(2 * nv, nv)));
        },
        x, nv);
    const Eigen::MatrixXd Jf = fd_jacobian(
        [&](const Eigen::VectorXd& y) {
          return Eigen::VectorXd(rnea(model, data, y.segment(0, nv), y.segment(nv, nv), y.segment(2 * nv, nv)));
        },
        x, nv);
    EXPECT_LT((Jj - Jf).cwiseAbs().maxCoeff(), 1e-6 * (1.0 + Jf.cwiseAbs().maxCoeff())) << model.name;
    // The a-block is the mass matrix.
    EXPECT_LT((Jj.rightCols(nv) - crba(model, data, x.head(nv))).cwiseAbs().maxCoeff(), 1e-10);
  }
}

TEST(JetDerivatives, FramePlacementAndComWithRespectToQ) {
  std::mt19937 rng(2);
  for (const Model& model : {test::human38(), sample_models::all_joints_tree(19, 5)}) {
    const int nv = model.nv();
    const auto mj = model.cast<Jet8>();
    DataTpl<Jet8> dj(mj);
    Data data(model);
    const int f = model.nframes() - 1;
    auto pose_j = [&](const VectorJ& q) {
      forward_kinematics(mj, dj, q);
      const auto& M = frame_placement(mj, dj, f);
      VectorJ out(15);
      out << M.translation, Eigen::Map<const Eigen::Matrix<Jet8, 9, 1>>(M.rotation.data()), center_of_mass(mj, dj, q);
      return out;
    };
    auto pose_d = [&](const Eigen::VectorXd& q) {
      forward_kinematics(model, data, q);
      const SE3& M = frame_placement(model, data, f);
      Eigen::VectorXd out(15);
      out << M.translation, Eigen::Map<const Eigen::Matrix<double, 9, 1>>(M.rotation.data()),
          center_of_mass(model, data, q);
      return out;
    };
    const Eigen::VectorXd q = test::random_vector(nv, rng, 1.5);
    const Eigen::MatrixXd Jj = jet_jacobian(pose_j, q, 15), Jf = fd_jacobian(pose_d, q, 15);
    EXPECT_LT((Jj - Jf).cwiseAbs().maxCoeff(), 1e-7) << model.name;
    // Consistency with the analytic Jacobians.
    Eigen::MatrixXd Jlwa(6, nv);
    compute_frame_jacobian(model, data, q, f, ReferenceFrame::LocalWorldAligned, Jlwa);
    EXPECT_LT((Jj.topRows(3) - Jlwa.topRows(3)).cwiseAbs().maxCoeff(), 1e-10);
    EXPECT_LT((Jj.bottomRows(3) - jacobian_center_of_mass(model, data, q)).cwiseAbs().maxCoeff(), 1e-10);
  }
}
