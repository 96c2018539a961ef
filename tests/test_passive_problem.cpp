// Passive joint moments and held torques in a motion problem (nlp/sample_pipeline.hpp, sample_hessian.hpp,
// interval_rows.hpp, Phase::hold_torques): the identities Γ_with = Γ_without − τ_p on actuated joints and
// "a constant-torque joint with a passive moment equals one whose target moves by τ_p", the Jacobian and
// gradient against central differences, the exact Hessian against differences of the exact gradient, the
// Taylor pieces against the samples, and the held rows.
#include <mcmotion/human/passive_moments.hpp>

#include "nlp_checks.hpp"
#include "nlp_fixtures.hpp"

using namespace mcmotion;

namespace {
using test::humanoid;
using test::humanoid_settings;

/// Moments that are large in the seated range (their limits moved next to the sitting posture), so that
/// their values, slopes and curvatures all show in the checks; plus the published ones elsewhere.
PassiveTorques strong_moments(const Model& m, const Eigen::VectorXd& q) {
  std::vector<PassiveCoordinateMoment> pm;
  for (const char* c : {"l_hip_flexion", "r_ankle_dorsiflexion", "l_knee", "r_knee", "lumbar_flexion"}) {
    PassiveCoordinateMoment e = human::published_passive_moment(c, 0.3);
    const double qs = e.sign * q[m.idx_v(c)];
    e.theta_upper = qs + 0.15;  // a few N·m at the posture, with slope and curvature
    e.theta_lower = qs - 0.25;
    e.k2 = std::min(e.k2, 12.0);
    e.k4 = std::max(e.k4, -12.0);
    pm.push_back(e);
  }
  pm.push_back(human::published_passive_moment("r_hip_abduction"));
  return PassiveTorques(m, pm);
}

nlp::MotionProblem problem_with(const PassiveTorques* passive, Eigen::VectorXd& x, int threads = 1) {
  const human::HumanModel& h = humanoid();
  nlp::MotionProblem p = seated::problem(h, humanoid_settings(threads));
  if (passive) p.set_passive_torques(*passive);
  x = seated::perturbed_sitting(h, p);
  return p;
}
}  // namespace

TEST(PassiveProblem, ActuatedJointsLoseExactlyThePassiveMomentAndStimulatedOnesKeepTheirTarget) {
  const human::HumanModel& h = humanoid();
  const PassiveTorques passive = strong_moments(h.model, h.sitting);
  Eigen::VectorXd x;
  nlp::MotionProblem with = problem_with(&passive, x), without = problem_with(nullptr, x);
  for (double s : {0.0, 0.37, 1.0}) {
    const nlp::PointValues a = with.evaluate_at(x, s), b = without.evaluate_at(x, s);
    ASSERT_TRUE(a.ok && b.ok) << a.message << b.message;
    const Eigen::VectorXd tp = passive.torques(a.q, a.v);
    EXPECT_GT(tp.cwiseAbs().maxCoeff(), 1.0) << "the moments should be felt at the posture";
    // Knees: constant-torque rows at −10 N·m in both problems (their passive moment changes the forces).
    for (const char* k : {"l_knee", "r_knee"}) EXPECT_NEAR(a.tau[h.model.idx_v(k)], -10.0, 1e-9);
    // The same forces as a problem without passive moments whose knee targets move by τ_p (eq. 7 with
    // Γ_e = Γ_FES + τ_p), and on every actuated joint Γ = that problem's Γ − τ_p.
    const ForceDistribution fd(h.model, seated::contacts(h), {"l_knee", "r_knee"});
    ForceDistributionData out(fd);
    Data d(h.model);
    Eigen::VectorXd targets(2);
    targets << -10.0 + tp[h.model.idx_v("l_knee")], -10.0 + tp[h.model.idx_v("r_knee")];
    ASSERT_TRUE(fd.compute(h.model, d, a.q, a.v, a.a, with.phase(0).beta_at(x, s), targets, out));
    for (std::size_t i = 0; i < a.forces.size(); ++i) EXPECT_LT((a.forces[i] - out.forces[i]).norm(), 1e-8);
    for (int k = 6; k < h.model.nv(); ++k)
      if (k != h.model.idx_v("l_knee") && k != h.model.idx_v("r_knee"))
        EXPECT_NEAR(a.tau[k], out.tau[k] - tp[k], 1e-8) << h.model.coordinate_name(k);
    EXPECT_GT((a.tau - b.tau).cwiseAbs().maxCoeff(), 0.5);
  }
}

