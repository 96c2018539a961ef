// Solves the small planar motion problem (see planar_transfer.hpp) and prints the result.
#include "planar_transfer.hpp"

#include <cstdio>
#include <mcmotion/nlp/ipopt_solver.hpp>
#include <mcmotion/nlp/report.hpp>

int main() {
  using namespace mcmotion;
  nlp::PaperProblemSettings settings;
  settings.degree = 5;
  settings.n_ctrl = 9;
  Eigen::Vector3d qa, qb;
  nlp::MotionProblem p = planar::problem(2.0, settings, &qa, &qb);
  nlp::SolverOptions opt;
  opt.callback = [](const nlp::IterationInfo& it) {
    if (it.iteration % 10 == 0)
      std::printf("iter %4d  cost %12.6f  infeasibility %9.2e  %6.2f s\n", it.iteration, it.cost, it.infeasibility,
                  it.seconds);
    return true;
  };
  const nlp::SolveResult r = nlp::solve(p, planar::initial_guess(p, qa, qb), opt);
  std::printf("status: %s after %d iterations, %.2f s\n", r.status.c_str(), r.iterations, r.seconds);
  std::printf("cost %.6f = torque %.6f + jerk %.6f + duration %.6f; T = %.3f s; max violation %.2e\n", r.cost,
              nlp::cost_term(r.cost_terms, "torque_squared"), nlp::cost_term(r.cost_terms, "jerk"),
              nlp::cost_term(r.cost_terms, "duration"), p.duration(r.x), r.max_violation);
  for (double s : {0.0, 0.25, 0.5, 0.75, 1.0}) {
    const auto v = p.evaluate_at(r.x, s);
    std::printf("s = %.2f  q = (%+.3f %+.3f %+.3f)  tau = (%+8.3f %+8.3f %+8.3f)  F = (%+8.3f %+8.3f %+8.3f)\n", s,
                v.q[0], v.q[1], v.q[2], v.tau[0], v.tau[1], v.tau[2], v.forces[0][0], v.forces[0][1], v.forces[0][2]);
  }
  std::printf("fine-grid check: %s\n", nlp::check_constraints(p, r.x).summary().c_str());
  return r.success ? 0 : 1;
}
