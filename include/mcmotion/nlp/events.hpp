#pragma once
/// \file
/// \brief The rows of the events at a junction between two phases (motion_problem.hpp, docs/nlp.md
/// "Phases"): a contact released at zero load carries no force at the end of its phase
/// (ZeroContactForce at s = 1); a contact that touches down starts on its environment placement
/// (EndPlacement at s = 0), and, unloaded, with no force either (ZeroContactForce at s = 0); every
/// contact of the earlier phase is on its placement at the junction (EndPlacement at s = 1).

#include <string>

#include "mcmotion/nlp/terms.hpp"

namespace mcmotion {
namespace nlp {

/// \brief Every point force of one contact equal to zero (or within ±tolerance) at one end of the phase:
/// per point, one row per world axis that the contact's placement holds (its position_mask: a contact free
/// along an axis carries no force along it, so that row would be identically zero), the force divided by
/// `force_scale` (N), bounds [−tolerance, tolerance] / force_scale. The phase tells its terms (ConstraintTerm::unload) so that friction and unilaterality do
/// not ask for F_n ≥ ε there.
class ZeroContactForce : public ConstraintTermT<ZeroContactForce> {
 public:
  /// \param fd the phase's force distribution (the contact must be one of its contacts)
  /// \param at_end s = 1 (a release) or s = 0 (an unloaded touch-down)
  /// \param tolerance N: |F| along each held axis within it (0: exactly zero)
  ZeroContactForce(const ForceDistribution& fd, const std::string& contact, bool at_end, double force_scale,
                   double tolerance = 0.0)
      : contact_(contact), at_end_(at_end), inv_scale_(1.0 / force_scale), bound_(tolerance / force_scale) {
    if (!(force_scale > 0.0) || !std::isfinite(force_scale))
      throw std::invalid_argument("zero contact force: force scale must be positive and finite");
    if (!(tolerance >= 0.0) || !std::isfinite(tolerance))
      throw std::invalid_argument("zero contact force: tolerance must be >= 0 and finite");
    for (int i = 0; i < fd.n_points(); ++i) {
      const Contact& c = fd.contacts()[fd.point_contact(i)];
      if (c.name != contact) continue;
      for (int a = 0; a < 3; ++a)
        if (c.position_mask[a]) rows_.push_back({i, a});
    }
    if (rows_.empty()) throw std::invalid_argument("zero contact force: no contact '" + contact + "' with a held axis");
  }
  std::string name() const override { return at_end_ ? "release" : "touch_down_load"; }
  const std::string& contact() const { return contact_; }
  bool at_end() const { return at_end_; }
  int dim() const override { return static_cast<int>(rows_.size()); }
  bool active(const SampleInfo& i) const override { return at_end_ ? i.last : i.first; }
  void bounds(Eigen::VectorXd& lo, Eigen::VectorXd& hi) const override {
    lo.setConstant(dim(), -bound_);
    hi.setConstant(dim(), bound_);
  }
  std::string row_label(int row) const override {
    static const char* axis[3] = {"x", "y", "z"};
    return contact_ + " point " + std::to_string(rows_[row].first) + " world " + axis[rows_[row].second];
  }
  template <typename S, typename Out>
  void compute(const SampleView<S>& v, Out& out) const {
    for (std::size_t r = 0; r < rows_.size(); ++r)
      out[r] = v.forces.world_forces[rows_[r].first][rows_[r].second] * inv_scale_;
  }

 private:
  std::string contact_;
  bool at_end_;
  double inv_scale_, bound_;
  std::vector<std::pair<int, int>> rows_;  ///< (point of the distribution, world axis)
};

/// \brief Contact frames on their environment placements at one end of the phase: the rows of
/// ContactPlacementConstraint for these contacts at s = 0 (`at_end` false: a touch-down, "touch_down") or
/// s = 1 (true: every contact of the earlier phase at a junction, "junction_placement"; the later phase
/// starts at the same q, so the contacts that go on are held there once). The report checks the phase's
/// contact_placement rows everywhere, these at their end only.
class EndPlacement : public ContactPlacementConstraint {
 public:
  EndPlacement(std::vector<Contact> contacts, bool at_end)
      : ContactPlacementConstraint(std::move(contacts)), at_end_(at_end) {}
  std::string name() const override { return at_end_ ? "junction_placement" : "touch_down"; }
  bool check_everywhere() const override { return false; }
  bool active(const SampleInfo& i) const override { return at_end_ ? i.last : i.first; }

 private:
  bool at_end_;
};

}  // namespace nlp
}  // namespace mcmotion
