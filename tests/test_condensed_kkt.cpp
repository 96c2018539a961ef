// The condensed KKT solver (nlp/condensed_kkt.hpp, nlp/ipopt_condensed_solver.hpp): against the whole
// augmented system assembled dense (its solution by LU, its inertia by an eigen-decomposition) on random
// instances, indefinite ones included; a zero pivot reported singular; bad sizes refused; and inside Ipopt
// the planar lift solved with it and with MUMPS to the same optimum, bit-identical when repeated after
// different allocations.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <cstdio>
#include <memory>
#include <mcmotion/nlp/condensed_kkt.hpp>
#include <mcmotion/nlp/ipopt_solver.hpp>
#include <random>
#include <vector>

#include "support/planar_phases.hpp"

using namespace mcmotion;
using nlp::CondensedKkt;
using nlp::KktStatus;
using nlp::TripletPattern;

namespace {

/// A random sparse block (about `density` of its entries) as a pattern, its values, and the dense matrix.
struct Block {
  TripletPattern p;
  std::vector<double> v;
  Eigen::MatrixXd dense;
};
Block random_block(int rows, int cols, double density, std::mt19937& rng, bool lower = false) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), pick(0.0, 1.0);
  Block b;
  b.p.rows = rows, b.p.cols = cols;
  b.dense = Eigen::MatrixXd::Zero(rows, cols);
  for (int j = 0; j < cols; ++j)
    for (int i = lower ? j : 0; i < rows; ++i)
      if (pick(rng) < density) {
        const double x = u(rng);
        b.p.row.push_back(i), b.p.col.push_back(j), b.v.push_back(x);
        b.dense(i, j) += x;
        if (lower && i != j) b.dense(j, i) += x;
      }
  // a duplicate entry (summed) and one given in the upper triangle of W
  if (rows > 1 && cols > 1) {
    b.p.row.push_back(1), b.p.col.push_back(0), b.v.push_back(0.25);
    b.dense(1, 0) += 0.25;
    if (lower) b.dense(0, 1) += 0.25;
    if (lower) {
      b.p.row.push_back(0), b.p.col.push_back(1), b.v.push_back(-0.5);
      b.dense(0, 1) += -0.5, b.dense(1, 0) += -0.5;
    }
  }
  return b;
}

struct Instance {
  int n, mc, md;
  Block w, jc, jd;
  double w_factor;
  Eigen::VectorXd dx, sigma, c, g;
};
Instance random_instance(int n, int mc, int md, unsigned seed, double w_shift, double delta_c) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> pos(0.1, 3.0);
  Instance in{n, mc, md, random_block(n, n, 0.4, rng, true), random_block(mc, n, 0.5, rng),
              random_block(md, n, 0.3, rng), 1.0, {}, {}, {}, {}};
  in.dx = Eigen::VectorXd::NullaryExpr(n, [&] { return pos(rng) + w_shift; });
  in.sigma = Eigen::VectorXd::NullaryExpr(md, [&] { return pos(rng); });
  in.c = Eigen::VectorXd::Constant(mc, -delta_c);
  in.g = Eigen::VectorXd::Constant(md, -1e-8);
  return in;
}

/// Ipopt's augmented system in (x, s, y_c, y_d), dense.
Eigen::MatrixXd augmented(const Instance& in) {
  const int n = in.n, mc = in.mc, md = in.md, N = n + 2 * md + mc;
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(N, N);
  K.topLeftCorner(n, n) = in.w_factor * in.w.dense;
  K.topLeftCorner(n, n).diagonal() += in.dx;
  K.block(n, n, md, md).diagonal() = in.sigma;
  K.block(n + md, 0, mc, n) = in.jc.dense;
  K.block(0, n + md, n, mc) = in.jc.dense.transpose();
  K.block(n + md, n + md, mc, mc).diagonal() = in.c;
  K.block(n + md + mc, 0, md, n) = in.jd.dense;
  K.block(0, n + md + mc, n, md) = in.jd.dense.transpose();
  K.block(n + md + mc, n, md, md).diagonal().setConstant(-1.0);
  K.block(n, n + md + mc, md, md).diagonal().setConstant(-1.0);
  K.block(n + md + mc, n + md + mc, md, md).diagonal() = in.g;
  return K;
}

