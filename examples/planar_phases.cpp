// Solves the three-phase planar transfer (planar_phases.hpp: seated on A, lifted, seated on B; the knee
// held at 20 N·m) and prints each phase, the junctions and the continuity of q, q̇, q̈, the torques and the
// contact forces across each contact switch.
#include "planar_phases.hpp"

#include <cstdio>
#include <mcmotion/nlp/ipopt_solver.hpp>
#include <mcmotion/nlp/report.hpp>

int main(int argc, char** argv) {
  using namespace mcmotion;
  const double knee = argc > 1 ? std::atof(argv[1]) : 20.0;
  const int phases = argc > 2 ? std::atoi(argv[2]) : 3;
  planar_phases::Problem pp = planar_phases::problem(knee, planar_phases::default_settings(), phases);
  nlp::MotionProblem& p = *pp.problem;
  nlp::SolverOptions opt;
  opt.hessian = nlp::HessianMode::Exact;
  opt.max_iterations = 1000;
  opt.callback = [](const nlp::IterationInfo& it) {
    if (it.iteration % 20 == 0)
      std::printf("iter %4d  cost %12.6f  infeasibility %9.2e  %6.2f s\n", it.iteration, it.cost, it.infeasibility,
                  it.seconds);
    return true;
  };
  // 1. The lift alone (one phase, from rest to rest); 2. the transfer, its middle phase warm-started from it.
  planar_phases::Lift lift = planar_phases::lift_problem(knee, planar_phases::default_settings());
  const nlp::SolveResult lr = nlp::solve(*lift.problem, lift.x0, opt);
  std::printf("lift alone: %s after %d iterations, %.2f s, cost %.6f\n", lr.status.c_str(), lr.iterations, lr.seconds,
              lr.cost);
  const nlp::SolveResult start = planar_phases::initial_guess(pp, lift, &lr);
  const nlp::SolveResult r = nlp::solve(p, start.x, opt, &start);
  std::printf("status: %s after %d iterations, %.2f s (Hessian: %s)\n", r.status.c_str(), r.iterations, r.seconds,
              r.hessian.c_str());
  std::printf("variables %d, rows %d, Jacobian nonzeros %d, Hessian nonzeros %d\n", p.n_variables(),
              p.n_constraints(), p.jacobian_nnz(), p.hessian_nnz());
  std::printf("cost %.6f, max violation %.2e\n", r.cost, r.max_violation);
  for (const auto& [name, value] : r.cost_terms) std::printf("  %-32s %12.6f\n", name.c_str(), value);
  const nlp::TimeMap tm = p.time_map(r.x);
  for (int k = 0; k < p.n_phases(); ++k)
  {
    std::printf("phase %d: t in [%.3f, %.3f] s, T = %.3f s, contacts:", k, tm.start(k),
                tm.start(k) + tm.phase_duration(k), tm.phase_duration(k));
    for (const auto& c : p.phase(k).contacts()) std::printf(" %s", c.name.c_str());
    std::printf("\n");
  }
  // Across each junction: the state and the forces at the end of phase k and the start of phase k+1.
  for (int k = 0; k + 1 < p.n_phases(); ++k) {
    const auto a = p.phase(k).evaluate_at(p.phase_variables(r.x, k), 1.0);
    const auto b = p.phase(k + 1).evaluate_at(p.phase_variables(r.x, k + 1), 0.0);
    std::printf("junction %d at t = %.3f s: |dq| %.2e  |dqdot| %.2e  |dqddot| %.2e  |dtau| %.2e\n", k, tm.start(k + 1),
                (a.q - b.q).norm(), (a.v - b.v).norm(), (a.a - b.a).norm(), (a.tau - b.tau).norm());
    const auto& ca = p.phase(k).contacts();
    const auto& cb = p.phase(k + 1).contacts();
    for (std::size_t i = 0; i < ca.size(); ++i) {
      Eigen::Vector3d fb = Eigen::Vector3d::Zero();
      for (std::size_t j = 0; j < cb.size(); ++j)
        if (cb[j].name == ca[i].name) fb = b.world_forces[j];
      std::printf("  %-7s force before (%+9.4f %+9.4f) N, after (%+9.4f %+9.4f) N\n", ca[i].name.c_str(),
                  a.world_forces[i].x(), a.world_forces[i].z(), fb.x(), fb.z());
    }
    for (std::size_t j = 0; j < cb.size(); ++j) {
      bool before = false;
      for (const auto& c : ca) before = before || c.name == cb[j].name;
      if (!before)
        std::printf("  %-7s (new) force after (%+9.4f %+9.4f) N\n", cb[j].name.c_str(), b.world_forces[j].x(),
                    b.world_forces[j].z());
    }
  }
  std::printf("fine-grid check: %s\n", nlp::check_constraints(p, r.x).summary().c_str());
  return r.success ? 0 : 1;
}
