#pragma once
/// \file
/// \brief Warm starts across problems whose rows differ: constraint multipliers carried row by row, by
/// row key (another problem built alike, e.g. a neighbouring scenario) or through a refinement of the
/// pieces (a halved piece's rows start from half of their parent's, new rows from 0).

#include <map>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "mcmotion/nlp/row_layout.hpp"
#include "mcmotion/nlp/solve_result.hpp"

namespace mcmotion {
namespace nlp {

/// \brief A warm start for another problem from a solution `from` of a problem with rows `from_keys`
/// (MotionProblem::row_keys): x and the bound multipliers as they are, each constraint multiplier of the
/// row with the same key in `to_keys`, 0 for a row `from` did not have.
inline SolveResult carry_multipliers(const SolveResult& from, const std::vector<std::string>& from_keys,
                                     const std::vector<std::string>& to_keys) {
  if (from.lambda.size() != static_cast<Eigen::Index>(from_keys.size()))
    throw std::invalid_argument("carry_multipliers: the keys do not match the solution's constraint multipliers");
  std::map<std::string, double> by_key;
  for (std::size_t i = 0; i < from_keys.size(); ++i) by_key[from_keys[i]] = from.lambda[static_cast<Eigen::Index>(i)];
  SolveResult warm = from;
  warm.lambda.setZero(static_cast<Eigen::Index>(to_keys.size()));
  for (std::size_t i = 0; i < to_keys.size(); ++i) {
    const auto it = by_key.find(to_keys[i]);
    if (it != by_key.end()) warm.lambda[static_cast<Eigen::Index>(i)] = it->second;
  }
  return warm;
}

/// \brief The multipliers of `from` (rows `old_rows`, then `n_linear` linear rows) on the rows `new_rows`
/// of the same problem after its pieces changed; `parent[p]` is the old piece of new piece p (−1: new).
/// Grid rows and linear rows keep theirs; the rows of a halved piece start from half of their parent's;
/// new rows from 0. Without multipliers in `from` (another size), the constraint multipliers are 0.
inline SolveResult carry_through_refinement(const SolveResult& from, const std::vector<RowInfo>& old_rows,
                                            const std::vector<RowInfo>& new_rows, const std::vector<int>& parent,
                                            int n_linear) {
  using Key = std::tuple<int, int, int, int, int>;  // term, sample, row, piece, coefficient
  const bool have = from.lambda.size() == static_cast<Eigen::Index>(old_rows.size()) + n_linear;
  std::map<Key, double> old;
  for (std::size_t k = 0; have && k < old_rows.size(); ++k) {
    const auto& ri = old_rows[k];
    old[Key{ri.term, ri.sample, ri.row, ri.piece, ri.coefficient}] = from.lambda[static_cast<Eigen::Index>(k)];
  }
  SolveResult start = from;
  start.lambda.setZero(static_cast<Eigen::Index>(new_rows.size()) + n_linear);
  for (std::size_t k = 0; have && k < new_rows.size(); ++k) {
    const auto& ri = new_rows[k];
    const int was = ri.piece >= 0 ? parent[ri.piece] : -1;
    if (ri.piece >= 0 && was < 0) continue;  // a new piece
    const bool halved = ri.piece >= 0 && std::count(parent.begin(), parent.end(), was) == 2;
    const auto it = old.find(Key{ri.term, ri.sample, ri.row, was, ri.coefficient});
    if (it != old.end()) start.lambda[static_cast<Eigen::Index>(k)] = halved ? 0.5 * it->second : it->second;
  }
  if (have) start.lambda.tail(n_linear) = from.lambda.tail(n_linear);
  return start;
}

}  // namespace nlp
}  // namespace mcmotion
