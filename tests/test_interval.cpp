// Constraints over whole pieces of the motion (docs/interval.md): exact derivatives of the Bernstein rows, a
// solution that holds between the samples where the grid solution does not, truncation and refinement.
#include <mcmotion/nlp/certify.hpp>
#include <mcmotion/nlp/report.hpp>
#include <mcmotion/nlp/ipopt_solver.hpp>

#include "support/planar_transfer.hpp"
#include "support/seated_humanoid.hpp"
#include "nlp_checks.hpp"

using namespace mcmotion;

namespace {
nlp::PaperProblemSettings planar_settings(nlp::Evaluation e, int pieces = 1,
                                          nlp::IntervalPolynomial poly = nlp::IntervalPolynomial::Taylor) {
  nlp::PaperProblemSettings s;
  s.interval_polynomial = poly;
  s.degree = 5;
  s.n_ctrl = 9;
  s.evaluation = e;
  s.interval_pieces = pieces;
  return s;
}

// Worst violation of every inequality term against its optimization bounds, on 100 points per knot span.
struct DenseCheck {
  double worst = 0.0;
  std::string where;
};
DenseCheck dense_check(const nlp::MotionProblem& p, const Eigen::VectorXd& x) {
  DenseCheck out;
  const int n = 100 * static_cast<int>(p.knots().spans().size());
  for (int k = 0; k <= n; ++k) {
    const double s = double(k) / n;
    const auto pv = p.evaluate_at(x, s);
    EXPECT_TRUE(pv.ok) << pv.message;
    for (std::size_t t = 0; t < p.terms().size(); ++t) {
      if (p.terms()[t]->name() == "contact_placement" || pv.terms[t].size() == 0) continue;
      Eigen::VectorXd lo, hi;
      p.terms()[t]->bounds(lo, hi);
      for (int r = 0; r < lo.size(); ++r) {
        const double v = std::max(lo[r] - pv.terms[t][r], pv.terms[t][r] - hi[r]);
        if (v > out.worst)
          out = {v, p.terms()[t]->name() + " " + p.terms()[t]->row_label(r) + " at s = " + std::to_string(s)};
      }
    }
  }
  return out;
}

// The planar example with its joint torques limited to 70 % of the grid optimum's peak (so the limit is
// active and binds between the samples).
double torque_peak(const nlp::MotionProblem& p, const Eigen::VectorXd& x) {
  double peak = 0.0;
  for (int k = 0; k <= 400; ++k) {
    const auto pv = p.evaluate_at(x, k / 400.0);
    peak = std::max({peak, std::abs(pv.tau[0]), std::abs(pv.tau[2])});
  }
  return peak;
}

// The seated humanoid (four contacts) on one knot span, its friction and torque limits in interval mode.
nlp::PaperProblemSettings humanoid_interval_settings(int beta_control_points = 1,
                                                     nlp::IntervalPolynomial poly = nlp::IntervalPolynomial::Taylor) {
  nlp::PaperProblemSettings s;
  s.interval_polynomial = poly;
  s.degree = 5;
  s.n_ctrl = 6;
  s.nodes_per_span = 2;
  s.evaluation = nlp::Evaluation::Interval;
  s.beta_control_points = beta_control_points;
  return s;
}

const nlp::IntervalPolynomial kPolynomials[] = {nlp::IntervalPolynomial::Taylor, nlp::IntervalPolynomial::Chebyshev};
const char* name(nlp::IntervalPolynomial poly) {
  return poly == nlp::IntervalPolynomial::Taylor ? "Taylor" : "Chebyshev";
}
}  // namespace

