// Static parameters (nlp/parameters.hpp, MotionProblem::add_parameter, couple_parameter) and the contact
// resultant constraint (the epigraph of the peak load): values against the problem without parameters (to
// the bit at θ = 0, by exactly a·θ on the coupled rows elsewhere), a column shared by two phases, J, ∇f
// and H against central differences, Ipopt's derivative checker at first and second order (with passive
// joint moments as well), a parameter fixed by its bounds against the problem built with its target moved,
// the epigraph's bound equal to the peak at the optimum and below the paper optimum's peak, and bad input.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <mcmotion/human/passive_moments.hpp>
#include <mcmotion/nlp/ipopt_solver.hpp>
#include <mcmotion/nlp/report.hpp>
#include <sstream>

#include "ipopt_checker.hpp"
#include "nlp_checks.hpp"
#include "planar_phases_start.hpp"
#include "support/planar_transfer.hpp"

using namespace mcmotion;

namespace {

constexpr double kBodyWeight = 600.0;  // N: the planar sitter's loads in O(1) units

nlp::PaperProblemSettings small_phases() {
  nlp::PaperProblemSettings st = planar_phases::default_settings();
  st.n_ctrl = 7;
  st.nodes_per_span = 2;
  st.placement_band = 0.005;
  return st;
}

/// The planar sitter's first two phases (seated, lifted) with the hand's peak-load rows in both, and, with
/// `parameters`, the hand placement's world x moved by θ_hand (both phases: one column) and the epigraph
/// bound z of the hand's squared load.
planar_phases::Problem two_phases(bool parameters) {
  const nlp::PaperProblemSettings st = small_phases();
  planar_phases::Problem pp = planar_phases::problem(20.0, st, 2);
  nlp::MotionProblem& p = *pp.problem;
  for (int k = 0; k < 2; ++k)
    p.phase(k).add_constraint(std::make_shared<nlp::ContactResultantConstraint>(
        p.phase(k).distribution(), std::vector<std::string>{"hand", "foot"}, kBodyWeight, parameters ? 0.0 : 4.0));
  if (!parameters) return pp;
  nlp::Parameter hand{"hand_x", -0.1, 0.1, 0.0};
  hand.regularization = 3.0;
  hand.reference = 0.02;
  nlp::Parameter peak{"peak", 0.0, 4.0, 0.5};
  peak.weight = 2.0;
  p.add_parameter(hand);
  p.add_parameter(peak);
  for (int k = 0; k < 2; ++k) {
    p.couple_parameter(k, "contact_placement", "hand row 0", "hand_x", -1.0);
    p.couple_parameter(k, "contact_placement_band", "hand row 0", "hand_x", -1.0);
    p.couple_parameter(k, "contact_resultant", "hand", "peak", -1.0);
    p.couple_parameter(k, "contact_resultant", "foot", "peak", -1.0);
  }
  return pp;
}

/// A start inside the bounds with every variable moved a little (no entry checked at a special value).
Eigen::VectorXd moved(const planar_phases::Problem& pp, const Eigen::VectorXd& theta) {
  const nlp::PaperProblemSettings st = small_phases();
  const Eigen::VectorXd phases = test::moved_start(pp, st, [](int i, double xi) {
    return 0.01 * std::sin(1.0 + 7.3 * i) * std::max(1.0, std::abs(xi));
  });
  Eigen::VectorXd x = phases;  // the parameters' slots are the last ones (MotionProblem::join)
  x.tail(theta.size()) = theta;
  return x;
}


std::string invalid_argument_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no std::invalid_argument)";
}

}  // namespace

