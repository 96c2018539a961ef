#pragma once
/// \file
/// \brief The terms of a motion problem: constraint terms (each imposed on the grid or over pieces),
/// sample integrands and trajectory costs. Which terms a problem has is the formulation's choice
/// (paper_terms.hpp adds the paper's); the engine evaluates whatever is here.

#include <algorithm>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "mcmotion/nlp/problem.hpp"
#include "mcmotion/nlp/terms.hpp"
#include "mcmotion/nlp/trajectory_costs.hpp"

namespace mcmotion {
namespace nlp {

/// A value for each constraint term, by name: tolerances and margins in the term's own units.
using TermValue = std::function<double(const std::string& term)>;

struct TermSet {
  std::vector<std::shared_ptr<ConstraintTerm>> constraints;
  std::vector<Evaluation> modes;  ///< one per constraint term
  std::vector<std::shared_ptr<IntegrandTerm>> integrands;
  std::vector<std::shared_ptr<TrajectoryCost>> trajectory_costs;

  void add(std::shared_ptr<ConstraintTerm> term, Evaluation evaluation) {
    if (!term) throw std::invalid_argument("motion problem: null constraint term");
    constraints.push_back(std::move(term));
    modes.push_back(evaluation);
  }
  /// Switches every term called `name`; throws if there is none.
  void set_evaluation(const std::string& name, Evaluation evaluation) {
    bool found = false;
    for (std::size_t t = 0; t < constraints.size(); ++t)
      if (constraints[t]->name() == name) modes[t] = evaluation, found = true;
    if (!found) throw std::invalid_argument("motion problem: no constraint term called '" + name + "'");
  }
  bool has_interval_terms() const { return std::find(modes.begin(), modes.end(), Evaluation::Interval) != modes.end(); }
  int size() const { return static_cast<int>(constraints.size()); }
};

/// \brief The rows of the constraint terms `which` at one point, for any scalar, one after the other into y.
template <typename S, typename Out>
inline void constraint_rows(const TermSet& terms, const std::vector<int>& which, const SampleView<S>& view, Out&& y) {
  int r = 0;
  for (int t : which) {
    const int d = terms.constraints[t]->dim();
    terms.constraints[t]->calc(view, y.segment(r, d));
    r += d;
  }
}

/// \brief Σ weight · L over the integrands at one point, for any scalar; `each`, if given, receives the
/// weighted values (double).
template <typename S>
inline S integrand_sum(const TermSet& terms, const SampleView<S>& view, Eigen::VectorXd* each = nullptr) {
  S sum(0.0);
  if (each) each->resize(static_cast<Eigen::Index>(terms.integrands.size()));
  for (std::size_t t = 0; t < terms.integrands.size(); ++t) {
    const S v = terms.integrands[t]->weight() * terms.integrands[t]->calc(view);
    if (each) (*each)[static_cast<Eigen::Index>(t)] = scalar_value(v);
    sum += v;
  }
  return sum;
}

}  // namespace nlp
}  // namespace mcmotion
