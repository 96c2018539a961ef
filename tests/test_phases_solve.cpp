// The three-phase planar transfer solved by Ipopt (tests/support/planar_phases.hpp): converged by Ipopt's own
// test; q, q̇, q̈, the joint torques and the contact forces continuous across each contact switch at the
// optimum; warm starts from a one-phase solution and from an earlier solution; Ipopt's derivative checker
// at first and second order; interval evaluation in one phase.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <mcmotion/nlp/certify.hpp>
#include <mcmotion/nlp/ipopt_solver.hpp>
#include <mcmotion/nlp/report.hpp>
#include <sstream>

#include "support/planar_phases.hpp"
#include "ipopt_checker.hpp"
#include "planar_phases_start.hpp"

using namespace mcmotion;

namespace {

nlp::SolverOptions exact() {
  nlp::SolverOptions o;
  o.hessian = nlp::HessianMode::Exact;
  o.max_iterations = 400;
  return o;
}

/// The transfer solved once for the tests below (lift alone first, its solution placed in phase 1).
struct Solved {
  planar_phases::Problem pp = planar_phases::problem(20.0, planar_phases::default_settings());
  planar_phases::Lift lift = planar_phases::lift_problem(20.0, planar_phases::default_settings());
  nlp::SolveResult lift_result, start, result;
  Solved() {
    lift_result = nlp::solve(*lift.problem, lift.x0, exact());
    start = planar_phases::initial_guess(pp, lift, &lift_result);
    result = nlp::solve(*pp.problem, start.x, exact(), &start);
  }
};
Solved& solved() {
  static Solved s;
  return s;
}


}  // namespace

TEST(PhasesSolve, LiftAloneAndTransferConvergeByIpoptsOwnTest) {
  Solved& s = solved();
  EXPECT_EQ(s.lift_result.status, "converged");
  EXPECT_EQ(s.result.status, "converged") << s.result.iterations << " iterations";
  EXPECT_EQ(s.result.hessian, "exact");
  EXPECT_LT(s.result.max_violation, 1e-6);
  std::printf("lift alone: %d iterations; transfer: %d iterations, %.2f s, cost %.6f\n", s.lift_result.iterations,
              s.result.iterations, s.result.seconds, s.result.cost);
}

TEST(PhasesSolve, StateTorquesAndForcesAreContinuousAcrossEachSwitch) {
  Solved& s = solved();
  nlp::MotionProblem& p = *s.pp.problem;
  const Eigen::VectorXd& x = s.result.x;
  const double tolerance = p.junctions()[0].release_tolerance;  // N, the released contact's force bound
  for (int k = 0; k + 1 < p.n_phases(); ++k) {
    const auto a = p.phase(k).evaluate_at(p.phase_variables(x, k), 1.0);
    const auto b = p.phase(k + 1).evaluate_at(p.phase_variables(x, k + 1), 0.0);
    ASSERT_TRUE(a.ok && b.ok);
    EXPECT_LT((a.q - b.q).cwiseAbs().maxCoeff(), 1e-9) << "junction " << k;
    EXPECT_LT((a.v - b.v).cwiseAbs().maxCoeff(), 1e-7) << "junction " << k;
    EXPECT_LT((a.a - b.a).cwiseAbs().maxCoeff(), 1e-6) << "junction " << k;
    // Forces: a contact on both sides keeps its force within the released one's bound (the least-squares
    // distribution of the remaining contacts differs by at most that load); a contact that ends or starts
    // carries at most the bound.
    const auto& ca = p.phase(k).contacts();
    const auto& cb = p.phase(k + 1).contacts();
    double jump = 0;
    for (std::size_t i = 0; i < ca.size(); ++i) {
      Eigen::Vector3d after = Eigen::Vector3d::Zero();
      for (std::size_t j = 0; j < cb.size(); ++j)
        if (cb[j].name == ca[i].name) after = b.world_forces[j];
      jump = std::max(jump, (a.world_forces[i] - after).cwiseAbs().maxCoeff());
    }
    for (std::size_t j = 0; j < cb.size(); ++j) {
      bool before = false;
      for (const auto& c : ca) before = before || c.name == cb[j].name;
      if (!before) jump = std::max(jump, b.world_forces[j].cwiseAbs().maxCoeff());
    }
    EXPECT_LE(jump, 2.0 * tolerance * (1 + 1e-6)) << "junction " << k;
    // Torques: Γ = D − Jᵀf with D continuous: a jump of at most the force jump times the lever arms (< 1 m).
    EXPECT_LT((a.tau - b.tau).cwiseAbs().maxCoeff(), 2.0 * tolerance) << "junction " << k;
  }
}