TEST(PassiveProblem, JacobianAndGradientMatchCentralDifferences) {
  const PassiveTorques passive = strong_moments(humanoid().model, humanoid().sitting);
  Eigen::VectorXd x;
  nlp::MotionProblem p = problem_with(&passive, x);
  test::check_derivatives(p, x, 2e-6);
  // With the hands' resultant-force integrand as well (the peak-force study's objective, in BW²).
  p.add_integrand(std::make_shared<nlp::ContactResultantSquaredIntegrand>(
      p.distribution(), std::vector<std::string>{"l_hand", "r_hand"}, 2.0, 700.0));
  test::check_derivatives(p, x, 2e-6);
}

TEST(PassiveProblem, HandResultantIntegrandIsTheSquaredResultantInBodyWeights) {
  Eigen::VectorXd x;
  nlp::MotionProblem p = problem_with(nullptr, x);
  const nlp::ContactResultantSquaredIntegrand term(p.distribution(), {"l_hand", "r_hand"}, 1.0, 700.0);
  const nlp::PointValues v = p.evaluate_at(x, 0.4);
  ASSERT_TRUE(v.ok);
  double expected = 0.0;
  for (const char* hand : {"l_hand", "r_hand"})
    for (int c = 0; c < p.distribution().n_contacts(); ++c)
      if (p.distribution().contacts()[c].name == hand)
        expected += (p.distribution().resultant(v.world_forces, c) / 700.0).squaredNorm();
  const human::HumanModel& h = humanoid();
  Data d(h.model);
  ForceDistributionData out(p.distribution());
  ASSERT_TRUE(p.distribution().compute(h.model, d, v.q, v.v, v.a, p.phase(0).beta_at(x, 0.4),
                                       Eigen::Vector2d(-10.0, -10.0), out));
  const nlp::SampleView<double> view{h.model, d, p.distribution(), out, v.q, v.v, v.a, 0.4, -1, false, false};
  EXPECT_NEAR(term.calc(view), expected, 1e-12 * expected);
  EXPECT_GT(expected, 0.01);
  EXPECT_THROW(nlp::ContactResultantSquaredIntegrand(p.distribution(), {"l_handd"}, 1.0, 700.0),
               std::invalid_argument);
  EXPECT_THROW(nlp::ContactResultantSquaredIntegrand(p.distribution(), {"l_hand"}, 1.0, 0.0), std::invalid_argument);
}

TEST(PassiveProblem, ExactHessianMatchesDifferencesOfTheExactGradient) {
  const PassiveTorques passive = strong_moments(humanoid().model, humanoid().sitting);
  Eigen::VectorXd x;
  nlp::MotionProblem p = problem_with(&passive, x);
  std::srand(17);
  const Eigen::VectorXd lambda = Eigen::VectorXd::Random(p.n_constraints());
  EXPECT_LT(test::hessian_error(p, x, 0.8, lambda), 2e-5);
  // With a held row as well (its Γ is read like the torque-limit rows).
  nlp::MotionProblem held = problem_with(&passive, x);
  held.phase(0).hold_torques({"l_hip_rotation"}, Eigen::VectorXd::Constant(1, 0.3));
  std::srand(19);
  EXPECT_LT(test::hessian_error(held, x, 0.8, Eigen::VectorXd::Random(held.n_constraints())), 2e-5);
  // Without the passive part of the curvature the same check fails: the test can see it.
  nlp::MotionProblem q = problem_with(nullptr, x);
  Eigen::VectorXd h1, h2;
  p.lagrangian_hessian(x, 0.8, lambda, h1);
  q.lagrangian_hessian(x, 0.8, lambda, h2);
  EXPECT_GT((h1 - h2).cwiseAbs().maxCoeff(), 1e-3);
}

TEST(PassiveProblem, OneAndTwoThreadsGiveTheSameBits) {
  const PassiveTorques passive = strong_moments(humanoid().model, humanoid().sitting);
  Eigen::VectorXd x;
  nlp::MotionProblem p1 = problem_with(&passive, x, 1), p2 = problem_with(&passive, x, 2);
  Eigen::VectorXd g1, g2, h1, h2;
  p1.constraints(x, g1);
  p2.constraints(x, g2);
  EXPECT_TRUE(g1 == g2);
  const Eigen::VectorXd lambda = Eigen::VectorXd::Ones(p1.n_constraints());
  p1.lagrangian_hessian(x, 1.0, lambda, h1);
  p2.lagrangian_hessian(x, 1.0, lambda, h2);
  EXPECT_TRUE(h1 == h2);
}

