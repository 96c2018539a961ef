#pragma once
/// \file
/// \brief The time map of a motion made of phases: phase k lasts T_k and starts at t_k = T_0 + … + T_{k−1};
/// in it, s = (t − t_k) / T_k ∈ [0, 1] and d/dt = (1/T_k) d/ds, so q̇ = q'(s)/T_k and q̈ = q''(s)/T_k²
/// (point.hpp). The one place where a time t of the whole motion becomes (phase, s) and back.

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace mcmotion {
namespace nlp {

class TimeMap {
 public:
  /// A phase and its normalized time.
  struct Location {
    int phase;
    double s;
  };

  /// \param durations T_k of every phase (each positive and finite; at least one)
  explicit TimeMap(const std::vector<double>& durations) : start_{0.0} {
    if (durations.empty()) throw std::invalid_argument("time map: no phase");
    for (std::size_t k = 0; k < durations.size(); ++k) {
      if (!(durations[k] > 0.0) || !std::isfinite(durations[k]))
        throw std::invalid_argument("time map: phase " + std::to_string(k) + " has duration " +
                                    std::to_string(durations[k]) + " (need > 0 and finite)");
      start_.push_back(start_.back() + durations[k]);
    }
    durations_ = durations;
  }

  int n_phases() const { return static_cast<int>(durations_.size()); }
  /// \return the whole motion's duration Σ T_k
  double duration() const { return start_.back(); }
  double start(int phase) const { return start_.at(static_cast<std::size_t>(phase)); }
  double phase_duration(int phase) const { return durations_.at(static_cast<std::size_t>(phase)); }

  /// \brief (phase, s) of a time t ∈ [0, duration()] (a rounding excess of 1e-12 · duration is clamped).
  /// At a junction t belongs to the later phase (s = 0); the end of the motion to the last (s = 1).
  Location locate(double t) const {
    const double total = duration(), slack = 1e-12 * total;
    if (!(t >= -slack && t <= total + slack))
      throw std::invalid_argument("time map: t = " + std::to_string(t) + " outside [0, " + std::to_string(total) + "]");
    int k = 0;
    while (k + 1 < n_phases() && t >= start_[static_cast<std::size_t>(k) + 1]) ++k;
    const double s = (t - start_[static_cast<std::size_t>(k)]) / durations_[static_cast<std::size_t>(k)];
    return {k, std::min(1.0, std::max(0.0, s))};
  }
  /// \return t of normalized time s in a phase
  double time(int phase, double s) const { return start(phase) + s * phase_duration(phase); }

 private:
  std::vector<double> start_;  ///< t_0 = 0, t_1, …, t_K = duration
  std::vector<double> durations_;
};

}  // namespace nlp
}  // namespace mcmotion