TEST(PhasesSolve, WarmStartsFromAOnePhaseSolutionAndFromAnEarlierSolution) {
  Solved& s = solved();
  nlp::MotionProblem& p = *s.pp.problem;
  // The lift's multipliers are in phase 1's rows of the start, by key.
  const auto rows = p.phase_rows(1);
  EXPECT_GT(s.start.lambda.segment(rows.first, rows.second).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(s.start.lambda.segment(0, p.phase_rows(0).second).cwiseAbs().maxCoeff(), 0.0);
  // From the optimum with its multipliers: converged again in a few iterations, at the same cost.
  const nlp::SolveResult again = nlp::solve(p, s.result.x, exact(), &s.result);
  EXPECT_EQ(again.status, "converged");
  EXPECT_LT(again.iterations, s.result.iterations / 2);
  EXPECT_NEAR(again.cost, s.result.cost, 1e-6 * std::abs(s.result.cost));
}

TEST(PhasesSolve, IpoptDerivativeCheckerFindsNoErrorAtFirstAndSecondOrder) {
  // Two and three phases (junctions, a release, a touch-down) at the transfer's start moved by 1% of each
  // variable (inside its bounds), so that no entry is checked at a special value. Ipopt's second-order test
  // evaluates the Hessian once per row (m times): it runs on the same motion with 7 control points and 2
  // nodes per span (m = 315 and 496 rows, 13 s and 39 s; the full size, m = 1 211, takes 12 min).
  // Ipopt's forward differences (step 1e-8) carry round-off: in the first order 1e-4 on the cost, in the
  // second order up to 1.02e-2 on rows whose Jacobian entries reach 6e4 (phase 2's hip torque limit;
  // central differences with h = 1e-4 give 1e-7 there against an exact 0) and 5e-3 on the lifted phase's β
  // (exact 0: see below). A wrong entry is off by O(1).
  for (const auto& [order, tol] : {std::pair<std::string, double>{"first-order", 1e-3}, {"second-order", 3e-2}}) {
    nlp::PaperProblemSettings st = planar_phases::default_settings();
    if (order == "second-order") st.n_ctrl = 7, st.nodes_per_span = 2;
    for (int phases : {2, 3}) {
      planar_phases::Problem pp = planar_phases::problem(20.0, st, phases);
      const Eigen::VectorXd x = test::moved_start(pp, st, [](int i, double xi) {
        return 0.01 * std::sin(1.0 + 7.3 * i) * std::max(1.0, std::abs(xi));
      });
      const std::string log = test::derivative_check_log(*pp.problem, x, order, tol);
      EXPECT_NE(log.find("No errors detected by derivative checker"), std::string::npos)
          << phases << " phases, " << order << ":\n"
          << log.substr(0, 3000);
    }
  }
}

TEST(PhasesSolve, TheLiftedPhasesForcesDoNotDependOnItsWeights) {
  // Feet and hands carry the lifted body with as many force components as rows to balance (the planar base
  // and the knee): the distribution is square, its forces unique, and β has no effect there; the exact
  // derivatives with respect to it are 0.
  Solved& s = solved();
  nlp::Phase& lifted = s.pp.problem->phase(1);
  const Eigen::VectorXd x = s.pp.problem->phase_variables(s.result.x, 1);
  Eigen::VectorXd y = x;
  for (int c = 0; c < static_cast<int>(lifted.contacts().size()); ++c)
    for (int i = 0; i < lifted.n_beta_control_points(); ++i) y[lifted.beta_index(c, i)] *= 3.7 + c;
  const double fx = lifted.cost(x), fy = lifted.cost(y);
  EXPECT_NEAR(fx, fy, 1e-12 * std::abs(fx));
  Eigen::VectorXd g;
  lifted.cost_gradient(x, g);
  for (int c = 0; c < static_cast<int>(lifted.contacts().size()); ++c)
    for (int i = 0; i < lifted.n_beta_control_points(); ++i)
      EXPECT_LT(std::abs(g[lifted.beta_index(c, i)]), 1e-9 * std::max(1.0, std::abs(fx))) << c << ", " << i;
}

TEST(PhasesSolve, ReportNamesThePhaseOfEachRow) {
  Solved& s = solved();
  const nlp::ConstraintReport rep = nlp::check_constraints(*s.pp.problem, s.result.x);
  EXPECT_TRUE(rep.failures.empty());
  int phases_seen[3] = {0, 0, 0};
  for (const auto& e : rep.worst) {
    ASSERT_EQ(e.term.rfind("phase ", 0), 0u) << e.term;
    ++phases_seen[e.term[6] - '0'];
  }
  for (int k = 0; k < 3; ++k) EXPECT_GT(phases_seen[k], 0) << "phase " << k;
  EXPECT_EQ(rep.grid_points, 3 * (10 * s.pp.problem->phase(0).n_samples() + 1));
}

// The whole-motion certificate across the switches: at an unloaded end (seat A's release, seat B's
// unloaded landing) the friction rows are constants of that instant (ConstraintTerm::unload); the
// certificate measures the rows that hold right next to it, so its excess there is what the motion does
// (a contact carrying at most the release tolerance is below the unilateral ε), not the jump between that
// constant and the rows (read as an interpolation error of about 1, as the SPT's whole transfer showed).
TEST(PhasesSolve, CertificateAtUnloadedEndsBoundsTheRowsThatHold) {
  Solved& s = solved();
  const nlp::Certificate c = nlp::certify_constraints(*s.pp.problem, s.result.x);
  EXPECT_TRUE(c.failures.empty()) << c.summary();
  // Measured: the friction rows' largest excess 0.0076 body weights (seat A mid-pre-lift, nearly unloaded,
  // not at an end); the constants at the unloaded ends read as rows gave excesses of about 1 (0.9994 and
  // 1.0000 on the SPT's whole transfer, Sc1 and Sc7, before the certificate moved its end checks off them).
  for (const auto& t : c.terms)
    if (t.term.find("friction") != std::string::npos) EXPECT_LT(t.excess, 0.01) << c.summary();
}

TEST(PhasesSolve, IntervalEvaluationInOnePhaseRefinesThatPhase) {
  Solved& s = solved();
  planar_phases::Problem pp = planar_phases::problem(20.0, planar_phases::default_settings());
  const std::vector<std::string> grid_keys = pp.problem->row_keys();
  pp.problem->phase(1).set_evaluation("friction", nlp::Evaluation::Interval);  // the lift: no unloaded contact
  EXPECT_FALSE(pp.problem->phase(0).has_interval_terms());
  nlp::RefineOptions refine;
  refine.max_rounds = 2;
  refine.focus_margin = 0.2;  // pieces on the spans whose cones come within 0.2 of their bound at the start
  nlp::SolverOptions o = exact();
  o.hessian = nlp::HessianMode::Auto;  // rows over pieces: the limited-memory Hessian
  o.max_iterations = 600;
  o.kkt_solver = nlp::best_available_kkt_solver();  // as the SPT study solves
  // Warm-started as the study does: the grid optimum and its multipliers, carried by row key. The
  // limited-memory solve of this small example is slow to converge and follows the last bits: measured,
  // 283 iterations to Ipopt's acceptable level with this focus (MUMPS); with pieces on every span it ends
  // in a failed restoration, and without the multipliers it reaches 600 iterations (issue 33 note,
  // docs/nlp.md). After Ω's products were reordered (issue 37) the MUMPS path ended in a failed
  // restoration after 80 iterations, the condensed KKT solver's in "acceptable" after 429.
  const nlp::SolveResult warm = nlp::carry_multipliers(s.result, grid_keys, pp.problem->row_keys());
  const nlp::SolveResult r = nlp::solve_refined(*pp.problem, s.result.x, o, refine, &warm);
  nlp::Phase& lifted = pp.problem->phase(1);
  std::printf("interval mode in phase 1: %s after %d iterations, %d refinements, %zu pieces, cost %.9g (grid %.9g)\n",
              r.status.c_str(), r.iterations, r.refinements, lifted.pieces().size(), r.cost, s.result.cost);
  EXPECT_TRUE(r.status == "converged" || r.status == "acceptable") << r.status;
  ASSERT_TRUE(r.term_truncation.count("phase 1 | friction")) << "truncation keyed by phase";
  EXPECT_FALSE(lifted.pieces().empty());
  EXPECT_TRUE(pp.problem->phase(0).pieces().empty() || !pp.problem->phase(0).has_interval_terms());
  // Over whole spans the cones hold at every instant, not only at the samples: the cost can only rise, and
  // little (the grid optimum is nearly feasible between samples).
  EXPECT_GE(r.cost, s.result.cost - 1e-6 * s.result.cost);
  EXPECT_LT(r.cost, s.result.cost * (1 + 1e-3));
}