void expect_matches_dense(const Instance& in) {
  CondensedKkt kkt;
  kkt.set_structure(in.w.p, in.jc.p, in.jd.p);
  ASSERT_EQ(kkt.factor(in.w.v.data(), in.w_factor, in.dx, in.sigma, in.c, in.g, in.jc.v.data(), in.jd.v.data()),
            KktStatus::Success);
  const Eigen::MatrixXd K = augmented(in);
  const Eigen::VectorXd eig = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(K, Eigen::EigenvaluesOnly).eigenvalues();
  ASSERT_GT(eig.cwiseAbs().minCoeff(), 1e-9) << "the test instance is nearly singular";
  EXPECT_EQ(kkt.negative_eigenvalues(), (eig.array() < 0.0).count());
  std::mt19937 rng(7);
  std::normal_distribution<double> nd;
  const int N = static_cast<int>(K.rows());
  const Eigen::VectorXd r = Eigen::VectorXd::NullaryExpr(N, [&] { return nd(rng); });
  Eigen::VectorXd x, s, yc, yd;
  kkt.solve(r.head(in.n), r.segment(in.n, in.md), r.segment(in.n + in.md, in.mc), r.tail(in.md), x, s, yc, yd);
  Eigen::VectorXd sol(N);
  sol << x, s, yc, yd;
  const Eigen::VectorXd ref = K.fullPivLu().solve(r);
  EXPECT_LT((K * sol - r).norm() / r.norm(), 1e-10);
  EXPECT_LT((sol - ref).norm() / ref.norm(), 1e-8);
}

}  // namespace

TEST(CondensedKkt, SolvesTheAugmentedSystemAndCountsItsInertiaOnRandomInstances) {
  // W + D_x positive definite, then indefinite (wrong inertia: Ipopt's signal to regularize), with and
  // without equality rows, a regularized equality block, W left out (W_factor 0)
  for (unsigned seed = 1; seed <= 4; ++seed) {
    expect_matches_dense(random_instance(12, 4, 20, seed, 4.0, 0.0));
    expect_matches_dense(random_instance(12, 4, 20, seed + 10, -3.0, 0.0));
    expect_matches_dense(random_instance(9, 0, 15, seed + 20, -1.0, 0.0));
    expect_matches_dense(random_instance(10, 5, 3, seed + 30, 0.5, 1e-4));
    Instance no_w = random_instance(8, 3, 11, seed + 40, 1.0, 0.0);
    no_w.w_factor = 0.0;
    expect_matches_dense(no_w);
  }
}

// J_dᵀ E⁻¹ J_d by row groups (rows sharing a support of more than kSparseRow columns, one SYRK each) and
// sparse rows, as an SPT sample's rows are; and by one dense SYRK when no support is shared.
TEST(CondensedKkt, TheGramOfTheInequalityRowsByGroupsAndSparseRowsEqualsTheDenseOne) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Instance in = random_instance(80, 6, 0, 3, 4.0, 0.0);
  const int md = 70;
  in.md = md;
  in.jd.p = TripletPattern{};
  in.jd.p.rows = md, in.jd.p.cols = in.n;
  in.jd.v.clear();
  in.jd.dense = Eigen::MatrixXd::Zero(md, in.n);
  for (int r = 0; r < md; ++r) {
    // rows 0..59: three supports of 45 columns (20 rows each); rows 60..69: 5 columns each
    const int first = r < 60 ? 15 * (r / 20) : 7 * (r - 60), width = r < 60 ? 45 : 5;
    for (int j = first; j < first + width; ++j) {
      const double x = u(rng);
      in.jd.p.row.push_back(r), in.jd.p.col.push_back(j), in.jd.v.push_back(x);
      in.jd.dense(r, j) += x;
    }
  }
  in.sigma = Eigen::VectorXd::Constant(md, 1.5);
  in.g = Eigen::VectorXd::Constant(md, -1e-8);
  CondensedKkt kkt;
  kkt.set_structure(in.w.p, in.jc.p, in.jd.p);
  EXPECT_FALSE(kkt.dense_gram());
  EXPECT_EQ(kkt.row_group_count(), 3);
  EXPECT_EQ(kkt.sparse_row_count(), 10);
  expect_matches_dense(in);
  // every row its own support, nearly full: one SYRK over all rows
  Instance full = random_instance(60, 4, 50, 9, 4.0, 0.0);
  full.jd = random_block(50, 60, 0.95, rng);
  kkt.set_structure(full.w.p, full.jc.p, full.jd.p);
  EXPECT_TRUE(kkt.dense_gram());
  expect_matches_dense(full);
}

