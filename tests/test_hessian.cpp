// The exact Hessian of the Lagrangian (nlp/sample_hessian.hpp, nlp/hessian_layout.hpp): against central
// differences of the exact gradient of the Lagrangian, its structure, thread independence, Ipopt's
// second-order derivative checker, the terms without second derivatives, and the solver with it.
#include <cstdio>
#include <fstream>
#include <mcmotion/algorithm/kinematics_derivatives.hpp>
#include <mcmotion/nlp/ipopt_solver.hpp>
#include <sstream>

#include "nlp_checks.hpp"
#include "nlp_fixtures.hpp"

using namespace mcmotion;

namespace {
using test::humanoid;
using test::humanoid_settings;
nlp::PaperProblemSettings planar_settings() { return test::small_settings(); }

/// The seated humanoid with every kind of term: placement (exact and band), friction, torque limits, seat
/// placement, centre of mass, both integrands, jerk and duration.
nlp::MotionProblem humanoid_problem(int threads, Eigen::VectorXd& x, int beta_control_points = 1) {
  const human::HumanModel& h = humanoid();
  nlp::PaperProblemSettings s = humanoid_settings(threads);
  s.beta_control_points = beta_control_points;
  nlp::MotionProblem p = seated::problem(h, s);
  p.add_constraint(
      std::make_shared<nlp::CenterOfMassConstraint>(Eigen::Vector3d(-1, -1, 0.3), Eigen::Vector3d(1, 1, 2)));
  p.add_constraint(std::make_shared<nlp::FramePlacementConstraint>(p.model(), "seat_start", "seat", SE3::Identity(),
                                                                   OrientationMatch::Yaw,
                                                                   nlp::FramePlacementConstraint::When::Start));
  std::vector<std::string> names;
  for (const auto& c : p.contacts()) names.push_back(c.name);
  p.add_integrand(std::make_shared<nlp::ContactForceSquaredIntegrand>(p.distribution(), names, 1e-4));
  p.add_integrand(std::make_shared<nlp::ContactResultantSquaredIntegrand>(p.distribution(),
                                                                          std::vector<std::string>{"l_hand", "r_hand"},
                                                                          0.3, 700.0));
  x = seated::perturbed_sitting(h, p);
  if (beta_control_points > 1)
    for (int c = 0; c < p.distribution().n_contacts(); ++c)
      for (int i = 0; i < beta_control_points; ++i) x[p.beta_index(c, i)] = 0.7 + 0.2 * c + 0.3 * i;
  return p;
}

/// The Hessian against central differences of the exact gradient, column by column; every FD nonzero within
/// the structure; the FD matrix symmetric.
void check_hessian(nlp::MotionProblem& p, const Eigen::VectorXd& x, double sigma, const Eigen::VectorXd& lambda,
                   double tol) {
  const Eigen::MatrixXd H = test::dense_hessian(p, x, sigma, lambda);
  std::vector<int> r, c;
  p.hessian_structure(r, c);
  const int n = p.n_variables();
  Eigen::MatrixXi structure = Eigen::MatrixXi::Zero(n, n);
  for (std::size_t e = 0; e < r.size(); ++e) structure(r[e], c[e]) = structure(c[e], r[e]) = 1;
  const Eigen::MatrixXd F = test::finite_difference_hessian(p, x, sigma, lambda, 1e-6);
  const double scale = std::max(1.0, F.cwiseAbs().maxCoeff());
  double outside = 0.0;
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < n; ++k)
      if (!structure(i, k)) outside = std::max(outside, std::abs(F(i, k)));
  const double err = (H - F).cwiseAbs().maxCoeff();
  Eigen::Index wi, wk;
  (H - F).cwiseAbs().maxCoeff(&wi, &wk);
  EXPECT_LT(err, tol * scale) << "worst at (" << wi << ", " << wk << "): exact " << H(wi, wk) << ", FD " << F(wi, wk)
                              << "; scale " << scale;
  EXPECT_LT(outside, 1e-7 * scale) << "a finite-difference nonzero lies outside the Hessian structure";
  EXPECT_LT((F - F.transpose()).cwiseAbs().maxCoeff(), 10 * tol * scale) << "FD Hessian not symmetric";
  EXPECT_GT(H.cwiseAbs().maxCoeff(), 0.0);
}

Eigen::VectorXd random_multipliers(int m, unsigned seed) {
  std::srand(seed);
  return Eigen::VectorXd::Random(m);
}

}  // namespace

TEST(ExactHessian, MatchesFiniteDifferencesOfTheGradientOnThePlanarExample) {
  Eigen::Vector3d qa, qb;
  nlp::MotionProblem p = planar::problem(2.0, planar_settings(), &qa, &qb);
  Eigen::VectorXd x = planar::initial_guess(p, qa, qb);
  x.head(x.size() - 1) += 0.05 * Eigen::VectorXd::Random(x.size() - 1);
  check_hessian(p, x, 1.0, Eigen::VectorXd::Zero(p.n_constraints()), 1e-6);  // the cost alone
  check_hessian(p, x, 0.7, random_multipliers(p.n_constraints(), 3), 1e-6);
}

