// Phases (motion_problem.hpp) on the three-phase planar transfer (tests/support/planar_phases.hpp: 7 dof,
// 12 control points of degree 5 and 3 Gauss nodes per span in each phase): one full evaluation (f, g, ∇f,
// J, H) of the motion against the same evaluations of its three phases alone (the blocks it places side by
// side) in the same run; and the KKT size, Jacobian and Hessian nonzeros as phases are added (counters).
#include <benchmark/benchmark.h>

#include "planar_phases.hpp"

using namespace mcmotion;

namespace {
struct Fixture {
  planar_phases::Problem pp;
  Eigen::VectorXd x0, x1, lambda;
  explicit Fixture(int phases = 3) : pp(planar_phases::problem(20.0, planar_phases::default_settings(), phases)) {
    planar_phases::Lift lift = planar_phases::lift_problem(20.0, planar_phases::default_settings());
    x0 = planar_phases::initial_guess(pp, lift).x;
    x1 = x0;
    x1[0] += 1e-9;  // alternate two points: the evaluation caches never hit
    lambda = Eigen::VectorXd::Constant(pp.problem->n_constraints(), 0.1);
  }
};

template <typename P>
void evaluate_all(P& p, const Eigen::VectorXd& x, const Eigen::VectorXd& lambda) {
  Eigen::VectorXd g, grad, J, H;
  benchmark::DoNotOptimize(p.cost(x));
  p.constraints(x, g);
  p.cost_gradient(x, grad);
  p.constraint_jacobian(x, J);
  p.lagrangian_hessian(x, 1.0, lambda, H);
  benchmark::DoNotOptimize(H.data());
}

void BM_ThreePhaseMotionEvaluation(benchmark::State& st) {
  Fixture f;
  nlp::MotionProblem& p = *f.pp.problem;
  bool odd = false;
  for (auto _ : st) {
    evaluate_all(p, odd ? f.x1 : f.x0, f.lambda);
    odd = !odd;
  }
}
BENCHMARK(BM_ThreePhaseMotionEvaluation)->Unit(benchmark::kMillisecond);

void BM_ThreePhasesAloneEvaluation(benchmark::State& st) {
  Fixture f;
  nlp::MotionProblem& p = *f.pp.problem;
  std::vector<Eigen::VectorXd> x0, x1, lambda;
  for (int k = 0; k < 3; ++k) {
    x0.push_back(p.phase_variables(f.x0, k));
    x1.push_back(p.phase_variables(f.x1, k));
    lambda.push_back(Eigen::VectorXd::Constant(p.phase(k).n_constraints(), 0.1));
  }
  bool odd = false;
  for (auto _ : st) {
    for (int k = 0; k < 3; ++k) evaluate_all(p.phase(k), odd ? x1[k] : x0[k], lambda[k]);
    odd = !odd;
  }
}
BENCHMARK(BM_ThreePhasesAloneEvaluation)->Unit(benchmark::kMillisecond);

/// Sizes as phases are added (1: seated; 2: + lifted; 3: + seated again), as counters.
void BM_KktSize(benchmark::State& st) {
  Fixture f(static_cast<int>(st.range(0)));
  nlp::MotionProblem& p = *f.pp.problem;
  for (auto _ : st) benchmark::DoNotOptimize(p.n_constraints());
  st.counters["variables"] = p.n_variables();
  st.counters["rows"] = p.n_constraints();
  st.counters["kkt"] = p.n_variables() + p.n_constraints();
  st.counters["jacobian_nnz"] = p.jacobian_nnz();
  st.counters["hessian_nnz"] = p.hessian_nnz();
  st.counters["junction_rows"] = static_cast<double>(p.junction_rows().size());
}
BENCHMARK(BM_KktSize)->Arg(1)->Arg(2)->Arg(3)->Iterations(1);
}  // namespace