TEST(CondensedKkt, NoInequalityRowsIsThePlainKktSystem) {
  expect_matches_dense(random_instance(7, 3, 0, 5, 2.0, 0.0));
}

TEST(CondensedKkt, AZeroPivotIsSingularAndSoIsAnEqualityRowOfZeros) {
  Instance in = random_instance(6, 2, 5, 3, 3.0, 0.0);
  for (int k = 0; k < in.jc.p.size(); ++k)
    if (in.jc.p.row[k] == 1) in.jc.v[k] = 0.0;  // row 1 of J_c is zero and C = 0: a zero pivot
  CondensedKkt kkt;
  kkt.set_structure(in.w.p, in.jc.p, in.jd.p);
  EXPECT_EQ(kkt.factor(in.w.v.data(), 1.0, in.dx, in.sigma, in.c, in.g, in.jc.v.data(), in.jd.v.data()),
            KktStatus::Singular);
  // Ipopt's answer: δ_c > 0, after which the system is regular again
  in.c.setConstant(-1e-6);
  EXPECT_EQ(kkt.factor(in.w.v.data(), 1.0, in.dx, in.sigma, in.c, in.g, in.jc.v.data(), in.jd.v.data()),
            KktStatus::Success);
  Eigen::VectorXd bad = in.dx;
  bad[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(kkt.factor(in.w.v.data(), 1.0, bad, in.sigma, in.c, in.g, in.jc.v.data(), in.jd.v.data()),
            KktStatus::Singular);
  Eigen::VectorXd s0 = in.sigma;
  s0[0] = 0.0;  // E = 1/Σ_s − G not positive
  EXPECT_EQ(kkt.factor(in.w.v.data(), 1.0, in.dx, s0, in.c, in.g, in.jc.v.data(), in.jd.v.data()), KktStatus::Singular);
}

TEST(CondensedKkt, RefusesInconsistentSizesAndEntriesOutOfRange) {
  Instance in = random_instance(6, 2, 5, 3, 3.0, 0.0);
  CondensedKkt kkt;
  TripletPattern jd = in.jd.p;
  jd.cols = 5;
  EXPECT_THROW(kkt.set_structure(in.w.p, in.jc.p, jd), std::invalid_argument);
  jd = in.jd.p;
  jd.row[0] = 99;
  EXPECT_THROW(kkt.set_structure(in.w.p, in.jc.p, jd), std::invalid_argument);
  kkt.set_structure(in.w.p, in.jc.p, in.jd.p);
  EXPECT_THROW(kkt.factor(in.w.v.data(), 1.0, in.dx.head(3), in.sigma, in.c, in.g, in.jc.v.data(), in.jd.v.data()),
               std::invalid_argument);
  Eigen::VectorXd x, s, yc, yd;
  EXPECT_THROW(kkt.solve(in.dx, in.sigma, in.c, in.g, x, s, yc, yd), std::logic_error);  // not factored
}

#if MCMOTION_HAVE_CONDENSED_KKT
namespace {
nlp::SolverOptions exact(nlp::KktSolver k) {
  nlp::SolverOptions o;
  o.hessian = nlp::HessianMode::Exact;
  o.max_iterations = 400;
  o.kkt_solver = k;
  return o;
}
}  // namespace

TEST(CondensedKktIpopt, ThePlanarLiftReachesMumpsOptimumByIpoptsOwnTest) {
  planar_phases::Lift lift = planar_phases::lift_problem(20.0, planar_phases::default_settings());
  const nlp::SolveResult mumps = nlp::solve(*lift.problem, lift.x0, exact(nlp::KktSolver::Mumps));
  const nlp::SolveResult condensed = nlp::solve(*lift.problem, lift.x0, exact(nlp::KktSolver::Condensed));
  ASSERT_EQ(mumps.status, "converged");
  ASSERT_EQ(condensed.status, "converged");
  EXPECT_NEAR(condensed.cost, mumps.cost, 1e-6 * std::abs(mumps.cost));
  // The optimum is flat along some directions: X agreed to 1e-6 in the portable build and to 2.7e-3 in the
  // native one (another rounding path), the costs to 1e-7 in both.
  EXPECT_LT((condensed.x - mumps.x).cwiseAbs().maxCoeff(), 1e-2);
  EXPECT_LT(condensed.max_violation, 1e-6);
  EXPECT_GT(condensed.profile.factorizations, condensed.iterations - 1);
  std::printf("planar lift (%d variables, %d + %d rows): MUMPS %d iterations %.3f s, condensed %d iterations %.3f s, "
              "%lld factorizations; cost %.10g vs %.10g\n",
              condensed.profile.variables, condensed.profile.equality_rows, condensed.profile.inequality_rows,
              mumps.iterations, mumps.seconds, condensed.iterations, condensed.seconds,
              condensed.profile.factorizations, condensed.cost, mumps.cost);
}

// Reproducibility (issue 37, lever 5): 15 iterations of the planar lift with each KKT solver, after other
// allocations (odd-sized buffers kept alive, so the next solve's buffers land at other addresses and
// alignments) and with 1, 2 and 4 evaluation threads: the same iterates to the bit.
TEST(CondensedKktIpopt, TheSameSolveGivesTheSameBitsAfterOtherAllocationsAndWithAnyThreadCount) {
  for (const nlp::KktSolver k : {nlp::KktSolver::Mumps, nlp::KktSolver::Condensed}) {
    nlp::SolverOptions o = exact(k);
    o.max_iterations = 15;
    nlp::SolveResult first;
    std::vector<std::unique_ptr<double[]>> keep;
    for (const int threads : {1, 2, 4, 1}) {
      nlp::PaperProblemSettings settings = planar_phases::default_settings();
      settings.threads = threads;
      planar_phases::Lift lift = planar_phases::lift_problem(20.0, settings);
      const nlp::SolveResult r = nlp::solve(*lift.problem, lift.x0, o);
      if (first.x.size() == 0) {
        first = r;
      } else {
        SCOPED_TRACE(std::string(k == nlp::KktSolver::Mumps ? "MUMPS" : "condensed") + ", threads " +
                     std::to_string(threads));
        ASSERT_EQ(first.x.size(), r.x.size());
        EXPECT_EQ(first.iterations, r.iterations);
        EXPECT_TRUE((first.x.array() == r.x.array()).all()) << (first.x - r.x).cwiseAbs().maxCoeff();
        EXPECT_TRUE((first.lambda.array() == r.lambda.array()).all());
      }
      for (int j = 1; j < 32; ++j) keep.emplace_back(new double[8 * j + threads]);
    }
  }
}

TEST(CondensedKktIpopt, LinearSolverOptionsThatWouldOverrideItAreRefused) {
  planar_phases::Lift lift = planar_phases::lift_problem(20.0, planar_phases::default_settings());
  nlp::SolverOptions o = exact(nlp::KktSolver::Condensed);
  o.string_options["linear_solver"] = "mumps";
  EXPECT_THROW(nlp::solve(*lift.problem, lift.x0, o), std::invalid_argument);
}
#else
TEST(CondensedKktIpopt, NotBuiltSoChoosingItIsAClearError) {
  planar_phases::Lift lift = planar_phases::lift_problem(20.0, planar_phases::default_settings());
  nlp::SolverOptions o;
  o.kkt_solver = nlp::KktSolver::Condensed;
  EXPECT_THROW(nlp::solve(*lift.problem, lift.x0, o), std::invalid_argument);
}
#endif
