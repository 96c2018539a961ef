// The parts of the motion problem on their own: the decision vector, the row layout (the worked example
// of row_layout.hpp, checked entry by entry), the stall rule and the named cost terms.
#include <gtest/gtest.h>

#include <mcmotion/nlp/row_layout.hpp>
#include <mcmotion/nlp/solve_result.hpp>
#include <mcmotion/nlp/stall_rule.hpp>

using namespace mcmotion;

namespace {

// A term with `dim` zero rows in [0, 1], active everywhere, at the interior samples or at the first one.
enum class Where { Everywhere, Interior, First };
class ZeroTerm : public nlp::ConstraintTermT<ZeroTerm> {
 public:
  ZeroTerm(std::string name, int dim, Where where) : name_(std::move(name)), dim_(dim), where_(where) {}
  std::string name() const override { return name_; }
  int dim() const override { return dim_; }
  void bounds(Eigen::VectorXd& lo, Eigen::VectorXd& hi) const override {
    lo.setZero(dim_);
    hi.setOnes(dim_);
  }
  bool active(const nlp::SampleInfo& i) const override {
    return where_ == Where::Everywhere || (where_ == Where::Interior ? !i.first && !i.last : i.first);
  }
  template <typename S, typename Out>
  void compute(const nlp::SampleView<S>&, Out& out) const {
    out.setZero();
  }

 private:
  std::string name_;
  int dim_;
  Where where_;
};

nlp::DecisionVector worked_example_decision() {
  nlp::DecisionSettings s;
  s.optimize_beta = false;
  return nlp::DecisionVector(2, KnotVector::clamped_uniform(3, 5), {}, 1, s);
}

}  // namespace

TEST(DecisionVector, PacksUnpacksAndNamesTheLocalVariables) {
  const nlp::DecisionVector X = worked_example_decision();
  ASSERT_EQ(X.size(), 11);  // 2 x 5 control points, T
  EXPECT_EQ(X.duration_index(), 10);
  EXPECT_EQ(X.n_beta_variables(), 0);
  Eigen::MatrixXd P(2, 5);
  P << 1, 2, 3, 4, 5, 6, 7, 8, 9, 10;
  const Eigen::VectorXd x = X.pack(P, Eigen::VectorXd(), 1.5);
  const nlp::Motion m = X.unpack(x);
  EXPECT_EQ(m.P, P);
  EXPECT_EQ(m.T, 1.5);
  EXPECT_EQ(m.beta, Eigen::VectorXd::Ones(1));  // β not optimized: one per contact
  EXPECT_EQ(X.local_variables(0), (std::vector<int>{0, 1, 2, 3, 5, 6, 7, 8, 10}));
  EXPECT_EQ(X.local_variables(1), (std::vector<int>{1, 2, 3, 4, 6, 7, 8, 9, 10}));
  // Bounds: ±inf where free, the duration range.
  Eigen::VectorXd lo, hi;
  const Model free_model = [] {
    ModelBuilder b;
    b.add_joint(0, JointModel::revolute(Eigen::Vector3d::UnitY()), SE3::Identity(), "j1", "l1",
                Inertia(1, Eigen::Vector3d(0, 0, 0.3), Eigen::Matrix3d::Identity() * 0.01));
    b.add_joint(0, JointModel::revolute(Eigen::Vector3d::UnitY()), SE3::Identity(), "j2", "l2",
                Inertia(1, Eigen::Vector3d(0, 0, 0.3), Eigen::Matrix3d::Identity() * 0.01));
    return b.build();
  }();
  X.bounds(free_model, lo, hi);
  EXPECT_EQ(lo[10], 0.2);
  EXPECT_EQ(hi[10], 20.0);
  nlp::DecisionSettings bad;
  bad.duration_min = 0.0;
  EXPECT_THROW(nlp::DecisionVector(2, KnotVector::clamped_uniform(3, 5), {}, 1, bad), std::invalid_argument);
}