TEST(PassiveProblem, TaylorPiecesCarryThePassiveMomentsLikeTheSamples) {
  const PassiveTorques passive = strong_moments(humanoid().model, humanoid().sitting);
  Eigen::VectorXd x;
  nlp::MotionProblem p = problem_with(&passive, x);
  p.set_evaluation("torque_limit", nlp::Evaluation::Interval);
  test::check_derivatives(p, x, 5e-6);
  // A piece's rows are polynomials of the torques: where they are evaluated at a sample's time they
  // equal the sample's torques (within the truncation of the series).
  // The pieces' largest difference from the samples' values (their truncation) is that of the problem
  // without passive moments to a fraction of the moments: a piece that missed τ_p would be off by the
  // moments themselves (several N·m here).
  auto worst = [&](nlp::MotionProblem& q) {
    double w = 0.0;
    for (const auto& t : q.interval_truncation(x)) w = std::max(w, t.error);
    return w;
  };
  nlp::MotionProblem q = problem_with(nullptr, x);
  q.set_evaluation("torque_limit", nlp::Evaluation::Interval);
  const double with = worst(p), without = worst(q);
  EXPECT_LT(std::abs(with - without), 0.1) << with << " vs " << without;
}

TEST(PassiveProblem, HeldTorquesAreRowsOfTheProblemAndLeaveTheCostAndLimits) {
  const human::HumanModel& h = humanoid();
  nlp::PaperProblemSettings s = humanoid_settings();
  nlp::MotionProblem p(h.model, seated::contacts(h), {"l_knee", "r_knee"}, Eigen::Vector2d(-10.0, -10.0), s);
  p.phase(0).hold_torques({"l_hip_rotation", "r_hip_rotation"}, Eigen::Vector2d(0.0, 0.5), 0.0);
  nlp::add_paper_terms(p, s);
  const auto groups = p.rows_per_group();
  ASSERT_TRUE(groups.count("held_torque"));
  EXPECT_EQ(groups.at("held_torque"), 2 * p.phase(0).n_samples());
  const auto unact = p.phase(0).unactuated_coordinates();
  EXPECT_EQ(unact.size(), 6u + 2u + 2u);
  const Eigen::VectorXd x = seated::perturbed_sitting(h, p);
  Eigen::VectorXd g, lo, hi;
  p.constraints(x, g);
  p.constraint_bounds(lo, hi);
  const nlp::PointValues v = p.evaluate_at(x, 0.0);
  int found = 0;
  const auto& info = p.phase(0).row_info();
  for (std::size_t r = 0; r < info.size(); ++r)
    if (p.phase(0).terms()[info[r].term]->name() == "held_torque" && info[r].sample == 0) {
      const int k = h.model.idx_v(info[r].row == 0 ? "l_hip_rotation" : "r_hip_rotation");
      EXPECT_EQ(g[static_cast<Eigen::Index>(r)], v.tau[k]);
      EXPECT_EQ(lo[static_cast<Eigen::Index>(r)], info[r].row == 0 ? 0.0 : 0.5);
      EXPECT_EQ(hi[static_cast<Eigen::Index>(r)], lo[static_cast<Eigen::Index>(r)]);
      ++found;
    }
  EXPECT_EQ(found, 2);
  test::check_derivatives(p, x, 2e-6);
  // The torque cost and limits skip them (and every row of the distribution).
  for (const auto& t : p.phase(0).terms())
    if (t->name() == "torque_limit")
      for (int r = 0; r < t->dim(); ++r) EXPECT_EQ(t->row_label(r).find("hip_rotation"), std::string::npos);
  EXPECT_THROW(p.phase(0).hold_torques({"l_knee"}, Eigen::VectorXd::Zero(1)), std::invalid_argument);
  EXPECT_THROW(p.phase(0).hold_torques({"l_hip_rotation"}, Eigen::VectorXd::Zero(1)), std::invalid_argument);
  EXPECT_THROW(p.phase(0).hold_torques({"l_elbow"}, Eigen::VectorXd::Zero(2)), std::invalid_argument);
  EXPECT_THROW(p.phase(0).hold_torques({"l_elbow"}, Eigen::VectorXd::Zero(1), -1.0), std::invalid_argument);
}

