#pragma once
/// \file
/// \brief The samples of the motion problem at fixed normalized times: s = 0, the Gauss–Legendre nodes
/// of every knot span (their weights integrate the cost, eq. 14), s = 1. Because s is fixed, q(s_k) does
/// not depend on T; q̇ = q'(s)/T and q̈ = q''(s)/T².

#include <vector>

#include "mcmotion/math/gauss_legendre.hpp"
#include "mcmotion/nlp/point.hpp"
#include "mcmotion/nlp/terms.hpp"

namespace mcmotion {
namespace nlp {

struct SampleGrid {
  std::vector<Point> points;
  std::vector<int> span;  ///< knot span of every sample
  int nodes_per_span = 1;

  SampleGrid(const DecisionVector& X, int nodes) : nodes_per_span(nodes) {
    const KnotVector& knots = X.knots();
    const GaussLegendre gl(nodes);
    points.push_back(make_point(X, 0.0));
    for (int sp : knots.spans()) {
      const double lo = knots[sp], h = knots[sp + 1] - lo;
      for (int k = 0; k < gl.nodes.size(); ++k)
        points.push_back(make_point(X, lo + h * gl.nodes[k], h * gl.weights[k], k));
    }
    points.push_back(make_point(X, 1.0));
    for (const auto& p : points) span.push_back(knots.span(p.s));
  }
  int size() const { return static_cast<int>(points.size()); }
  bool first(int k) const { return k == 0; }
  bool last(int k) const { return k + 1 == size(); }
  SampleInfo info(int k) const { return SampleInfo{points[k].s, k, first(k), last(k), points[k].node, nodes_per_span}; }
};

}  // namespace nlp
}  // namespace mcmotion
