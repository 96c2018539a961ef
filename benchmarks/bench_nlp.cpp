// One full evaluation of the SPT-sized motion problem (35 dof, 4 contacts / 10 point forces, N_e = 2,
// degree 5, 10 control points, 3 Gauss nodes per span: 17 samples): values only (f, g) and with
// derivatives (∇f, sparse Jacobian), beside one double RNEA of the same model in the same run; and the
// same with the friction and torque-limit terms over whole knot spans (interval mode, docs/interval.md: 5 pieces
// replace the 15 interior samples of those terms), with Taylor or Chebyshev-interpolated pieces; and the
// whole-motion certificate of a solution (certify_constraints) beside the fine-grid report (10x samples).
#include <benchmark/benchmark.h>

#include <mcmotion/nlp/certify.hpp>
#include <mcmotion/nlp/report.hpp>

#include "seated_humanoid.hpp"

using namespace mcmotion;

namespace {
struct Fixture {
  human::HumanModel h = seated::model();
  nlp::MotionProblem p;
  Eigen::VectorXd x0, x1;
  /// mode 0: grid; 1: interval, Taylor pieces; 2: interval, Chebyshev pieces
  explicit Fixture(int threads, int mode = 0) : p(seated::problem(h, settings(threads, mode))) {
    x0 = seated::perturbed_sitting(h, p);
    x1 = x0;
    x1[0] += 1e-9;  // alternate two points so that the evaluation cache never hits
  }
  static nlp::PaperProblemSettings settings(int threads, int mode) {
    nlp::PaperProblemSettings s;
    s.evaluation = mode ? nlp::Evaluation::Interval : nlp::Evaluation::Grid;
    s.interval_polynomial = mode == 2 ? nlp::IntervalPolynomial::Chebyshev : nlp::IntervalPolynomial::Taylor;
    s.degree = 5;
    s.n_ctrl = 10;
    s.nodes_per_span = 3;
    s.threads = threads;
    return s;
  }
};

void BM_RneaBaseline(benchmark::State& st) {
  Fixture f(1);
  Data d(f.h.model);
  const Eigen::VectorXd q = f.h.sitting, v = Eigen::VectorXd::Ones(q.size()) * 0.1;
  for (auto _ : st) benchmark::DoNotOptimize(rnea(f.h.model, d, q, v, v).data());
}
void BM_EvaluateValues(benchmark::State& st) {
  Fixture f(static_cast<int>(st.range(0)));
  Eigen::VectorXd g;
  bool flip = false;
  for (auto _ : st) {
    const Eigen::VectorXd& x = (flip = !flip) ? f.x0 : f.x1;
    benchmark::DoNotOptimize(f.p.cost(x));
    f.p.constraints(x, g);
    benchmark::DoNotOptimize(g.data());
  }
  st.counters["samples"] = f.p.n_samples();
}
void BM_EvaluateWithDerivatives(benchmark::State& st) {
  Fixture f(static_cast<int>(st.range(0)), static_cast<int>(st.range(1)));
  Eigen::VectorXd grad, jac;
  bool flip = false;
  for (auto _ : st) {
    const Eigen::VectorXd& x = (flip = !flip) ? f.x0 : f.x1;
    f.p.cost_gradient(x, grad);
    f.p.constraint_jacobian(x, jac);
    benchmark::DoNotOptimize(jac.data());
  }
  st.counters["nnz"] = f.p.jacobian_nnz();
  st.counters["pieces"] = f.p.has_interval_terms() ? static_cast<double>(f.p.pieces().size()) : 0.0;
}
/// The exact Hessian of the Lagrangian (nlp/sample_hessian.hpp) with unit multipliers: its own first-order
/// pass included, so compare it with BM_EvaluateWithDerivatives (values + first derivatives) of the same run.
void BM_LagrangianHessian(benchmark::State& st) {
  Fixture f(static_cast<int>(st.range(0)));
  const Eigen::VectorXd lambda = Eigen::VectorXd::Ones(f.p.n_constraints());
  Eigen::VectorXd h;
  for (auto _ : st) {
    f.p.lagrangian_hessian(f.x0, 1.0, lambda, h);
    benchmark::DoNotOptimize(h.data());
  }
  st.counters["nnz"] = f.p.hessian_nnz();
}
void BM_FineGridReport(benchmark::State& st) {
  Fixture f(1);
  for (auto _ : st) benchmark::DoNotOptimize(nlp::check_constraints(f.p, f.x0).max_violation);
}
void BM_WholeMotionCertificate(benchmark::State& st) {
  Fixture f(1);
  nlp::CertifyOptions o;
  o.pieces_per_span = static_cast<int>(st.range(0));
  for (auto _ : st) benchmark::DoNotOptimize(nlp::certify_constraints(f.p, f.x0, o).max_excess);
  st.counters["pieces"] = static_cast<double>(o.pieces_per_span * f.p.knots().spans().size());
}
}  // namespace

BENCHMARK(BM_RneaBaseline);
BENCHMARK(BM_FineGridReport)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WholeMotionCertificate)->Arg(2)->Arg(4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EvaluateValues)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_EvaluateWithDerivatives)
    ->Args({1, 0})
    ->Args({2, 0})
    ->Args({1, 1})
    ->Args({1, 2})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LagrangianHessian)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);
