// Timing of the dynamics core on the 38-dof humanoid, in double and in Jets.
//   chains: human38.urdf as shipped (spherical joints = 3 revolute joints through 1e-6 kg links)
//   native: the same file with those chains fused into native 3-dof spherical joints
// Report ratios to the double RNEA measured in the same run (benchmarks/README.md).
#include <benchmark/benchmark.h>

#include <mcmotion/mcmotion.hpp>
#include <random>

using namespace mcmotion;

namespace {
enum Variant { kChains = 0, kNative = 1 };

const Model& model_double(int variant) {
  static const Model chains = urdf::load(std::string(MCMOTION_MODEL_DIR) + "/human38.urdf");
  static const Model native = [] {
    urdf::LoadOptions opt;
    opt.fuse_mass_threshold = 1e-5;
    return urdf::load(std::string(MCMOTION_MODEL_DIR) + "/human38.urdf", opt);
  }();
  return variant == kChains ? chains : native;
}

template <typename S, int V>
struct Fixture {
  using VectorX = Eigen::Matrix<S, Eigen::Dynamic, 1>;
  ModelTpl<S> model;
  DataTpl<S> data;
  VectorX q, v, a;
  int frame;
  Fixture() : model(model_double(V).template cast<S>()), data(model) {
    std::mt19937 rng(42);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    q.resize(model.nv());
    v.resize(model.nv());
    a.resize(model.nv());
    for (int k = 0; k < model.nv(); ++k) {
      q[k] = S(u(rng));
      v[k] = S(u(rng));
      a[k] = S(u(rng));
    }
    seed(q, 0);  // derivative directions for Jets: dq
    frame = model.frame_id("r_hand");
  }
  template <typename T>
  static void seed(T&, int) {}
  template <int N>
  static void seed(Eigen::Matrix<ceres::Jet<double, N>, Eigen::Dynamic, 1>& x, int) {
    for (int k = 0; k < x.size(); ++k) x[k].v[k % N] = 1.0;
  }
};

template <typename S, int V>
void BM_ForwardKinematicsPosition(benchmark::State& st) {
  Fixture<S, V> f;
  for (auto _ : st) {
    forward_kinematics(f.model, f.data, f.q);
    benchmark::DoNotOptimize(f.data.oMi.back());
  }
}
template <typename S, int V>
void BM_ForwardKinematicsAcceleration(benchmark::State& st) {
  Fixture<S, V> f;
  for (auto _ : st) {
    forward_kinematics(f.model, f.data, f.q, f.v, f.a);
    benchmark::DoNotOptimize(f.data.a.back());
  }
}
template <typename S, int V>
void BM_Rnea(benchmark::State& st) {
  Fixture<S, V> f;
  for (auto _ : st) benchmark::DoNotOptimize(rnea(f.model, f.data, f.q, f.v, f.a).data());
}
template <typename S, int V>
void BM_Crba(benchmark::State& st) {
  Fixture<S, V> f;
  for (auto _ : st) benchmark::DoNotOptimize(crba(f.model, f.data, f.q).data());
}
template <typename S, int V>
void BM_FrameJacobian(benchmark::State& st) {
  Fixture<S, V> f;
  Eigen::Matrix<S, 6, Eigen::Dynamic> J(6, f.model.nv());
  for (auto _ : st) {
    compute_frame_jacobian(f.model, f.data, f.q, f.frame, ReferenceFrame::LocalWorldAligned, J);
    benchmark::DoNotOptimize(J.data());
  }
}
template <typename S, int V>
void BM_CenterOfMass(benchmark::State& st) {
  Fixture<S, V> f;
  for (auto _ : st) benchmark::DoNotOptimize(center_of_mass(f.model, f.data, f.q).data());
}
template <typename S, int V>
void BM_JacobianCenterOfMass(benchmark::State& st) {
  Fixture<S, V> f;
  for (auto _ : st) benchmark::DoNotOptimize(jacobian_center_of_mass(f.model, f.data, f.q).data());
}

using J8 = ceres::Jet<double, 8>;
using J16 = ceres::Jet<double, 16>;
}  // namespace

#define MCMOTION_BENCH_ALL(fn)             \
  BENCHMARK_TEMPLATE(fn, double, kChains); \
  BENCHMARK_TEMPLATE(fn, double, kNative); \
  BENCHMARK_TEMPLATE(fn, J8, kChains);     \
  BENCHMARK_TEMPLATE(fn, J8, kNative);     \
  BENCHMARK_TEMPLATE(fn, J16, kChains);    \
  BENCHMARK_TEMPLATE(fn, J16, kNative)

MCMOTION_BENCH_ALL(BM_Rnea);
MCMOTION_BENCH_ALL(BM_ForwardKinematicsPosition);
MCMOTION_BENCH_ALL(BM_ForwardKinematicsAcceleration);
MCMOTION_BENCH_ALL(BM_Crba);
MCMOTION_BENCH_ALL(BM_FrameJacobian);
MCMOTION_BENCH_ALL(BM_CenterOfMass);
MCMOTION_BENCH_ALL(BM_JacobianCenterOfMass);

namespace {
// ∂τ/∂(q, q̇, q̈): analytic (one world-frame pass plus the O(nv · depth) products) ...
template <int V>
void BM_RneaDerivativesAnalytic(benchmark::State& st) {
  Fixture<double, V> f;
  RneaDerivatives rd(f.model);
  for (auto _ : st) {
    compute_rnea_derivatives(f.model, f.data, f.q, f.v, f.a, rd);
    benchmark::DoNotOptimize(rd.dtau_dq.data());
  }
}
// ... against the chunked Jet<8> Jacobian of the RNEA (3 nv directions, ceil(3 nv / 8) passes).
template <int V>
void BM_RneaDerivativesJet8(benchmark::State& st) {
  Fixture<double, V> f;
  const ModelTpl<J8> mj = f.model.template cast<J8>();
  DataTpl<J8> dj(mj);
  const int nv = f.model.nv();
  Eigen::MatrixXd J(nv, 3 * nv);
  for (auto _ : st) {
    for (int z0 = 0; z0 < 3 * nv; z0 += 8) {
      Eigen::Matrix<J8, Eigen::Dynamic, 1> x[3] = {f.q.template cast<J8>(), f.v.template cast<J8>(),
                                                   f.a.template cast<J8>()};
      for (int d = 0; d < 8 && z0 + d < 3 * nv; ++d) x[(z0 + d) / nv][(z0 + d) % nv].v[d] = 1.0;
      const auto& tau = rnea(mj, dj, x[0], x[1], x[2]);
      for (int d = 0; d < 8 && z0 + d < 3 * nv; ++d)
        for (int i = 0; i < nv; ++i) J(i, z0 + d) = tau[i].v[d];
    }
    benchmark::DoNotOptimize(J.data());
  }
}
}  // namespace
BENCHMARK_TEMPLATE(BM_RneaDerivativesAnalytic, kChains);
BENCHMARK_TEMPLATE(BM_RneaDerivativesAnalytic, kNative);
BENCHMARK_TEMPLATE(BM_RneaDerivativesJet8, kChains);
BENCHMARK_TEMPLATE(BM_RneaDerivativesJet8, kNative);