TEST(RowLayout, TheWorkedExampleOfItsHeaderHolds) {
  const nlp::DecisionVector X = worked_example_decision();
  const nlp::SampleGrid grid(X, 1);
  ASSERT_EQ(grid.size(), 4);
  EXPECT_EQ(grid.points[1].s, 0.25);
  EXPECT_EQ(grid.points[2].s, 0.75);
  nlp::TermSet terms;
  terms.add(std::make_shared<ZeroTerm>("A", 2, Where::Everywhere), nlp::Evaluation::Grid);
  terms.add(std::make_shared<ZeroTerm>("B", 1, Where::Interior), nlp::Evaluation::Grid);
  const nlp::RowLayout L = nlp::RowLayout::build(terms, grid, {}, {}, X, SplineLinearBounds{}, 0.0);
  EXPECT_EQ(L.n_rows, 10);
  EXPECT_EQ(L.sample_row0, (std::vector<int>{0, 2, 5, 8}));
  EXPECT_EQ(L.sample_rows, (std::vector<int>{2, 3, 3, 2}));
  EXPECT_EQ(L.sample_terms[0], (std::vector<int>{0}));
  EXPECT_EQ(L.sample_terms[1], (std::vector<int>{0, 1}));
  ASSERT_EQ(L.jac_rows.size(), 90u);  // 10 rows x 9 local variables
  const std::vector<int> row0(L.jac_cols.begin(), L.jac_cols.begin() + 9),
      row5(L.jac_cols.begin() + 45, L.jac_cols.begin() + 54);
  EXPECT_EQ(row0, (std::vector<int>{0, 1, 2, 3, 5, 6, 7, 8, 10}));
  EXPECT_EQ(row5, (std::vector<int>{1, 2, 3, 4, 6, 7, 8, 9, 10}));
  EXPECT_EQ(L.jac_rows[45], 5);
  EXPECT_EQ(L.sample_nnz0[2], 45);
  const std::vector<std::string> keys = L.keys(terms);
  ASSERT_EQ(keys.size(), 10u);
  EXPECT_EQ(keys[7], "1 B | 2 -1 -1 | 0");
  EXPECT_EQ(L.lower[7], 0.0);
  EXPECT_EQ(L.upper[7], 1.0);
  // Over pieces: a term imposed at every interior sample may go, an end condition may not.
  terms.set_evaluation("B", nlp::Evaluation::Interval);
  EXPECT_NO_THROW(nlp::RowLayout::build(terms, grid, {}, {}, X, SplineLinearBounds{}, 0.0));
  terms.add(std::make_shared<ZeroTerm>("C", 1, Where::First), nlp::Evaluation::Interval);
  EXPECT_THROW(nlp::RowLayout::build(terms, grid, {}, {}, X, SplineLinearBounds{}, 0.0), std::invalid_argument);
}

TEST(StallRule, FiresAfterTheWindowAtAFeasibleIterateOnly) {
  nlp::StallRule off(0, 1e-6, 1e-6);
  EXPECT_FALSE(off.update(true, 1.0, 0.0));
  nlp::StallRule rule(3, 1e-3, 1e-6);
  EXPECT_FALSE(rule.update(true, 10.0, 1.0));    // infeasible: no best yet
  EXPECT_FALSE(rule.update(true, 5.0, 0.0));     // first feasible: best 5
  EXPECT_FALSE(rule.update(true, 5.0, 0.0));     // 1 without improvement
  EXPECT_FALSE(rule.update(false, 5.0, 0.0));    // restoration: count restarts
  EXPECT_FALSE(rule.update(true, 5.0, 0.0));     // a new best
  EXPECT_FALSE(rule.update(true, 4.9999, 0.0));  // within 1e-3 · 5: no improvement, 1
  EXPECT_FALSE(rule.update(true, 5.0, 0.0));     // 2
  EXPECT_FALSE(rule.update(true, 5.0, 1.0));     // 3, but infeasible
  EXPECT_TRUE(rule.update(true, 5.0, 0.0));      // 4, feasible, within the tolerance
  EXPECT_TRUE(rule.fired());
  EXPECT_THROW(nlp::StallRule(-1, 0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(nlp::StallRule(1, std::nan(""), 0.0), std::invalid_argument);
}

TEST(CostTerms, AreLookedUpByName) {
  const std::vector<nlp::NamedValue> terms = {{"torque_squared", 1.5}, {"jerk", 0.25}, {"duration", 2.0}};
  EXPECT_EQ(nlp::cost_term(terms, "jerk"), 0.25);
  EXPECT_EQ(nlp::cost_term(terms, "none"), 0.0);
}