TEST(Parameters, AtZeroTheRowsAreThoseWithoutParametersAndElsewhereTheyMoveByExactlyTheCoupling) {
  planar_phases::Problem with = two_phases(true), without = two_phases(false);
  nlp::MotionProblem &p = *with.problem, &q = *without.problem;
  ASSERT_EQ(p.n_variables(), q.n_variables() + 2);
  ASSERT_EQ(p.n_constraints(), q.n_constraints());
  EXPECT_EQ(p.row_keys(), q.row_keys());
  EXPECT_EQ(p.parameter_column(0), q.n_variables());
  const Eigen::VectorXd xq = moved(without, Eigen::VectorXd(0));
  Eigen::VectorXd x0(p.n_variables()), x1(p.n_variables());
  x0 << xq, 0.0, 0.0;
  x1 << xq, 0.037, 1.25;
  Eigen::VectorXd gq, g0, g1;
  q.constraints(xq, gq);
  p.constraints(x0, g0);
  p.constraints(x1, g1);
  Eigen::VectorXd lo, hi, lq, hq;
  p.constraint_bounds(lo, hi);
  q.constraint_bounds(lq, hq);
  // The rows without parameters differ only in the resultant rows' upper bound (4 there, z here).
  const std::vector<std::string> keys = p.row_keys();
  int coupled = 0;
  for (int r = 0; r < p.n_constraints(); ++r) {
    const std::string& key = keys[r];
    const bool resultant = key.find("contact_resultant") != std::string::npos;
    const bool hand_x = (key.find("contact_placement") != std::string::npos) && key.find("hand row 0") != std::string::npos;
    EXPECT_EQ(g0[r], gq[r]) << key;  // bit for bit at θ = 0
    const double expected = resultant ? -1.25 : hand_x ? -0.037 : 0.0;
    if (expected != 0.0) {
      ++coupled;
      EXPECT_NEAR(g1[r] - g0[r], expected, 1e-15) << key;
    } else {
      EXPECT_EQ(g1[r], g0[r]) << key;
    }
    if (!resultant) EXPECT_EQ(hi[r], hq[r]) << key;
  }
  EXPECT_GT(coupled, 20);
  // The phase's own report sees the same values: evaluate_at adds the couplings.
  const nlp::PointValues a = p.evaluate_at_time(x1, 0.3), b = q.evaluate_at_time(xq, 0.3);
  ASSERT_TRUE(a.ok && b.ok);
  for (std::size_t t = 0; t < a.terms.size(); ++t) {
    if (p.phase(0).terms()[t]->name() != "contact_resultant") continue;
    EXPECT_NEAR(a.terms[t][0] - b.terms[t][0], -1.25, 1e-15);
  }
  // Cost: the phases' plus w z + r (θ − θ_ref)²; the parts name it.
  const double f0 = q.cost(xq), f1 = p.cost(x1);
  EXPECT_NEAR(f1 - f0, 2.0 * 1.25 + 3.0 * (0.037 - 0.02) * (0.037 - 0.02), 1e-12);
  int parts = 0;
  for (const auto& [name, value] : p.cost_parts()) parts += name.rfind("parameter | ", 0) == 0;
  EXPECT_EQ(parts, 2);
  // Bounds of the parameters' columns.
  Eigen::VectorXd vl, vh;
  p.variable_bounds(vl, vh);
  EXPECT_EQ(vl[p.parameter_column(1)], 0.0);
  EXPECT_EQ(vh[p.parameter_column(1)], 4.0);
}

TEST(Parameters, OneColumnIsSharedByThePhasesAndItsDerivativesMatchCentralDifferences) {
  planar_phases::Problem pp = two_phases(true);
  nlp::MotionProblem& p = *pp.problem;
  Eigen::VectorXd theta(2);
  theta << 0.021, 0.8;
  const Eigen::VectorXd x = moved(pp, theta);
  const Eigen::MatrixXd J = test::dense_jacobian(p, x);
  for (int k = 0; k < 2; ++k) {
    const auto [r0, n] = p.phase_rows(k);
    EXPECT_GT(J.block(r0, p.parameter_column(0), n, 1).cwiseAbs().sum(), 0.0) << "phase " << k;
    EXPECT_GT(J.block(r0, p.parameter_column(1), n, 1).cwiseAbs().sum(), 0.0) << "phase " << k;
  }
  test::check_derivatives(p, x, 2e-6);
  Eigen::VectorXd lambda(p.n_constraints());
  for (int i = 0; i < lambda.size(); ++i) lambda[i] = std::cos(0.37 * i);
  // As in test_phases.cpp: the smooth cones of nearly unloaded points have large third derivatives, so
  // the central differences' O(h²) error must fall 16-fold when h falls 4-fold (a wrong entry stays).
  const double coarse = test::hessian_error(p, x, 0.7, lambda, 1e-5);
  const double fine = test::hessian_error(p, x, 0.7, lambda, 2.5e-6);
  EXPECT_LT(fine, 5e-3);
  if (fine > 1e-7) EXPECT_GT(coarse / fine, 10.0) << coarse << " then " << fine;
  // Only the parameters' own rows: the resultant rows' multipliers alone, σ = 0.
  Eigen::VectorXd only = Eigen::VectorXd::Zero(p.n_constraints());
  const std::vector<std::string> keys = p.row_keys();
  for (int r = 0; r < p.n_constraints(); ++r)
    if (keys[r].find("contact_resultant") != std::string::npos) only[r] = lambda[r];
  EXPECT_LT(test::hessian_error(p, x, 0.0, only, 1e-5), 1e-5);
  // The regularization's curvature sits on the diagonal: 2 r σ.
  const Eigen::MatrixXd H = test::dense_hessian(p, x, 0.7, lambda);
  EXPECT_NEAR(H(p.parameter_column(0), p.parameter_column(0)), 2.0 * 3.0 * 0.7, 1e-14);
  EXPECT_EQ(H(p.parameter_column(1), p.parameter_column(1)), 0.0);
}