TEST(IntervalMode, LayoutHasOneBernsteinRowPerCoefficient) {
  Eigen::Vector3d qa, qb;
  nlp::MotionProblem grid = planar::problem(2.0, planar_settings(nlp::Evaluation::Grid), &qa, &qb);
  nlp::MotionProblem iv = planar::problem(2.0, planar_settings(nlp::Evaluation::Interval, 2), &qa, &qb);
  // Friction (2 rows) and torque limits (2 actuated joints) leave the grid: 4 rows per sample, and come
  // back as 4 x (order + 1) rows on each of 2 x 4 pieces.
  EXPECT_EQ(grid.n_constraints() - iv.n_constraints(), 4 * grid.n_samples() - 4 * (nlp::kIntervalOrder + 1) * 8);
  EXPECT_EQ(iv.pieces().size(), 8u);
  EXPECT_TRUE(iv.has_interval_terms());
  EXPECT_THROW(iv.set_evaluation("no_such_term", nlp::Evaluation::Interval), std::invalid_argument);
  // A term imposed at the ends only has no interval evaluation.
  iv.add_constraint(std::make_shared<nlp::FramePlacementConstraint>(iv.model(), "tip_start", "tip", SE3::Identity(),
                                                                    OrientationMatch::None,
                                                                    nlp::FramePlacementConstraint::When::Start),
                    nlp::Evaluation::Interval);
  EXPECT_THROW(iv.n_constraints(), std::invalid_argument);
}

TEST(IntervalMode, DerivativesMatchFiniteDifferencesOnThePlanarExample) {
  Eigen::Vector3d qa, qb;
  for (auto poly : kPolynomials)
    for (int pieces : {1, 2}) {
      SCOPED_TRACE(name(poly));
      nlp::MotionProblem p = planar::problem(2.0, planar_settings(nlp::Evaluation::Interval, pieces, poly), &qa, &qb);
      p.set_evaluation("contact_placement", nlp::Evaluation::Interval);
      Eigen::VectorXd x = planar::initial_guess(p, qa, qb);
      x.head(x.size() - 1) += 0.05 * Eigen::VectorXd::Random(x.size() - 1);
      test::check_derivatives(p, x, 1e-6);
    }
}

TEST(IntervalMode, DerivativesMatchFiniteDifferencesOnTheHumanoidWithFourContacts) {
  static const human::HumanModel h = seated::model();
  for (auto poly : kPolynomials) {
    SCOPED_TRACE(name(poly));
    nlp::MotionProblem p = seated::problem(h, humanoid_interval_settings(1, poly));
    const Eigen::VectorXd x = seated::perturbed_sitting(h, p);
    test::check_derivatives(p, x, 2e-6);
  }
}

// A time-varying β (cubic B-spline, 6 control points: interior knots at 1/3 and 2/3, inside the knot span)
// is expanded on the pieces like q: pieces are also cut at β's knots, the Bernstein rows have exact
// derivatives, and the truncation falls by ~2^7 when the pieces are halved (a β frozen over a piece would
// leave a first-order error that halving only halves).
TEST(IntervalMode, TimeVaryingBetaIsExpandedOnThePieces) {
  static const human::HumanModel h = seated::model();
  for (auto poly : kPolynomials) {
    SCOPED_TRACE(name(poly));
    nlp::MotionProblem p = seated::problem(h, humanoid_interval_settings(6, poly));
    ASSERT_EQ(p.knots().spans().size(), 1u);
    ASSERT_EQ(p.pieces().size(), 3u);
    EXPECT_NEAR(p.pieces()[0].s1, 1.0 / 3.0, 1e-15);
    EXPECT_NEAR(p.pieces()[1].s1, 2.0 / 3.0, 1e-15);
    Eigen::VectorXd x = seated::perturbed_sitting(h, p);
    for (int c = 0; c < p.distribution().n_contacts(); ++c)
      for (int i = 0; i < 6; ++i) x[p.beta_index(c, i)] = 0.4 + 0.5 * c + 0.6 * std::abs(i - 2.5);
    ASSERT_GT((p.beta_at(x, 0.1) - p.beta_at(x, 0.5)).norm(), 0.3);
    test::check_derivatives(p, x, 2e-6);
    const auto before = p.interval_truncation(x);
    ASSERT_EQ(p.refine_intervals(x, 0.0), static_cast<int>(before.size()));
    const auto after = p.interval_truncation(x);
    for (std::size_t k = 0; k < before.size(); ++k) {
      std::printf("piece [%.3f, %.3f]: truncation %.3e -> %.3e, %.3e (%s)\n", before[k].s0, before[k].s1,
                  before[k].error, after[2 * k].error, after[2 * k + 1].error, before[k].where.c_str());
      EXPECT_LT(std::max(after[2 * k].error, after[2 * k + 1].error), before[k].error / 30.0) << "piece " << k;
    }
  }
}

