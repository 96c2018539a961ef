// The force-distribution step (effects eta, Omega, LDLT solve, Gamma) on human38 with 2 feet x 4 points
// + 2 hands and both knees at a constant torque (N_e = 2), beside RNEA of the same model and run.
#include <benchmark/benchmark.h>

#include <mcmotion/mcmotion.hpp>
#include <random>

using namespace mcmotion;

namespace {
template <typename S>
struct ContactFixture {
  using VectorX = Eigen::Matrix<S, Eigen::Dynamic, 1>;
  Model model_d = urdf::load(std::string(MCMOTION_MODEL_DIR) + "/human38.urdf");
  ModelTpl<S> model = model_d.cast<S>();
  DataTpl<S> data{model};
  ForceDistributionTpl<S> fd;
  ForceDistributionDataTpl<S> out{fd};
  VectorX q, v, a, D, beta = VectorX::Ones(4), targets = VectorX::Constant(2, S(20.0));

  static std::vector<ContactTpl<S>> contacts(const Model& m) {
    std::vector<ContactPoint> sole;
    for (double x : {-0.05, 0.17})
      for (double y : {-0.04, 0.04}) sole.push_back(ContactPoint{Eigen::Vector3d(x, y, -0.08), 0.8, 1.0});
    const std::vector<ContactPoint> palm = {ContactPoint{Eigen::Vector3d(0, 0, -0.08), 0.6, 1.0}};
    std::vector<ContactTpl<S>> c;
    for (const auto& k : {make_contact(m, "lf", "l_foot", sole), make_contact(m, "rf", "r_foot", sole),
                          make_contact(m, "lh", "l_hand", palm), make_contact(m, "rh", "r_hand", palm)})
      c.push_back(k.template cast<S>());
    return c;
  }
  ContactFixture() : fd(model, contacts(model_d), {"l_knee", "r_knee"}) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    q = v = a = VectorX::Zero(model.nv());
    for (int k = 0; k < model.nv(); ++k) q[k] = S(0.5 * u(rng)), v[k] = S(u(rng)), a[k] = S(u(rng));
    seed(q);
    D = rnea(model, data, q, v, a);
    compute_joint_jacobians(model, data, q);
  }
  static void seed(Eigen::VectorXd&) {}
  template <int N>
  static void seed(Eigen::Matrix<ceres::Jet<double, N>, Eigen::Dynamic, 1>& x) {
    for (int k = 0; k < x.size(); ++k) x[k].v[k % N] = 1.0;
  }
};

template <typename S>
void BM_RneaBaseline(benchmark::State& st) {
  ContactFixture<S> f;
  for (auto _ : st) benchmark::DoNotOptimize(rnea(f.model, f.data, f.q, f.v, f.a).data());
}
template <typename S>
void BM_DistributionStep(benchmark::State& st) {
  ContactFixture<S> f;
  for (auto _ : st) {
    f.fd.solve(f.model, f.data, f.D, f.beta, f.targets, f.out);
    benchmark::DoNotOptimize(f.out.tau.data());
  }
}
template <typename S>
void BM_RneaJacobiansAndDistribution(benchmark::State& st) {
  ContactFixture<S> f;
  for (auto _ : st) {
    f.fd.compute(f.model, f.data, f.q, f.v, f.a, f.beta, f.targets, f.out);
    benchmark::DoNotOptimize(f.out.tau.data());
  }
}
using J8 = ceres::Jet<double, 8>;
}  // namespace

BENCHMARK_TEMPLATE(BM_RneaBaseline, double);
BENCHMARK_TEMPLATE(BM_DistributionStep, double);
BENCHMARK_TEMPLATE(BM_RneaJacobiansAndDistribution, double);
BENCHMARK_TEMPLATE(BM_RneaBaseline, J8);
BENCHMARK_TEMPLATE(BM_DistributionStep, J8);
BENCHMARK_TEMPLATE(BM_RneaJacobiansAndDistribution, J8);