TEST(ExactHessian, MatchesFiniteDifferencesOnTheHumanoidWithEveryTermType) {
  Eigen::VectorXd x;
  nlp::MotionProblem p = humanoid_problem(1, x);
  check_hessian(p, x, 0.5, random_multipliers(p.n_constraints(), 7), 1e-6);
}

TEST(ExactHessian, MatchesFiniteDifferencesWithTimeVaryingBeta) {
  Eigen::VectorXd x;
  nlp::MotionProblem p = humanoid_problem(1, x, 4);
  check_hessian(p, x, 1.0, random_multipliers(p.n_constraints(), 11), 1e-6);
}

TEST(ExactHessian, OneAndTwoThreadsGiveBitIdenticalValues) {
  Eigen::VectorXd x;
  nlp::MotionProblem p1 = humanoid_problem(1, x);
  nlp::MotionProblem p2 = humanoid_problem(2, x);
  const Eigen::VectorXd lambda = random_multipliers(p1.n_constraints(), 5);
  Eigen::VectorXd h1, h2;
  p1.lagrangian_hessian(x, 0.3, lambda, h1);
  p2.lagrangian_hessian(x, 0.3, lambda, h2);
  EXPECT_TRUE(h1 == h2);
  std::vector<int> r1, c1, r2, c2;
  p1.hessian_structure(r1, c1);
  p2.hessian_structure(r2, c2);
  EXPECT_EQ(r1, r2);
  EXPECT_EQ(c1, c2);
}

TEST(ExactHessian, IpoptSecondOrderDerivativeCheckerFindsNoError) {
  Eigen::Vector3d qa, qb;
  nlp::MotionProblem p = planar::problem(2.0, planar_settings(), &qa, &qb);
  nlp::SolverOptions o;
  o.hessian = nlp::HessianMode::Exact;
  const std::string log = testing::TempDir() + "/mcmotion_hessian_test.txt";
  o.string_options["derivative_test"] = "second-order";
  o.string_options["output_file"] = log;
  o.integer_options["file_print_level"] = 5;
  o.max_iterations = 0;
  Eigen::VectorXd x = planar::initial_guess(p, qa, qb);
  nlp::solve(p, x, o);
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_NE(ss.str().find("No errors detected by derivative checker"), std::string::npos) << ss.str().substr(0, 4000);
  std::remove(log.c_str());
}

namespace {
/// A term written against the virtual interface without a compute<Scalar> template.
class PlainTerm : public nlp::ConstraintTerm {
 public:
  std::string name() const override { return "plain_term"; }
  int dim() const override { return 1; }
  void bounds(Eigen::VectorXd& lo, Eigen::VectorXd& hi) const override {
    lo = Eigen::VectorXd::Constant(1, -1e3);
    hi = Eigen::VectorXd::Constant(1, 1e3);
  }
  void calc(const nlp::SampleView<double>& v, Eigen::Ref<Eigen::VectorXd> out) const override { out[0] = v.q[0]; }
  void calc(const nlp::SampleView<nlp::Jet>& v, Eigen::Ref<Eigen::Matrix<nlp::Jet, -1, 1>> out) const override {
    out[0] = v.q[0];
  }
  void calc(const nlp::SampleView<nlp::TaylorJet>& v,
            Eigen::Ref<Eigen::Matrix<nlp::TaylorJet, -1, 1>> out) const override {
    out[0] = v.q[0];
  }
};
/// A templated term that reads q̇, which the second-order pass does not provide.
class VelocityTerm : public nlp::ConstraintTermT<VelocityTerm> {
 public:
  std::string name() const override { return "velocity_term"; }
  int dim() const override { return 1; }
  void bounds(Eigen::VectorXd& lo, Eigen::VectorXd& hi) const override {
    lo = Eigen::VectorXd::Constant(1, -1e3);
    hi = Eigen::VectorXd::Constant(1, 1e3);
  }
  template <typename S, typename Out>
  void compute(const nlp::SampleView<S>& v, Out& out) const {
    out[0] = v.v[0] * v.v[0];
  }
};
}  // namespace