TEST(IntervalMode, OneAndTwoThreadsGiveBitIdenticalResults) {
  Eigen::Vector3d qa, qb;
  auto s = planar_settings(nlp::Evaluation::Interval, 2);
  nlp::MotionProblem p1 = planar::problem(2.0, s, &qa, &qb);
  s.threads = 2;
  nlp::MotionProblem p2 = planar::problem(2.0, s, &qa, &qb);
  const Eigen::VectorXd x = planar::initial_guess(p1, qa, qb);
  Eigen::VectorXd g1, g2, j1, j2;
  p1.constraints(x, g1);
  p2.constraints(x, g2);
  p1.constraint_jacobian(x, j1);
  p2.constraint_jacobian(x, j2);
  EXPECT_TRUE(g1 == g2);
  EXPECT_TRUE(j1 == j2);
}

// With an active torque limit, the grid solution exceeds it between samples; the interval solution holds
// it everywhere (dense check: 100 points per span) within the solver tolerance plus the truncation.
TEST(IntervalMode, SolutionHoldsBetweenSamplesWhereTheGridSolutionDoesNot) {
  Eigen::Vector3d qa, qb;
  nlp::MotionProblem free_problem = planar::problem(2.0, planar_settings(nlp::Evaluation::Grid), &qa, &qb);
  const nlp::SolveResult free_solution = nlp::solve(free_problem, planar::initial_guess(free_problem, qa, qb));
  ASSERT_TRUE(free_solution.success) << free_solution.status;
  const double peak = torque_peak(free_problem, free_solution.x);
  const double margin = 1.0 - 0.7 * peak / free_problem.model().effort_limit()[0];

  auto limited = [&](nlp::Evaluation e, nlp::IntervalPolynomial poly = nlp::IntervalPolynomial::Taylor) {
    auto s = planar_settings(e, 1, poly);
    s.torque_limit_margin = margin;
    return planar::problem(2.0, s, &qa, &qb);
  };
  nlp::MotionProblem grid = limited(nlp::Evaluation::Grid);
  const nlp::SolveResult gs = nlp::solve(grid, free_solution.x);
  ASSERT_TRUE(gs.success) << gs.status;
  const DenseCheck gd = dense_check(grid, gs.x);

  nlp::MotionProblem iv = limited(nlp::Evaluation::Interval);
  nlp::RefineOptions ro;
  ro.truncation_tolerance = 1e-5;
  const nlp::SolveResult is = nlp::solve_refined(iv, free_solution.x, {}, ro);
  ASSERT_TRUE(is.success) << is.status;
  const DenseCheck id = dense_check(iv, is.x);
  const double truncation = is.max_truncation;
  std::printf(
      "torque limit %.3f N m: grid worst %.3e (%s); interval worst %.3e (%s), truncation %.3e, %zu pieces after %d "
      "refinements; cost grid %.6f interval %.6f\n",
      0.7 * peak, gd.worst, gd.where.c_str(), id.worst, id.where.c_str(), truncation, iv.pieces().size(),
      is.refinements, gs.cost, is.cost);
  EXPECT_GT(gd.worst, 1e-4) << "the grid solution should exceed the active limit between samples";
  EXPECT_LE(id.worst, 1e-6 + truncation) << id.where;
  EXPECT_LE(truncation, 1e-5);
  EXPECT_EQ(is.interval_gaps, "");
  // Without refinement rounds the result says what the pieces leave uncovered.
  nlp::MotionProblem once = limited(nlp::Evaluation::Interval);
  ro.max_rounds = 0;
  ro.truncation_tolerance = 1e-12;
  const nlp::SolveResult os = nlp::solve_refined(once, free_solution.x, {}, ro);
  EXPECT_NE(os.interval_gaps.find("truncation above"), std::string::npos) << os.interval_gaps;
  EXPECT_GE(is.cost, gs.cost - 1e-6);  // the interval constraints are tighter (by the hull gap)
  EXPECT_LT(is.cost, 1.01 * gs.cost);

  // The same with Chebyshev-interpolated pieces: the same guarantee, about the same optimum.
  nlp::MotionProblem ic = limited(nlp::Evaluation::Interval, nlp::IntervalPolynomial::Chebyshev);
  ro.max_rounds = 3;
  ro.truncation_tolerance = 1e-5;
  const nlp::SolveResult cs = nlp::solve_refined(ic, free_solution.x, {}, ro);
  ASSERT_TRUE(cs.success) << cs.status;
  const DenseCheck cd = dense_check(ic, cs.x);
  std::printf("Chebyshev: worst %.3e (%s), truncation %.3e, %zu pieces after %d refinements; cost %.6f\n", cd.worst,
              cd.where.c_str(), cs.max_truncation, ic.pieces().size(), cs.refinements, cs.cost);
  EXPECT_LE(cd.worst, 1e-6 + cs.max_truncation) << cd.where;
  EXPECT_LE(cs.max_truncation, 1e-5);
  EXPECT_EQ(cs.interval_gaps, "");
  EXPECT_NEAR(cs.cost, is.cost, 1e-3 * is.cost);

  // The whole-motion certificate (no re-solve) bounds the grid solution's excess from above, tightly, and
  // certifies the interval solutions (within the solver tolerance and the errors).
  nlp::CertifyOptions co;
  co.optimization_bounds = true;  // the limit is the margin's (the model's own limit is far)
  const nlp::Certificate gc = nlp::certify_constraints(grid, gs.x, co), icert = nlp::certify_constraints(ic, cs.x, co);
  std::printf("certificate: grid %s\ninterval %s\n", gc.summary().c_str(), icert.summary().c_str());
  const double ge = gc.excess("torque_limit");
  EXPECT_GE(ge, gd.worst - 1e-12);
  // Tight: within twice the interpolation error of the true largest excess, sampled 2000 times on its piece and
  // 2000 times more finely around the largest sample.
  const auto& worst = *std::find_if(gc.terms.begin(), gc.terms.end(),
                                    [](const nlp::CertifiedTerm& t) { return t.term == "torque_limit"; });
  auto excess_at = [&](double s) {
    const auto pv = grid.evaluate_at(gs.x, s);
    double e = -1e300;
    for (int r = 0; r < pv.terms[2].size(); ++r)
      e = std::max({e, pv.terms[2][r] - worst.upper, worst.lower - pv.terms[2][r]});
    return e;
  };
  double sampled = -1e300, best = worst.s0, h = (worst.s1 - worst.s0) / 2000.0;
  for (int k = 0; k <= 2000; ++k)
    if (excess_at(worst.s0 + h * k) > sampled) sampled = excess_at(worst.s0 + h * k), best = worst.s0 + h * k;
  for (int k = -1000; k <= 1000; ++k)
    sampled = std::max(sampled, excess_at(best + h * k / 1000.0));  // zoom in on the peak
  ASSERT_EQ(grid.terms()[2]->name(), "torque_limit");
  std::printf("grid torque excess: certified %.6e, sampled on its piece %.6e, interpolation error %.3e\n", ge, sampled,
              worst.error);
  EXPECT_GE(ge, sampled - 1e-12);
  EXPECT_LE(ge, sampled + 2.0 * worst.error + 1e-9);  // polynomial max ≤ true max + error, plus the added error
  EXPECT_FALSE(gc.holds(1e-4));
  EXPECT_LE(icert.excess("torque_limit"), 1e-6 + cs.max_truncation + icert.max_error);
  EXPECT_LE(icert.excess("friction"), 1e-6 + cs.max_truncation + icert.max_error);
  EXPECT_GE(icert.excess("contact_placement"), 0.0);  // an equality: its |residual| over the motion
  EXPECT_LT(icert.max_error, 1e-5);
  EXPECT_EQ(gc.pieces, 4 * static_cast<int>(grid.knots().spans().size()));
}

