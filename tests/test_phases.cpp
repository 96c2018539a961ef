// Motions of several phases (motion_problem.hpp): one phase is the phase itself to the bit; the blocks of a
// motion are its phases'; the junction rows are the physical-time continuity of q, q̇, q̈ and β; first and
// second derivatives against finite differences for two and three phases; the time map; bad input.
#include <gtest/gtest.h>

#include <cstring>

#include "support/planar_phases.hpp"
#include "support/planar_transfer.hpp"
#include "nlp_checks.hpp"
#include "planar_phases_start.hpp"

using namespace mcmotion;

namespace {

bool same_bits(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}

/// A point of the transfer away from its initial guess (every variable moved by 1e-3 at most).
Eigen::VectorXd test_point(const planar_phases::Problem& pp) {
  return test::moved_start(pp, planar_phases::default_settings(),
                           [](int i, double) { return 1e-3 * std::sin(1.0 + 7.0 * i); });
}

Eigen::VectorXd test_multipliers(int m) {
  Eigen::VectorXd l(m);
  for (int i = 0; i < m; ++i) l[i] = 0.3 * std::cos(0.7 * i + 0.2);
  return l;
}

}  // namespace

TEST(Phases, OnePhaseProblemIsItsPhaseToTheBit) {
  // The one-phase constructor and a Phase built alike: every value, structure and key equal, bit for bit.
  const Model m = planar_phases::model();
  const auto c = planar_phases::contacts(m);
  const auto st = planar_phases::default_settings();
  const std::vector<Contact> contacts{c.seat_a, c.foot, c.hand};
  nlp::MotionProblem mp(m, contacts, planar_phases::constant_torque(), planar_phases::targets(20.0), st);
  nlp::Phase ph(m, contacts, planar_phases::constant_torque(), planar_phases::targets(20.0), st);
  nlp::add_paper_terms(mp, st);
  nlp::add_paper_terms(ph, st);
  ASSERT_EQ(mp.n_phases(), 1);
  ASSERT_EQ(mp.n_variables(), ph.n_variables());
  Eigen::VectorXd lo, hi;
  ph.variable_bounds(lo, hi);
  Eigen::VectorXd x = 0.5 * (lo.cwiseMax(-1.0) + hi.cwiseMin(1.0));
  x[ph.duration_index()] = 1.1;
  const Eigen::VectorXd lambda = test_multipliers(ph.n_constraints());
  Eigen::VectorXd a, b;
  EXPECT_EQ(mp.cost(x), ph.cost(x));
  mp.cost_gradient(x, a), ph.cost_gradient(x, b);
  EXPECT_TRUE(same_bits(a, b));
  mp.constraints(x, a), ph.constraints(x, b);
  EXPECT_TRUE(same_bits(a, b));
  mp.constraint_jacobian(x, a), ph.constraint_jacobian(x, b);
  EXPECT_TRUE(same_bits(a, b));
  mp.lagrangian_hessian(x, 0.7, lambda, a), ph.lagrangian_hessian(x, 0.7, lambda, b);
  EXPECT_TRUE(same_bits(a, b));
  mp.constraint_bounds(a, lo), ph.constraint_bounds(b, hi);
  EXPECT_TRUE(same_bits(a, b));
  std::vector<int> r1, c1, r2, c2;
  mp.jacobian_structure(r1, c1), ph.jacobian_structure(r2, c2);
  EXPECT_EQ(r1, r2);
  EXPECT_EQ(c1, c2);
  mp.hessian_structure(r1, c1), ph.hessian_structure(r2, c2);
  EXPECT_EQ(r1, r2);
  EXPECT_EQ(c1, c2);
  EXPECT_EQ(mp.row_keys(), ph.row_keys());
  EXPECT_EQ(mp.rows_per_group(), ph.rows_per_group());
}

