// Spline evaluation: q, qdot, qddot, qdddot of 38 coordinates at one time (degree 5, 12 control points),
// against a double RNEA on human38 measured in the same run as the baseline.
#include <benchmark/benchmark.h>

#include <mcmotion/mcmotion.hpp>
#include <random>

using namespace mcmotion;

namespace {
template <typename S>
SplineTrajectoryTpl<S> make_spline() {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const KnotVector t = KnotVector::clamped_uniform(5, 12);
  Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic> P(38, 12);
  for (int j = 0; j < 38; ++j)
    for (int i = 0; i < 12; ++i) P(j, i) = S(u(rng));
  return SplineTrajectoryTpl<S>(t, P, S(1.5));
}

template <typename S>
void BM_SplineEvaluate(benchmark::State& st) {
  auto sp = make_spline<S>();
  Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic> out(38, 4);
  double t = 0.0;
  for (auto _ : st) {
    sp.evaluate(S(t), 3, out);
    benchmark::DoNotOptimize(out.data());
    t += 0.0137;
    if (t > 1.5) t = 0.0;
  }
}

void BM_RneaBaseline(benchmark::State& st) {
  const Model model = urdf::load(std::string(MCMOTION_MODEL_DIR) + "/human38.urdf");
  Data data(model);
  const Eigen::VectorXd q = Eigen::VectorXd::Random(model.nv()) * 0.5, v = Eigen::VectorXd::Random(model.nv());
  for (auto _ : st) benchmark::DoNotOptimize(rnea(model, data, q, v, v).data());
}
}  // namespace

BENCHMARK(BM_RneaBaseline);
BENCHMARK_TEMPLATE(BM_SplineEvaluate, double);
BENCHMARK_TEMPLATE(BM_SplineEvaluate, ceres::Jet<double, 8>);
BENCHMARK_TEMPLATE(BM_SplineEvaluate, ceres::Jet<double, 16>);
