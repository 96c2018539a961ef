#pragma once
/// \file
/// \brief Stalled-objective acceptance, a stop rule of ours (not an optimality test): for problems where
/// limited-memory multipliers keep flapping around an optimum that no longer moves, so that Ipopt's own
/// tests, which need a small dual infeasibility, are not met. A feasible iterate has a primal
/// infeasibility <= `violation`; an improvement lowers the best feasible cost f* by more than
/// `relative_change` · max(1, |f*|). The rule fires at a feasible iterate within that tolerance of f* once
/// `iterations` iterations have passed without an improvement; restoration phases restart the count.

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mcmotion {
namespace nlp {

class StallRule {
 public:
  StallRule(int iterations, double relative_change, double violation)
      : iterations_(iterations), relative_change_(relative_change), violation_(violation) {
    if (iterations < 0 || !(relative_change >= 0.0) || !(violation >= 0.0))
      throw std::invalid_argument("solve: stall_iterations, stall_relative_change and stall_violation must be >= 0");
  }
  bool enabled() const { return iterations_ > 0; }
  bool fired() const { return fired_; }

  /// One iteration: `regular` is false in a restoration phase (its objective is another one). Returns
  /// true when the solve should stop, accepted.
  bool update(bool regular, double cost, double infeasibility) {
    if (!enabled()) return false;
    if (!regular) {
      since_ = -1;
      return false;
    }
    const bool feasible = infeasibility <= violation_;
    const double tol = relative_change_ * std::max(1.0, std::abs(best_));
    if (feasible && (since_ < 0 || cost < best_ - tol)) {
      best_ = cost;  // a feasible iterate lowered the cost by more than the tolerance
      since_ = 0;
      return false;
    }
    if (since_ < 0) return false;
    fired_ = ++since_ >= iterations_ && feasible && cost <= best_ + tol;
    return fired_;
  }

 private:
  int iterations_;
  double relative_change_, violation_;
  double best_ = 0.0;  ///< lowest cost of a feasible iterate (improvements above the tolerance only)
  int since_ = -1;     ///< iterations since it was set; -1: none yet
  bool fired_ = false;
};

}  // namespace nlp
}  // namespace mcmotion
