#pragma once
/// \file
/// \brief Boundary conditions as fixed or tied control points. For a clamped spline
///   q(0) = p_0,  q'(0) = K / t_{K+1} (p_1 - p_0),  and with p_1 = p_0: q''(0) = 0 <=> p_2 = p_1,
/// (symmetrically at s = 1), so prescribing a position fixes p_0, zero velocity ties p_1 to p_0 and zero
/// acceleration (with zero velocity) ties p_2 too. The free control points become decision variables.

#include <map>
#include <numeric>
#include <optional>
#include <string>
#include <vector>

#include "mcmotion/trajectory/knot_vector.hpp"

namespace mcmotion {

struct EndCondition {
  std::optional<double> position;  ///< prescribed q at this end
  bool zero_velocity = false;
  bool zero_acceleration = false;  ///< needs zero_velocity (it then ties three control points)
};

struct CoordinateConditions {
  EndCondition start, end;
};

/// \brief Maps a decision vector x (the free control points) to the n x m control points.
class ControlPointParameterization {
 public:
  /// \param conditions one entry per coordinate (or empty: no condition anywhere)
  ControlPointParameterization(int n_coordinates, const KnotVector& knots,
                               const std::vector<CoordinateConditions>& conditions)
      : n_(n_coordinates), m_(knots.n_ctrl()), var_(n_coordinates * knots.n_ctrl(), -1),
        fixed_(Eigen::VectorXd::Zero(n_coordinates * knots.n_ctrl())) {
    if (!conditions.empty() && static_cast<int>(conditions.size()) != n_)
      throw std::invalid_argument("boundary conditions: " + std::to_string(conditions.size()) + " entries for " +
                                  std::to_string(n_) + " coordinates");
    for (int j = 0; j < n_; ++j) {
      std::vector<int> root(m_);
      std::iota(root.begin(), root.end(), 0);
      auto find = [&](int i) {
        while (root[i] != i) i = root[i] = root[root[i]];
        return i;
      };
      std::map<int, double> value;  // group root -> prescribed position
      auto apply = [&](const EndCondition& c, bool at_start) {
        if (c.zero_acceleration && !c.zero_velocity)
          throw std::invalid_argument("boundary conditions of coordinate " + std::to_string(j) +
                                      ": zero acceleration needs zero velocity");
        const int tied = c.zero_acceleration ? 3 : (c.zero_velocity ? 2 : 1);
        if (tied > m_)
          throw std::invalid_argument("boundary conditions of coordinate " + std::to_string(j) +
                                      ": too few control points");
        auto idx = [&](int k) { return at_start ? k : m_ - 1 - k; };
        for (int k = 1; k < tied; ++k) root[find(idx(k))] = find(idx(0));
        if (c.position) {
          if (!std::isfinite(*c.position)) throw std::invalid_argument("boundary conditions: non-finite position");
          positions_.push_back({j, idx(0), *c.position});
        }
      };
      if (!conditions.empty()) {
        apply(conditions[j].start, true);
        apply(conditions[j].end, false);
      }
      for (const auto& pc : positions_) {
        if (pc.coordinate != j) continue;
        const int r = find(pc.index);
        auto it = value.find(r);
        if (it != value.end() && it->second != pc.value)
          throw std::invalid_argument(
              "boundary conditions of coordinate " + std::to_string(j) +
              ": contradictory positions at the two ends (too few control points to satisfy both)");
        value[r] = pc.value;
      }
      std::map<int, int> group_var;
      for (int i = 0; i < m_; ++i) {
        const int r = find(i), flat = j * m_ + i;
        auto v = value.find(r);
        if (v != value.end()) {
          fixed_[flat] = v->second;
          continue;
        }
        auto g = group_var.find(r);
        if (g == group_var.end()) g = group_var.emplace(r, n_free_++).first;
        var_[flat] = g->second;
      }
    }
  }

  int n_coordinates() const { return n_; }
  int n_ctrl() const { return m_; }
  int n_free() const { return n_free_; }
  /// Decision variable of control point i of coordinate j, or -1 when it is fixed.
  int variable(int j, int i) const { return var_[j * m_ + i]; }
  double fixed_value(int j, int i) const { return fixed_[j * m_ + i]; }

  /// \brief Control points (n x m) from the decision vector x (size n_free()).
  template <typename Derived>
  Eigen::Matrix<typename Derived::Scalar, Eigen::Dynamic, Eigen::Dynamic> control_points(
      const Eigen::MatrixBase<Derived>& x) const {
    using Scalar = typename Derived::Scalar;
    if (x.size() != n_free_)
      throw std::invalid_argument("parameterization: x has size " + std::to_string(x.size()) + ", expected " +
                                  std::to_string(n_free_));
    Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> P(n_, m_);
    for (int j = 0; j < n_; ++j)
      for (int i = 0; i < m_; ++i) {
        const int v = var_[j * m_ + i];
        P(j, i) = v >= 0 ? Scalar(x[v]) : Scalar(fixed_[j * m_ + i]);
      }
    return P;
  }

  /// \brief The decision vector of control points P (the first point of each tied group is read).
  Eigen::VectorXd free_values(const Eigen::MatrixXd& P) const {
    Eigen::VectorXd x = Eigen::VectorXd::Constant(n_free_, std::nan(""));
    for (int j = 0; j < n_; ++j)
      for (int i = 0; i < m_; ++i) {
        const int v = var_[j * m_ + i];
        if (v >= 0 && std::isnan(x[v])) x[v] = P(j, i);
      }
    return x;
  }

 private:
  struct Prescribed {
    int coordinate, index;
    double value;
  };
  int n_, m_, n_free_ = 0;
  std::vector<int> var_;
  Eigen::VectorXd fixed_;
  std::vector<Prescribed> positions_;
};

}  // namespace mcmotion