// de Casteljau halves and the branch-and-bound maximum of a polynomial in Bernstein form, against dense
// sampling of random degree-6 polynomials.
TEST(Certificate, BernsteinMaximumIsAnUpperBoundWithinTheGap) {
  std::srand(7);
  const Eigen::MatrixXd to_bernstein = taylor_to_bernstein_matrix(6);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::VectorXd mono = Eigen::VectorXd::Random(7);  // coefficients in τ on [−1, 1]
    const Eigen::VectorXd bern = to_bernstein * mono;
    auto poly = [&](double tau) {
      double v = 0.0;
      for (int m = 6; m >= 0; --m) v = v * tau + mono[m];
      return v;
    };
    Eigen::VectorXd l, r;
    de_casteljau_halves(bern, l, r);
    EXPECT_NEAR(l[0], poly(-1.0), 1e-12);
    EXPECT_NEAR(l[6], poly(0.0), 1e-12);
    EXPECT_NEAR(r[6], poly(1.0), 1e-12);
    double sampled = -1e300;
    for (int k = 0; k <= 200000; ++k) sampled = std::max(sampled, poly(-1.0 + k / 100000.0));
    const double bound = bernstein_maximum(bern, 30, 1e-10);
    EXPECT_GE(bound, sampled - 1e-12);
    EXPECT_LE(bound, sampled + 1e-9);
    EXPECT_GE(bern.maxCoeff(), bound - 1e-15);  // never looser than the hull
  }
  // A bad option is refused.
  Eigen::Vector3d qa, qb;
  nlp::MotionProblem p = planar::problem(2.0, planar_settings(nlp::Evaluation::Grid), &qa, &qb);
  nlp::CertifyOptions bad;
  bad.gap = 0.0;
  EXPECT_THROW(nlp::certify_constraints(p, planar::initial_guess(p, qa, qb), bad), std::invalid_argument);
}

