// Ipopt's KKT system (issue 37, lever 2): the condensed solver's factorization and back-solve on an
// instance of the SPT lift's size and density (n = 320, 186 equality rows, 2 026 inequality rows, the
// Jacobian about half dense, as in docs/spt.md's profile), and whole Ipopt solves of the planar lift
// (tests/support/planar_phases.hpp) with MUMPS and with the condensed solver, in the same run.
#include <benchmark/benchmark.h>

#include <mcmotion/nlp/condensed_kkt.hpp>
#include <mcmotion/nlp/ipopt_solver.hpp>
#include <random>

#include "planar_phases.hpp"

namespace {

using mcmotion::nlp::TripletPattern;

struct Instance {
  TripletPattern w, jc, jd;
  std::vector<double> wv, jcv, jdv;
  Eigen::VectorXd dx, sigma, c, g;
};

void fill(TripletPattern& p, std::vector<double>& v, int rows, int cols, double density, bool lower, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), pick(0.0, 1.0);
  p.rows = rows, p.cols = cols;
  for (int j = 0; j < cols; ++j)
    for (int i = lower ? j : 0; i < rows; ++i)
      if (i == j || pick(rng) < density) p.row.push_back(i), p.col.push_back(j), v.push_back(u(rng));
}

Instance spt_sized() {
  std::mt19937 rng(37);
  Instance in;
  const int n = 320, mc = 186, md = 2026;
  fill(in.w, in.wv, n, n, 0.43, true, rng);
  fill(in.jc, in.jcv, mc, n, 0.47, false, rng);
  fill(in.jd, in.jdv, md, n, 0.47, false, rng);
  in.dx = Eigen::VectorXd::Constant(n, 1.0);
  in.sigma = Eigen::VectorXd::Constant(md, 2.0);
  in.c = Eigen::VectorXd::Zero(mc);
  in.g = Eigen::VectorXd::Constant(md, -1e-8);
  return in;
}

void BM_CondensedFactorSptSized(benchmark::State& state) {
  const Instance in = spt_sized();
  mcmotion::nlp::CondensedKkt kkt;
  kkt.set_structure(in.w, in.jc, in.jd);
  for (auto _ : state) {
    auto st = kkt.factor(in.wv.data(), 1.0, in.dx, in.sigma, in.c, in.g, in.jcv.data(), in.jdv.data());
    benchmark::DoNotOptimize(st);
  }
  state.counters["negative_eigenvalues"] = kkt.negative_eigenvalues();
}
BENCHMARK(BM_CondensedFactorSptSized)->Unit(benchmark::kMillisecond);

void BM_CondensedBackSolveSptSized(benchmark::State& state) {
  const Instance in = spt_sized();
  mcmotion::nlp::CondensedKkt kkt;
  kkt.set_structure(in.w, in.jc, in.jd);
  kkt.factor(in.wv.data(), 1.0, in.dx, in.sigma, in.c, in.g, in.jcv.data(), in.jdv.data());
  const Eigen::VectorXd rx = Eigen::VectorXd::Ones(320), rs = Eigen::VectorXd::Ones(2026),
                        rc = Eigen::VectorXd::Ones(186), rd = Eigen::VectorXd::Ones(2026);
  Eigen::VectorXd x, s, yc, yd;
  for (auto _ : state) {
    kkt.solve(rx, rs, rc, rd, x, s, yc, yd);
    benchmark::DoNotOptimize(x.data());
  }
}
BENCHMARK(BM_CondensedBackSolveSptSized)->Unit(benchmark::kMillisecond);

/// The planar lift from its guess to convergence (48 iterations, exact Hessian), one thread.
void BM_PlanarLiftSolve(benchmark::State& state) {
  const auto kkt = state.range(0) == 0 ? mcmotion::nlp::KktSolver::Mumps : mcmotion::nlp::KktSolver::Condensed;
  planar_phases::Lift lift = planar_phases::lift_problem(20.0, planar_phases::default_settings());
  mcmotion::nlp::SolverOptions o;
  o.hessian = mcmotion::nlp::HessianMode::Exact;
  o.kkt_solver = kkt;
  mcmotion::nlp::SolveResult r;
  for (auto _ : state) r = mcmotion::nlp::solve(*lift.problem, lift.x0, o);
  state.SetLabel(kkt == mcmotion::nlp::KktSolver::Mumps ? "mumps" : "condensed");
  state.counters["iterations"] = r.iterations;
  state.counters["kkt_s"] = r.profile.kkt_seconds();
  state.counters["evaluations_s"] = r.profile.evaluation_seconds();
}
BENCHMARK(BM_PlanarLiftSolve)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
