#pragma once
// The start points of the phase tests: the planar transfer's initial guess (its lift solved alone and placed
// in phase 1, tests/support/planar_phases.hpp), every variable moved a little and kept inside its bounds, so that
// no derivative is checked at a special value.
#include <algorithm>

#include "support/planar_phases.hpp"

namespace mcmotion::test {

/// \param move displacement of variable i at value x_i: double(int i, double x_i)
/// \return the initial guess of `pp` (built with `settings`) with x_i + move(i, x_i) clamped to the bounds
template <typename Move>
Eigen::VectorXd moved_start(const planar_phases::Problem& pp, const nlp::PaperProblemSettings& settings, Move&& move) {
  planar_phases::Lift lift = planar_phases::lift_problem(20.0, settings);
  Eigen::VectorXd x = planar_phases::initial_guess(pp, lift).x, lo, hi;
  pp.problem->variable_bounds(lo, hi);
  for (int i = 0; i < x.size(); ++i) x[i] = std::min(hi[i], std::max(lo[i], x[i] + move(i, x[i])));
  return x;
}

}  // namespace mcmotion::test