// Refinement halves the pieces whose truncation is above the tolerance, and only those.
TEST(IntervalMode, RefinementSplitsPiecesAboveTheTolerance) {
  Eigen::Vector3d qa, qb;
  nlp::MotionProblem p = planar::problem(2.0, planar_settings(nlp::Evaluation::Interval), &qa, &qb);
  const Eigen::VectorXd x = planar::initial_guess(p, qa, qb);
  auto tr = p.interval_truncation(x);
  ASSERT_EQ(tr.size(), p.pieces().size());
  std::vector<double> err;
  for (const auto& t : tr) err.push_back(t.error);
  const double tol = *std::max_element(err.begin(), err.end()) * 0.5;
  const int above = static_cast<int>(std::count_if(err.begin(), err.end(), [&](double e) { return e > tol; }));
  const int rows = p.n_constraints();
  EXPECT_EQ(p.refine_intervals(x, tol), above);
  EXPECT_EQ(static_cast<int>(p.pieces().size()), static_cast<int>(err.size()) + above);
  EXPECT_GT(p.n_constraints(), rows);
  // Halving a piece divides its truncation by about 2^(order+1) once the series converges (here > 30x);
  // the pieces below the tolerance are kept as they were.
  const auto after = p.interval_truncation(x);
  std::size_t k = 0;
  for (double e : err) {
    if (e > tol) {
      EXPECT_LT(std::max(after[k].error, after[k + 1].error), e / 30.0) << "piece " << k;
      k += 2;
    } else {
      EXPECT_EQ(after[k].error, e);
      k += 1;
    }
  }
  EXPECT_EQ(k, after.size());
  EXPECT_EQ(p.refine_intervals(x, 1e300), 0);
  EXPECT_THROW(p.interval_truncation(x, 1), std::invalid_argument);
}

