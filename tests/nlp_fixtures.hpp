#pragma once
// The motion problems the NLP tests share: the planar example's small spline and the seated humanoid with
// four contacts (tests/support/planar_transfer.hpp, tests/support/seated_humanoid.hpp).
#include "support/planar_transfer.hpp"
#include "support/seated_humanoid.hpp"

namespace mcmotion::test {

inline nlp::PaperProblemSettings small_settings() {
  nlp::PaperProblemSettings s;
  s.degree = 5;
  s.n_ctrl = 9;
  return s;
}

inline const human::HumanModel& humanoid() {
  static const human::HumanModel h = seated::model();
  return h;
}

/// The seated humanoid's small spline: band rows at node 0 of each span, exact placements at node 1.
inline nlp::PaperProblemSettings humanoid_settings(int threads = 1) {
  nlp::PaperProblemSettings s;
  s.degree = 5;
  s.n_ctrl = 7;
  s.nodes_per_span = 2;
  s.threads = threads;
  s.placement_band = 0.01;
  return s;
}

}  // namespace mcmotion::test