TEST(Phases, EachBlockOfAMotionIsItsPhase) {
  planar_phases::Problem pp = planar_phases::problem(20.0, planar_phases::default_settings());
  nlp::MotionProblem& p = *pp.problem;
  ASSERT_EQ(p.n_phases(), 3);
  const Eigen::VectorXd x = test_point(pp);
  Eigen::VectorXd g, grad, J;
  p.constraints(x, g);
  p.cost_gradient(x, grad);
  double f = 0;
  int nnz = 0;
  for (int k = 0; k < 3; ++k) {
    nlp::Phase& ph = p.phase(k);
    const Eigen::VectorXd xk = p.phase_variables(x, k);
    EXPECT_EQ(p.phase_column(k + 1) - p.phase_column(k), ph.n_variables());
    Eigen::VectorXd gk, gradk;
    ph.constraints(xk, gk);
    ph.cost_gradient(xk, gradk);
    const auto rows = p.phase_rows(k);
    EXPECT_TRUE(same_bits(g.segment(rows.first, rows.second), gk)) << "phase " << k;
    EXPECT_TRUE(same_bits(grad.segment(p.phase_column(k), ph.n_variables()), gradk)) << "phase " << k;
    f = k == 0 ? ph.cost(xk) : f + ph.cost(xk);
    nnz += ph.jacobian_nnz();
  }
  EXPECT_EQ(p.cost(x), f);
  // The junction rows: 3 orders x 7 coordinates + β rows of the shared contacts (foot and hand) per junction.
  const int beta_rows = 2 * 2;
  EXPECT_EQ(static_cast<int>(p.junction_rows().size()), 2 * 3 * 7 + beta_rows);
  EXPECT_EQ(p.n_constraints(), p.phase_rows(2).first + p.phase_rows(2).second + 2 * 3 * 7 + beta_rows);
  EXPECT_GT(p.jacobian_nnz(), nnz);
  const auto keys = p.row_keys();
  EXPECT_EQ(keys.front().rfind("phase 0 | ", 0), 0u) << keys.front();
  EXPECT_EQ(keys.back(), "junction 1 | beta | hand");
  const auto groups = p.rows_per_group();
  EXPECT_EQ(groups.at("junction acceleration"), 2 * 7);
  EXPECT_EQ(groups.at("junction beta"), beta_rows);
  EXPECT_EQ(groups.at("release"), 2);          // seat A's x and z at the end of phase 0
  EXPECT_EQ(groups.at("touch_down"), 2);       // seat B on its placement at the start of phase 2
  EXPECT_EQ(groups.at("touch_down_load"), 2);  // and unloaded
  EXPECT_EQ(groups.at("junction_placement"), 3 * 2 + 2 * 2);
  // Cost parts are keyed by phase and sum to the cost.
  double parts = 0;
  for (const auto& [name, v] : p.cost_parts()) {
    EXPECT_EQ(name.rfind("phase ", 0), 0u) << name;
    parts += v;
  }
  EXPECT_NEAR(parts, p.cost(x), 1e-12 * std::abs(p.cost(x)));
}

TEST(Phases, JunctionRowsAreContinuityInPhysicalTime) {
  // position = q_k(1) − q_{k+1}(0); velocity = T_k T_{k+1} (q̇_k(1) − q̇_{k+1}(0));
  // acceleration = T_k² T_{k+1}² (q̈_k(1) − q̈_{k+1}(0)); β = β^k(1) − β^{k+1}(0): from the trajectories.
  planar_phases::Problem pp = planar_phases::problem(20.0, planar_phases::default_settings());
  nlp::MotionProblem& p = *pp.problem;
  const Eigen::VectorXd x = test_point(pp);
  Eigen::VectorXd g;
  p.constraints(x, g);
  const int j0 = p.n_constraints() - static_cast<int>(p.junction_rows().size());
  int row = j0;
  for (int k = 0; k < 2; ++k) {
    const Eigen::VectorXd xa = p.phase_variables(x, k), xb = p.phase_variables(x, k + 1);
    const double Ta = p.phase(k).duration(xa), Tb = p.phase(k + 1).duration(xb);
    const auto a = p.phase(k).evaluate_at(xa, 1.0), b = p.phase(k + 1).evaluate_at(xb, 0.0);
    const Eigen::VectorXd expected[3] = {a.q - b.q, Ta * Tb * (a.v - b.v), Ta * Ta * Tb * Tb * (a.a - b.a)};
    for (int o = 0; o < 3; ++o)
      for (int j = 0; j < 7; ++j, ++row)
        EXPECT_NEAR(g[row], expected[o][j], 1e-9 * std::max(1.0, std::abs(expected[o][j])))
            << "junction " << k << " order " << o << " coordinate " << j;
    for (const char* name : {"foot", "hand"}) {
      int ca = 0, cb = 0;
      while (p.phase(k).contacts()[ca].name != name) ++ca;
      while (p.phase(k + 1).contacts()[cb].name != name) ++cb;
      EXPECT_NEAR(g[row++], p.phase(k).beta_at(xa, 1.0)[ca] - p.phase(k + 1).beta_at(xb, 0.0)[cb], 1e-12);
    }
  }
  EXPECT_EQ(row, p.n_constraints());
}