TEST(Parameters, IpoptsDerivativeCheckerFindsNoErrorAtFirstAndSecondOrder) {
  planar_phases::Problem pp = two_phases(true);
  // With passive joint moments too (multibody/passive_torques.hpp): the published knee and hip flexion
  // curves on the sitter's knee and hip, their limits moved next to the seated posture so that their
  // values, slopes and curvatures all show (as in test_passive_problem.cpp).
  std::vector<PassiveCoordinateMoment> pm;
  for (const auto& [published, coordinate] :
       {std::pair<const char*, const char*>{"l_knee", "knee"}, {"l_hip_flexion", "hip"}}) {
    PassiveCoordinateMoment e = human::published_passive_moment(published, 0.3);
    e.coordinate = coordinate;
    const double qs = e.sign * pp.qa[pp.problem->model().idx_v(coordinate)];
    e.theta_upper = qs + 0.15;
    e.theta_lower = qs - 0.25;
    e.k2 = std::min(e.k2, 12.0);
    e.k4 = std::max(e.k4, -12.0);
    pm.push_back(e);
  }
  const PassiveTorques passive(pp.problem->model(), pm);
  EXPECT_GT(passive.torques(pp.qa, Eigen::VectorXd::Zero(pp.qa.size())).cwiseAbs().maxCoeff(), 1.0);
  pp.problem->set_passive_torques(passive);
  Eigen::VectorXd theta(2);
  theta << -0.013, 0.6;
  const Eigen::VectorXd x = moved(pp, theta);
  // Tolerances as in test_phases_solve.cpp (forward differences of 1e-8 on this motion).
  for (const auto& [order, tol] : {std::pair<std::string, double>{"first-order", 1e-3}, {"second-order", 3e-2}}) {
    const std::string log = test::derivative_check_log(*pp.problem, x, order, tol);
    EXPECT_NE(log.find("No errors detected by derivative checker"), std::string::npos)
        << order << ":\n" << log.substr(0, 4000);
  }
}