// Pieces only where the interval rows are nearly active: the other spans keep grid rows, and the solution
// still holds the limit everywhere.
TEST(IntervalMode, FocusedPiecesCoverTheNearlyActiveSpans) {
  Eigen::Vector3d qa, qb;
  nlp::MotionProblem free_problem = planar::problem(2.0, planar_settings(nlp::Evaluation::Grid), &qa, &qb);
  const nlp::SolveResult free_solution = nlp::solve(free_problem, planar::initial_guess(free_problem, qa, qb));
  ASSERT_TRUE(free_solution.success);
  auto s = planar_settings(nlp::Evaluation::Interval);
  s.torque_limit_margin =
      1.0 - 0.7 * torque_peak(free_problem, free_solution.x) / free_problem.model().effort_limit()[0];
  auto sg = s;
  sg.evaluation = nlp::Evaluation::Grid;
  nlp::MotionProblem grid = planar::problem(2.0, sg, &qa, &qb);
  const nlp::SolveResult gs = nlp::solve(grid, free_solution.x);
  ASSERT_TRUE(gs.success);
  nlp::MotionProblem p = planar::problem(2.0, s, &qa, &qb);
  const int all_rows = p.n_constraints();
  const std::set<int> near = p.near_active_spans(gs.x, 0.05);
  EXPECT_FALSE(near.empty());
  EXPECT_LT(near.size(), p.knots().spans().size());
  p.set_interval_spans(near);
  EXPECT_LT(p.n_constraints(), all_rows);
  EXPECT_THROW(p.set_interval_spans({0}), std::invalid_argument);  // span 0 is empty (clamped knots)
  Eigen::VectorXd x = free_solution.x;
  x.head(x.size() - 1) += 0.02 * Eigen::VectorXd::Random(x.size() - 1);
  test::check_derivatives(p, x, 1e-6);

  nlp::MotionProblem q = planar::problem(2.0, s, &qa, &qb);
  nlp::RefineOptions ro;
  ro.truncation_tolerance = 1e-5;
  ro.focus_margin = 0.05;
  const nlp::SolveResult r = nlp::solve_refined(q, gs.x, {}, ro);
  ASSERT_TRUE(r.success) << r.status;
  const DenseCheck d = dense_check(q, r.x);
  std::printf("focused: %zu of %zu spans with pieces, %zu pieces, worst %.3e, truncation %.3e, %d rounds, cost %.6f\n",
              q.interval_spans().size(), q.knots().spans().size(), q.pieces().size(), d.worst, r.max_truncation,
              r.refinements, r.cost);
  EXPECT_LE(d.worst, 1e-6 + r.max_truncation) << d.where;
  EXPECT_LE(r.max_truncation, 1e-5);
}