TEST(ExactHessian, TermsWithoutSecondDerivativesAreReportedByName) {
  Eigen::Vector3d qa, qb;
  for (int which = 0; which < 3; ++which) {
    nlp::MotionProblem p = planar::problem(2.0, planar_settings(), &qa, &qb);
    const Eigen::VectorXd x = planar::initial_guess(p, qa, qb);
    std::string name;
    if (which == 0) p.add_constraint(std::make_shared<PlainTerm>()), name = "plain_term";
    if (which == 1) p.add_constraint(std::make_shared<VelocityTerm>()), name = "velocity_term";
    if (which == 2) p.set_evaluation("friction", nlp::Evaluation::Interval), name = "interval";
    nlp::SolverOptions o;
    o.hessian = nlp::HessianMode::Exact;
    o.max_iterations = 3;
    try {
      nlp::solve(p, x, o);
      ADD_FAILURE() << "no error for " << name;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
    o.hessian = nlp::HessianMode::LimitedMemory;  // the first-order path still works
    EXPECT_EQ(nlp::solve(p, x, o).hessian, "limited-memory");
    o.hessian = nlp::HessianMode::Auto;  // the default falls back, and says why
    const nlp::SolveResult r = nlp::solve(p, x, o);
    EXPECT_EQ(r.profile.hessian_approximation, "limited-memory");
    EXPECT_NE(r.hessian.find(name), std::string::npos) << r.hessian;
  }
  nlp::MotionProblem p = planar::problem(2.0, planar_settings(), &qa, &qb);
  nlp::SolverOptions o;
  o.max_iterations = 3;
  const nlp::SolveResult r = nlp::solve(p, planar::initial_guess(p, qa, qb), o);  // Auto: exact here
  EXPECT_EQ(r.hessian, "exact");
  EXPECT_GT(r.profile.hessian.calls, 0);
}

TEST(ExactHessian, SecondOrderJointJacobiansFromTheTwistsEqualTheTaylorKinematics) {
  const Model& model = humanoid().model;
  Data data(model);
  Eigen::VectorXd q = humanoid().sitting;
  q += 0.3 * Eigen::VectorXd::Random(q.size());
  compute_joint_jacobians(model, data, q);
  using H = nlp::HessianJet;
  const ModelTpl<H> mh = model.cast<H>();
  DataTpl<H> reference(mh), seeded(mh);
  for (int outer : {-1, 0, 4, 9, 20, model.nv() - 1})
    for (int i0 : {0, 8, 24}) {
      std::array<int, nlp::kJetWidth> inner;
      Eigen::Matrix<H, Eigen::Dynamic, 1> qh = q.cast<H>();
      if (outer >= 0) qh[outer].c[1].a = 1.0;
      for (int e = 0; e < nlp::kJetWidth; ++e) {
        inner[e] = e == 5 ? -1 : (i0 + e) % model.nv();
        if (inner[e] >= 0) qh[inner[e]].c[0].v[e] = 1.0;
      }
      compute_joint_jacobians(mh, reference, qh);
      seed_joint_jacobians_second_order<nlp::kJetWidth>(model, data, outer, inner, seeded);
      double worst = 0.0;
      auto compare = [&](const H& a, const H& b) {
        for (int m = 0; m < 2; ++m) {
          worst = std::max(worst, std::abs(a.c[m].a - b.c[m].a));
          worst = std::max(worst, (a.c[m].v - b.c[m].v).cwiseAbs().maxCoeff());
        }
      };
      for (int b = 1; b < model.nbodies(); ++b)
        for (int r = 0; r < 3; ++r) {
          compare(reference.oMi[b].translation[r], seeded.oMi[b].translation[r]);
          for (int c = 0; c < 3; ++c) compare(reference.oMi[b].rotation(r, c), seeded.oMi[b].rotation(r, c));
        }
      for (int k = 0; k < model.nv(); ++k)
        for (int r = 0; r < 6; ++r) compare(reference.J(r, k), seeded.J(r, k));
      EXPECT_LT(worst, 1e-12) << "outer " << outer << ", inner from " << i0;
    }
  std::array<int, nlp::kJetWidth> bad;
  bad.fill(-1);
  EXPECT_THROW(seed_joint_jacobians_second_order<nlp::kJetWidth>(model, data, model.nv(), bad, seeded),
               std::invalid_argument);
}

TEST(ExactHessian, PlanarExampleConvergesToTheSameOptimumAsWithLimitedMemory) {
  Eigen::Vector3d qa, qb;
  nlp::MotionProblem p = planar::problem(2.0, planar_settings(), &qa, &qb);
  const Eigen::VectorXd x0 = planar::initial_guess(p, qa, qb);
  nlp::SolverOptions o;
  o.max_iterations = 1000;
  const nlp::SolveResult lm = nlp::solve(p, x0, o);
  o.hessian = nlp::HessianMode::Exact;
  const nlp::SolveResult ex = nlp::solve(p, x0, o);
  EXPECT_EQ(ex.status, "converged");
  EXPECT_EQ(lm.status, "converged");
  EXPECT_LE(ex.iterations, lm.iterations);
  EXPECT_NEAR(ex.cost, lm.cost, 1e-6 * std::abs(lm.cost));
  EXPECT_GT(ex.profile.hessian.calls, 0);
  EXPECT_EQ(ex.profile.hessian_nonzeros, p.hessian_nnz());
  EXPECT_LT(ex.max_violation, 1e-6);
}