TEST(Phases, FirstDerivativesMatchFiniteDifferencesWithTwoAndThreePhases) {
  for (int phases : {2, 3}) {
    planar_phases::Problem pp = planar_phases::problem(20.0, planar_phases::default_settings(), phases);
    nlp::MotionProblem& p = *pp.problem;
    const auto e = test::first_order_errors(p, test_point(pp));
    // Central differences with h = 1e-6: their truncation on the steepest rows (smooth friction cones at
    // small forces) is ~1e-5 relative; the junction and event rows are polynomials, exact to rounding.
    EXPECT_LT(e.jacobian, 1e-4) << phases << " phases, worst row " << p.row_keys()[e.worst_row];
    EXPECT_LT(e.gradient, 1e-6) << phases << " phases";
    EXPECT_LT(e.outside, 1e-7) << phases << " phases";
  }
}

TEST(Phases, JunctionAndEventRowsHaveExactFirstDerivatives) {
  planar_phases::Problem pp = planar_phases::problem(20.0, planar_phases::default_settings());
  nlp::MotionProblem& p = *pp.problem;
  const Eigen::VectorXd x = test_point(pp);
  const Eigen::MatrixXd J = test::dense_jacobian(p, x);
  const Eigen::MatrixXd fd = test::finite_differences(p, x).jacobian;
  const auto keys = p.row_keys();
  double worst = 0;
  std::string where;
  for (int i = 0; i < p.n_constraints(); ++i) {
    const std::string& key = keys[i];
    const bool junction_or_event = key.rfind("junction", 0) == 0 || key.find("release") != std::string::npos ||
                                   key.find("touch_down") != std::string::npos ||
                                   key.find("junction_placement") != std::string::npos;
    if (!junction_or_event) continue;
    for (int k = 0; k < p.n_variables(); ++k) {
      const double e = std::abs(fd(i, k) - J(i, k)) / std::max(1.0, std::abs(J(i, k)));
      if (e > worst) worst = e, where = key;
    }
  }
  EXPECT_LT(worst, 1e-7) << where;
}

TEST(Phases, HessianMatchesFiniteDifferencesWithTwoAndThreePhases) {
  for (int phases : {2, 3}) {
    planar_phases::Problem pp = planar_phases::problem(20.0, planar_phases::default_settings(), phases);
    nlp::MotionProblem& p = *pp.problem;
    const Eigen::VectorXd x = test_point(pp);
    EXPECT_EQ(p.exact_hessian_unavailable(x), "");
    // The smooth friction cones of nearly unloaded points (the hand here) have third derivatives of order
    // 1/δ²: central differences of the gradient err by O(h²) there. An exact Hessian makes the error fall
    // 16-fold when h falls 4-fold; a wrong entry would leave it where it is.
    const Eigen::VectorXd lambda = test_multipliers(p.n_constraints());
    const double coarse = test::hessian_error(p, x, 0.7, lambda, 1e-5);
    const double fine = test::hessian_error(p, x, 0.7, lambda, 2.5e-6);
    EXPECT_LT(fine, 5e-3) << phases << " phases";
    if (fine > 1e-7) {
      EXPECT_GT(coarse / fine, 10.0) << phases << " phases: " << coarse << " then " << fine;
    }
  }
}