// The placement band over pieces: the exact placement rows stay at the middle Gauss node of each span, the
// band |residual| <= tolerance leaves the other nodes and holds over whole pieces. Its Bernstein
// coefficients enclose the residuals at every instant of a piece (within the truncation), the rows have
// exact derivatives, and per-term tolerances and margins (m and rad beside N·m) drive refinement and focus.
TEST(IntervalMode, PlacementBandOverPiecesEnclosesTheResidualsBetweenTheExactRows) {
  static const human::HumanModel h = seated::model();
  for (auto poly : kPolynomials) {
    SCOPED_TRACE(name(poly));
    nlp::PaperProblemSettings s = humanoid_interval_settings(1, poly);
    s.nodes_per_span = 3;
    s.n_ctrl = 7;
    s.placement_band = 0.01;
    nlp::MotionProblem grid = seated::problem(h, s);
    nlp::MotionProblem p = seated::problem(h, s);
    p.set_evaluation("contact_placement_band", nlp::Evaluation::Interval);
    int exact = -1, band = -1;
    for (std::size_t t = 0; t < p.terms().size(); ++t) {
      if (p.terms()[t]->name() == "contact_placement") exact = static_cast<int>(t);
      if (p.terms()[t]->name() == "contact_placement_band") band = static_cast<int>(t);
    }
    ASSERT_GE(exact, 0);
    ASSERT_GE(band, 0);
    auto count = [](nlp::MotionProblem& m, int term, bool on_pieces) {
      int n = 0;
      for (const auto& ri : m.row_info()) n += ri.term == term && (ri.piece >= 0) == on_pieces;
      return n;
    };
    const int spans = static_cast<int>(p.knots().spans().size()), dim = p.terms()[band]->dim();
    ASSERT_EQ(spans, 2);
    EXPECT_EQ(count(p, exact, false), count(grid, exact, false));
    EXPECT_EQ(count(p, exact, false), spans * dim);  // the middle node of each span
    EXPECT_EQ(count(grid, band, false), 2 * spans * dim);
    EXPECT_EQ(count(p, band, false), 0);
    EXPECT_EQ(count(p, band, true), dim * (nlp::kIntervalOrder + 1) * static_cast<int>(p.pieces().size()));

    const Eigen::VectorXd x = seated::perturbed_sitting(h, p, 0.05);
    test::check_derivatives(p, x, 2e-6);

    // Enclosure: on each piece, every residual between its smallest and largest Bernstein coefficient.
    Eigen::VectorXd g;
    p.constraints(x, g);
    const auto tr = p.interval_truncation(x);
    std::vector<Eigen::VectorXd> lo(p.pieces().size(), Eigen::VectorXd::Constant(dim, 1e300)),
        hi(p.pieces().size(), Eigen::VectorXd::Constant(dim, -1e300));
    const auto& rows = p.row_info();
    for (std::size_t k = 0; k < rows.size(); ++k)
      if (rows[k].term == band && rows[k].piece >= 0) {
        lo[rows[k].piece][rows[k].row] = std::min(lo[rows[k].piece][rows[k].row], g[static_cast<Eigen::Index>(k)]);
        hi[rows[k].piece][rows[k].row] = std::max(hi[rows[k].piece][rows[k].row], g[static_cast<Eigen::Index>(k)]);
      }
    double largest = 0.0;
    for (std::size_t pc = 0; pc < p.pieces().size(); ++pc) {
      const double e = tr[pc].term_error[band];
      EXPECT_LE(e, tr[pc].error);
      for (int k = 0; k <= 50; ++k) {
        const auto pv = p.evaluate_at(x, p.pieces()[pc].at(-1.0 + k / 25.0));
        ASSERT_TRUE(pv.ok) << pv.message;
        for (int r = 0; r < dim; ++r) {
          EXPECT_GE(pv.terms[band][r], lo[pc][r] - e - 1e-12) << "piece " << pc << " row " << r;
          EXPECT_LE(pv.terms[band][r], hi[pc][r] + e + 1e-12) << "piece " << pc << " row " << r;
          largest = std::max(largest, std::abs(pv.terms[band][r]));
        }
      }
    }
    EXPECT_GT(largest, 1e-3);  // the perturbation moves the contacts: the check is not on zeros
    std::printf("%s: largest residual %.3e, band truncation %.3e\n", name(poly), largest, tr[0].term_error[band]);

    // Per-term tolerances: only the band's zero tolerance splits every piece; a huge one splits none.
    nlp::RefineOptions ro;
    ro.truncation_tolerance = 1e300;
    ro.term_truncation_tolerance["contact_placement_band"] = 1e300;
    EXPECT_EQ(p.refine_intervals(x, ro.truncation()), 0);
    ro.term_truncation_tolerance["contact_placement_band"] = 0.0;
    EXPECT_EQ(ro.truncation_for("contact_placement_band"), 0.0);
    EXPECT_EQ(ro.truncation_for("friction"), 1e300);
    const int before = static_cast<int>(p.pieces().size());
    EXPECT_EQ(p.refine_intervals(x, ro.truncation()), before);
    EXPECT_EQ(static_cast<int>(p.pieces().size()), 2 * before);
    // Focus: a band margin at the band's width puts pieces on every span; negative margins on none.
    ro.focus_margin = -1.0;
    ro.term_focus_margin["contact_placement_band"] = 0.01;
    EXPECT_EQ(p.near_active_spans(x, ro.focus()).size(), static_cast<std::size_t>(spans));
    ro.term_focus_margin["contact_placement_band"] = -1.0;
    EXPECT_TRUE(p.near_active_spans(x, ro.focus()).empty());
  }
}
