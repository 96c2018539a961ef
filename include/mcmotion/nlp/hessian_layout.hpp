#pragma once
/// \file
/// \brief The fixed sparsity of the exact Hessian of the Lagrangian (lower triangle, row ≥ column): every
/// pair of a sample's local variables (B-spline support, β, T) and the entries of the trajectory costs;
/// rows over pieces and the linear rows add none (the linear rows have no curvature).

#include <algorithm>
#include <stdexcept>
#include <vector>

#include <Eigen/SparseCore>

#include "mcmotion/nlp/row_layout.hpp"

namespace mcmotion {
namespace nlp {

struct HessianLayout {
  std::vector<int> rows, cols;  ///< lower triangle
  /// per sample: nonzero of local pair (a ≥ b), packed as a (a + 1) / 2 + b
  std::vector<std::vector<int>> sample_entries;
  /// per trajectory cost, per entry of its hessian(): the nonzero (−1 where a variable is fixed) and the
  /// multiplicity (2 for an off-diagonal pair of two control points tied to one variable)
  std::vector<std::vector<std::pair<int, int>>> cost_entries;

  int nnz() const { return static_cast<int>(rows.size()); }

  /// Variable of a trajectory cost's flattened index (control point (j, i) = j n_ctrl + i, then T); −1: fixed.
  static int flat_variable(const DecisionVector& X, int a) {
    const auto& param = X.parameterization();
    const int np = param.n_coordinates() * param.n_ctrl();
    return a == np ? X.duration_index() : param.variable(a / param.n_ctrl(), a % param.n_ctrl());
  }

  static HessianLayout build(const RowLayout& rl, const TermSet& terms, const DecisionVector& X) {
    if (!rl.piece_row0.empty())
      throw std::invalid_argument(
          "exact Hessian: rows over pieces (interval evaluation) have no second derivatives; use the "
          "limited-memory Hessian or grid evaluation");
    const long long n = X.size();
    std::vector<long long> keys;
    for (const auto& vars : rl.sample_vars)
      for (std::size_t a = 0; a < vars.size(); ++a)
        for (std::size_t b = 0; b <= a; ++b) keys.push_back(vars[a] * n + vars[b]);
    const auto& param = X.parameterization();
    const Eigen::MatrixXd P0 = Eigen::MatrixXd::Zero(param.n_coordinates(), param.n_ctrl());
    std::vector<std::vector<Eigen::Triplet<double>>> cost_triplets;
    for (const auto& tc : terms.trajectory_costs) {
      cost_triplets.emplace_back();
      tc->hessian(P0, 1.0, cost_triplets.back());
      for (const auto& e : cost_triplets.back()) {
        const int va = flat_variable(X, e.row()), vb = flat_variable(X, e.col());
        if (va >= 0 && vb >= 0) keys.push_back(std::max(va, vb) * n + std::min(va, vb));
      }
    }
    std::sort(keys.begin(), keys.end());
    keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
    HessianLayout h;
    for (long long k : keys) {
      h.rows.push_back(static_cast<int>(k / n));
      h.cols.push_back(static_cast<int>(k % n));
    }
    auto index = [&](int r, int c) {
      return static_cast<int>(std::lower_bound(keys.begin(), keys.end(), std::max(r, c) * n + std::min(r, c)) -
                              keys.begin());
    };
    for (const auto& vars : rl.sample_vars) {
      h.sample_entries.emplace_back();
      for (std::size_t a = 0; a < vars.size(); ++a)
        for (std::size_t b = 0; b <= a; ++b) h.sample_entries.back().push_back(index(vars[a], vars[b]));
    }
    for (const auto& list : cost_triplets) {
      h.cost_entries.emplace_back();
      for (const auto& e : list) {
        const int va = flat_variable(X, e.row()), vb = flat_variable(X, e.col());
        const bool use = va >= 0 && vb >= 0;
        h.cost_entries.back().push_back({use ? index(va, vb) : -1, use && va == vb && e.row() != e.col() ? 2 : 1});
      }
    }
    return h;
  }
};

}  // namespace nlp
}  // namespace mcmotion