TEST(Parameters, AParameterFixedByItsBoundsGivesTheOptimumOfTheProblemBuiltWithItsValue) {
  // The planar arm's wall held at x + 0.0 in the problem, its tip target at x − s by a parameter fixed at s
  // by its bounds, against the problem whose target is at x − s: the same optimum. The ends stay fixed, so
  // the moved wall point is reached by the motion between them (s small: 5 mm).
  const double s = 0.005;
  nlp::PaperProblemSettings st;
  st.degree = 5;
  st.n_ctrl = 9;
  Eigen::Vector3d qa, qb;
  nlp::MotionProblem base = planar::problem(15.0, st, &qa, &qb);
  const Eigen::VectorXd x0 = planar::initial_guess(base, qa, qb);
  // The problem with the target moved, built from the same pieces.
  Contact tip = base.contacts()[0];
  tip.world_T_environment.translation.x() -= s;
  std::vector<CoordinateConditions> bc(3);
  for (int j = 0; j < 3; ++j) {
    bc[j].start = {qa[j], true, true};
    bc[j].end = {qb[j], true, true};
  }
  nlp::PaperProblemSettings ps = st;
  ps.optimize_beta = false;
  nlp::MotionProblem moved_target =
      nlp::make_paper_problem(planar::model(), {tip}, {"joint2"}, Eigen::VectorXd::Constant(1, 15.0), ps, bc);
  nlp::MotionProblem& with = base;
  with.add_parameter(nlp::Parameter{"wall_x", -s, -s, -s});
  with.couple_parameter(0, "contact_placement", "tip row 0", "wall_x", -1.0);
  nlp::SolverOptions o;
  o.hessian = nlp::HessianMode::Exact;
  const nlp::SolveResult a = nlp::solve(moved_target, x0, o);
  Eigen::VectorXd xw(with.n_variables());
  xw << x0, -s;
  const nlp::SolveResult b = nlp::solve(with, xw, o);
  ASSERT_EQ(a.status, "converged");
  ASSERT_EQ(b.status, "converged");
  EXPECT_NEAR(a.cost, b.cost, 1e-7 * std::abs(a.cost));
  EXPECT_LT((a.x - b.x.head(a.x.size())).cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_EQ(b.x[with.parameter_column(0)], -s);
  const nlp::ConstraintReport ra = nlp::check_constraints(moved_target, a.x), rb = nlp::check_constraints(with, b.x);
  EXPECT_NEAR(ra.max_violation, rb.max_violation, 1e-6);
  std::printf("wall moved by %g m: cost %.9f (target moved) vs %.9f (parameter), %d vs %d iterations\n", s, a.cost,
              b.cost, a.iterations, b.iterations);
}

TEST(Parameters, TheEpigraphBoundIsThePeakAtItsOptimumAndLowersThePeakOfThePaperOptimum) {
  nlp::PaperProblemSettings st;
  st.degree = 5;
  st.n_ctrl = 9;
  Eigen::Vector3d qa, qb;
  nlp::MotionProblem paper = planar::problem(15.0, st, &qa, &qb), peak = planar::problem(15.0, st, &qa, &qb);
  const Eigen::VectorXd x0 = planar::initial_guess(paper, qa, qb);
  const double scale = 100.0;  // N
  peak.add_constraint(std::make_shared<nlp::ContactResultantConstraint>(peak.distribution(),
                                                                        std::vector<std::string>{"tip"}, scale, 0.0));
  nlp::Parameter z{"peak", 0.0, 100.0, 10.0};
  z.weight = 100.0;
  peak.add_parameter(z);
  peak.couple_parameter(0, "contact_resultant", "tip", "peak", -1.0);
  nlp::SolverOptions o;
  o.hessian = nlp::HessianMode::Exact;
  const nlp::SolveResult a = nlp::solve(paper, x0, o);
  Eigen::VectorXd xz(peak.n_variables());
  xz << x0, 10.0;
  const nlp::SolveResult b = nlp::solve(peak, xz, o);
  ASSERT_EQ(a.status, "converged");
  ASSERT_EQ(b.status, "converged");
  // The peaks of |R/scale|² on the fine grid of each optimum.
  auto fine_peak = [&](const nlp::MotionProblem& p, const Eigen::VectorXd& x) {
    double m = 0.0;
    nlp::check_constraints(p, x, 10, 1e-6, [&](double, const nlp::PointValues& v) {
      Eigen::Vector3d r = Eigen::Vector3d::Zero();
      for (const auto& f : v.world_forces) r += f;
      m = std::max(m, r.squaredNorm() / (scale * scale));
    });
    return m;
  };
  const double za = fine_peak(paper, a.x), zb = fine_peak(peak, b.x), z_opt = b.x[peak.parameter_column(0)];
  EXPECT_LT(zb, za) << "the epigraph should lower the peak";
  EXPECT_GT(b.cost - z.weight * z_opt, a.cost) << "at the price of eq. 14's cost";
  EXPECT_NEAR(zb, z_opt, 2e-3 * z_opt) << "the bound should be the peak at the optimum (between samples: the fine grid)";
  bool reported = false;
  for (const auto& e : nlp::check_constraints(peak, b.x).worst)
    if (e.term == "contact_resultant") {
      reported = true;
      EXPECT_LE(e.violation, 2e-3 * z_opt);
      EXPECT_NEAR(e.value, 0.0, 2e-3 * z_opt) << "active: |R/scale|² − z reaches 0";
    }
  EXPECT_TRUE(reported);
  std::printf("peak |R| %.3f N (paper optimum) -> %.3f N (epigraph), z = %.6f\n", scale * std::sqrt(za),
              scale * std::sqrt(zb), z_opt);
}

TEST(Parameters, BadParametersAndCouplingsAreRefusedByName) {
  planar_phases::Problem pp = two_phases(false);
  nlp::MotionProblem& p = *pp.problem;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::string e = invalid_argument_of([&] { p.add_parameter(nlp::Parameter{"seat_z", 0.1, -0.1, 0.0}); });
  EXPECT_NE(e.find("parameter 'seat_z': empty bounds"), std::string::npos) << e;
  e = invalid_argument_of([&] { p.add_parameter(nlp::Parameter{"seat_z", nan, 0.1, 0.0}); });
  EXPECT_NE(e.find("empty bounds"), std::string::npos) << e;
  e = invalid_argument_of([&] { p.add_parameter(nlp::Parameter{"seat_z", 0.0, 0.1, 0.5}); });
  EXPECT_NE(e.find("initial value"), std::string::npos) << e;
  nlp::Parameter w{"seat_z", 0.0, 0.1, 0.0};
  w.weight = nan;
  e = invalid_argument_of([&] { p.add_parameter(w); });
  EXPECT_NE(e.find("parameter 'seat_z': weight is not finite"), std::string::npos) << e;
  w.weight = 0.0;
  w.regularization = -1.0;
  e = invalid_argument_of([&] { p.add_parameter(w); });
  EXPECT_NE(e.find("regularization"), std::string::npos) << e;
  p.add_parameter(nlp::Parameter{"seat_z", 0.0, 0.1, 0.0});
  e = invalid_argument_of([&] { p.add_parameter(nlp::Parameter{"seat_z", 0.0, 0.1, 0.0}); });
  EXPECT_NE(e.find("already defined"), std::string::npos) << e;
  e = invalid_argument_of([&] { p.couple_parameter(0, "contact_placement", "hand row 0", "seat_y", -1.0); });
  EXPECT_NE(e.find("no parameter called 'seat_y'"), std::string::npos) << e;
  e = invalid_argument_of([&] { p.couple_parameter(1, "no_such_term", 0, "seat_z", -1.0); });
  EXPECT_NE(e.find("phase 1 | motion problem: no constraint term called 'no_such_term'"), std::string::npos) << e;
  e = invalid_argument_of([&] { p.couple_parameter(0, "contact_placement", "elbow row 9", "seat_z", -1.0); });
  EXPECT_NE(e.find("no row labelled 'elbow row 9'"), std::string::npos) << e;
  e = invalid_argument_of([&] { p.couple_parameter(0, "contact_placement", 99, "seat_z", -1.0); });
  EXPECT_NE(e.find("has no row 99"), std::string::npos) << e;
  e = invalid_argument_of([&] { p.couple_parameter(0, "contact_placement", 0, "seat_z", nan); });
  EXPECT_NE(e.find("must be finite and nonzero"), std::string::npos) << e;
  e = invalid_argument_of([&] { p.couple_parameter(7, "contact_placement", 0, "seat_z", 1.0); });
  EXPECT_NE(e.find("no phase 7"), std::string::npos) << e;
  p.couple_parameter(0, "contact_placement", 0, "seat_z", 1.0);
  // Terms and rows by name: the index the values come in, the row of a label, -1 for none.
  const nlp::Phase& ph = p.phase(0);
  const int placement = ph.term_index("contact_placement");
  ASSERT_GE(placement, 0);
  EXPECT_EQ(ph.terms()[placement]->name(), "contact_placement");
  EXPECT_EQ(ph.term_index("no_such_term"), -1);
  const int row = ph.term_row("contact_placement", "hand row 0");
  ASSERT_GE(row, 0);
  EXPECT_EQ(ph.terms()[placement]->row_label(row), "hand row 0");
  EXPECT_EQ(ph.term_row("contact_placement", "elbow row 9"), -1);
  EXPECT_EQ(ph.term_row("no_such_term", "hand row 0"), -1);
  // A phase with coupled rows needs θ with its variables: its variables alone are refused.
  Eigen::VectorXd x = Eigen::VectorXd::Zero(p.n_variables());
  e = invalid_argument_of([&] { p.phase(0).evaluate_at(p.phase_variables(x, 0), 0.5); });
  EXPECT_NE(e.find("then its owner's 1 parameters"), std::string::npos) << e;
  e = invalid_argument_of(
      [&] { nlp::ContactResultantConstraint(p.phase(0).distribution(), {"elbow"}, 100.0, 0.0); });
  EXPECT_NE(e.find("unknown contact 'elbow'"), std::string::npos) << e;
}