TEST(Phases, JunctionHessianAloneIsExact) {
  // Only the junction rows' multipliers nonzero and σ = 0: the Hessian is theirs alone (bilinear and
  // quadratic in T), which differences of J reproduce to rounding.
  planar_phases::Problem pp = planar_phases::problem(20.0, planar_phases::default_settings());
  nlp::MotionProblem& p = *pp.problem;
  const Eigen::VectorXd x = test_point(pp);
  Eigen::VectorXd lambda = Eigen::VectorXd::Zero(p.n_constraints());
  const int nj = static_cast<int>(p.junction_rows().size());
  lambda.tail(nj) = test_multipliers(nj);
  EXPECT_LT(test::hessian_error(p, x, 0.0, lambda), 1e-8);
  const Eigen::MatrixXd H = test::dense_hessian(p, x, 0.0, lambda);
  EXPECT_GT(H.cwiseAbs().maxCoeff(), 1e-3);  // there is curvature to check
}

TEST(Phases, TimeMapLocatesEveryTime) {
  const nlp::TimeMap tm({0.5, 1.0, 0.25});
  EXPECT_DOUBLE_EQ(tm.duration(), 1.75);
  EXPECT_EQ(tm.locate(0.0).phase, 0);
  EXPECT_EQ(tm.locate(0.25).phase, 0);
  EXPECT_DOUBLE_EQ(tm.locate(0.25).s, 0.5);
  EXPECT_EQ(tm.locate(0.5).phase, 1);  // a junction belongs to the later phase
  EXPECT_DOUBLE_EQ(tm.locate(0.5).s, 0.0);
  EXPECT_EQ(tm.locate(1.75).phase, 2);
  EXPECT_DOUBLE_EQ(tm.locate(1.75).s, 1.0);
  EXPECT_DOUBLE_EQ(tm.time(1, 0.5), 1.0);
  EXPECT_THROW(tm.locate(1.8), std::invalid_argument);
  EXPECT_THROW(tm.locate(std::nan("")), std::invalid_argument);
  EXPECT_THROW(nlp::TimeMap({0.5, 0.0}), std::invalid_argument);
  EXPECT_THROW(nlp::TimeMap({}), std::invalid_argument);
}

TEST(Phases, MotionStateAtAnyTimeComesFromItsPhase) {
  planar_phases::Problem pp = planar_phases::problem(20.0, planar_phases::default_settings());
  nlp::MotionProblem& p = *pp.problem;
  const Eigen::VectorXd x = test_point(pp);
  const nlp::TimeMap tm = p.time_map(x);
  EXPECT_NEAR(p.duration(x), tm.duration(), 1e-15);
  const double t = tm.start(1) + 0.3 * tm.phase_duration(1);
  const auto v = p.evaluate_at_time(x, t);
  const auto w = p.phase(1).evaluate_at(p.phase_variables(x, 1), 0.3);
  EXPECT_LT((v.q - w.q).norm(), 1e-12);
  EXPECT_THROW(p.contacts(), std::logic_error);  // per phase in a motion of several
}

namespace {
template <typename F>
std::string invalid_argument_of(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no std::invalid_argument)";
}
bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }
}  // namespace

TEST(Phases, BadInputNamesThePhaseAndTheField) {
  const Model m = planar_phases::model();
  const auto c = planar_phases::contacts(m);
  const auto st = planar_phases::default_settings();
  const auto ct = planar_phases::constant_torque();
  const Eigen::VectorXd tg = planar_phases::targets(20.0);
  auto first = [&] {
    return std::make_unique<nlp::MotionProblem>(m, std::vector<Contact>{c.seat_a, c.foot, c.hand}, ct, tg, st);
  };
  // A constant-torque knee without the foot: not in a closed chain with that phase's contacts.
  std::string e = invalid_argument_of([&] { first()->add_phase({}, m, {c.hand}, ct, tg, st); });
  EXPECT_TRUE(contains(e, "phase 1") && contains(e, "knee") && contains(e, "closed kinematic chain")) << e;
  // Duration bounds empty or non-positive.
  for (auto bounds : {std::pair<double, double>{0.0, 1.0}, {-1.0, 1.0}, {2.0, 1.0}, {std::nan(""), 1.0}}) {
    auto bad = st;
    bad.duration_min = bounds.first;
    bad.duration_max = bounds.second;
    e = invalid_argument_of([&] { first()->add_phase({}, m, {c.foot, c.hand}, ct, tg, bad); });
    EXPECT_TRUE(contains(e, "phase 1") && contains(e, "duration_min") && contains(e, "duration_max")) << e;
  }
  e = invalid_argument_of([&] { first()->set_total_duration_bounds(3.0, 1.0); });
  EXPECT_TRUE(contains(e, "total duration")) << e;
  e = invalid_argument_of([&] { first()->set_total_duration_bounds(0.0, 0.01); });  // below the phase's minimum
  EXPECT_TRUE(contains(e, "total duration")) << e;
  // Phases built on different models: another mass (same coordinates), or another number of coordinates.
  {
    const Model heavier = planar_phases::model(45.0);
    const auto ch = planar_phases::contacts(heavier);
    e = invalid_argument_of([&] { first()->add_phase({}, heavier, {ch.foot, ch.hand}, ct, tg, st); });
    EXPECT_TRUE(contains(e, "phase 1") && contains(e, "one model")) << e;
    const Model arm = planar::model();  // three coordinates
    Contact tip = make_contact(arm, "tip", "tip", {ContactPoint{}}, SE3::Identity(), OrientationMatch::None);
    e = invalid_argument_of([&] { first()->add_phase({}, arm, {tip}, {"joint2"}, Eigen::VectorXd::Zero(1), st); });
    EXPECT_TRUE(contains(e, "phase 1") && contains(e, "different sizes")) << e;
  }
  // An event naming a contact that does not end or start at the junction.
  nlp::Junction j;
  j.release = {"foot"};  // goes on in the next phase
  e = invalid_argument_of([&] { first()->add_phase(j, m, {c.foot, c.hand}, ct, tg, st); });
  EXPECT_TRUE(contains(e, "phase 1") && contains(e, "release 'foot'") && contains(e, "goes on")) << e;
  j.release = {"seat_b"};  // not a contact of phase 0
  e = invalid_argument_of([&] { first()->add_phase(j, m, {c.foot, c.hand}, ct, tg, st); });
  EXPECT_TRUE(contains(e, "release 'seat_b'") && contains(e, "no such contact in phase 0")) << e;
  j.release = {};
  j.touch_down = {"hand"};  // already there before
  e = invalid_argument_of([&] { first()->add_phase(j, m, {c.foot, c.hand}, ct, tg, st); });
  EXPECT_TRUE(contains(e, "touch_down 'hand'") && contains(e, "already there")) << e;
  j.touch_down = {"seat_b"};  // not a contact of the new phase
  e = invalid_argument_of([&] { first()->add_phase(j, m, {c.foot, c.hand}, ct, tg, st); });
  EXPECT_TRUE(contains(e, "touch_down 'seat_b'") && contains(e, "no such contact in phase 1")) << e;
  j.touch_down = {};
  j.release_tolerance = -1.0;
  e = invalid_argument_of([&] { first()->add_phase(j, m, {c.foot, c.hand}, ct, tg, st); });
  EXPECT_TRUE(contains(e, "release_tolerance")) << e;
  // End conditions on both sides of a junction for the same derivative.
  {
    std::vector<CoordinateConditions> end(7), start(7);
    end[2].end = {std::nullopt, true, false};
    start[2].start = {std::nullopt, true, false};
    nlp::MotionProblem p(m, {c.seat_a, c.foot, c.hand}, ct, tg, st, end);
    e = invalid_argument_of([&] { p.add_phase({}, m, {c.foot, c.hand}, ct, tg, st, start); });
    EXPECT_TRUE(contains(e, "phase 1") && contains(e, "'pitch'") && contains(e, "velocity")) << e;
  }
  // Interval evaluation of a term whose rows change where a contact is unloaded.
  {
    planar_phases::Problem pp = planar_phases::problem(20.0, st);
    pp.problem->phase(0).set_evaluation("friction", nlp::Evaluation::Interval);
    e = invalid_argument_of([&] { pp.problem->n_constraints(); });
    EXPECT_TRUE(contains(e, "friction") && contains(e, "unloaded")) << e;
  }
}
