#pragma once
/// \file
/// \brief The library of terms: torque and contact-force integrands, contact placement, friction cones and
/// unilaterality, torque limits (their interfaces: term_interfaces.hpp).

#include <limits>
#include <memory>
#include <string>

#include "mcmotion/contact/friction.hpp"
#include "mcmotion/nlp/term_interfaces.hpp"

namespace mcmotion {
namespace nlp {

/// \brief Σ_j Γ_j² over the given coordinates (eq. 14's first term, weight a).
class TorqueSquaredIntegrand : public IntegrandTermT<TorqueSquaredIntegrand> {
 public:
  TorqueSquaredIntegrand(std::vector<int> coordinates, double weight)
      : coords_(std::move(coordinates)), weight_(weight) {}
  std::string name() const override { return "torque_squared"; }
  double weight() const override { return weight_; }
  template <typename S>
  S compute(const SampleView<S>& v) const {
    S t(0);
    for (int c : coords_) t += v.forces.tau[c] * v.forces.tau[c];
    return t;
  }

 private:
  std::vector<int> coords_;
  double weight_;
};

/// \brief Σ_i |F_i|² over the point forces of the given contacts (e.g. to penalize hand loads).
class ContactForceSquaredIntegrand : public IntegrandTermT<ContactForceSquaredIntegrand> {
 public:
  ContactForceSquaredIntegrand(const ForceDistribution& fd, const std::vector<std::string>& contact_names,
                               double weight)
      : weight_(weight) {
    for (const auto& n : contact_names) {
      bool found = false;
      for (int i = 0; i < fd.n_points(); ++i)
        if (fd.contacts()[fd.point_contact(i)].name == n) points_.push_back(i), found = true;
      if (!found) throw std::invalid_argument("contact force integrand: unknown contact '" + n + "'");
    }
  }
  std::string name() const override { return "contact_force_squared"; }
  double weight() const override { return weight_; }
  template <typename S>
  S compute(const SampleView<S>& v) const {
    S t(0);
    for (int i : points_) t += v.forces.forces[i].squaredNorm();
    return t;
  }

 private:
  std::vector<int> points_;
  double weight_;
};

/// \brief The world resultants R_c = Σ_{i ∈ c} F_i of named contacts, divided by a scale (e.g. the body
/// weight): the load each limb carries, whatever its point layout. Shared by the resultant integrand and
/// the resultant constraint.
class ContactResultants {
 public:
  /// \param scale N, > 0. Throws std::invalid_argument for an unknown contact or a bad scale (`what` names
  /// the term in the message).
  ContactResultants(const ForceDistribution& fd, const std::vector<std::string>& contact_names, double scale,
                    const std::string& what)
      : names_(contact_names), scale_(scale) {
    if (!(scale > 0.0) || !std::isfinite(scale)) throw std::invalid_argument(what + ": scale must be positive and finite");
    if (contact_names.empty()) throw std::invalid_argument(what + ": no contacts");
    for (const auto& n : contact_names) {
      int found = -1;
      for (int c = 0; c < fd.n_contacts(); ++c)
        if (fd.contacts()[c].name == n) found = c;
      if (found < 0) throw std::invalid_argument(what + ": unknown contact '" + n + "'");
      const int i0 = fd.contact_first_point(found);
      ranges_.push_back({i0, i0 + static_cast<int>(fd.contacts()[found].points.size())});
    }
  }
  int size() const { return static_cast<int>(ranges_.size()); }
  const std::string& name(int c) const { return names_[static_cast<std::size_t>(c)]; }
  /// \return |R_c / scale|² of contact c (its index among the names)
  template <typename S>
  S squared(const SampleView<S>& v, int c) const {
    Vector3Tpl<S> r = Vector3Tpl<S>::Zero();
    for (int i = ranges_[c].first; i < ranges_[c].second; ++i) r += v.forces.world_forces[i];
    return r.squaredNorm() / (scale_ * scale_);
  }

 private:
  std::vector<std::string> names_;
  std::vector<std::pair<int, int>> ranges_;  ///< [first, last) point of each contact
  double scale_;
};

/// \brief Σ_c |R_c / scale|² over the given contacts' resultants (ContactResultants).
class ContactResultantSquaredIntegrand : public IntegrandTermT<ContactResultantSquaredIntegrand> {
 public:
  /// \param scale N, > 0 (the body weight to count in body weights)
  ContactResultantSquaredIntegrand(const ForceDistribution& fd, const std::vector<std::string>& contact_names,
                                   double weight, double scale)
      : resultants_(fd, contact_names, scale, "contact resultant integrand"), weight_(weight) {}
  std::string name() const override { return "contact_resultant_squared"; }
  double weight() const override { return weight_; }
  template <typename S>
  S compute(const SampleView<S>& v) const {
    S t(0);
    for (int c = 0; c < resultants_.size(); ++c) t += resultants_.squared(v, c);
    return t;
  }

 private:
  ContactResultants resultants_;
  double weight_;
};

/// \brief One row per named contact, |R_c / scale|² <= upper at every sample and between them (checked
/// everywhere, so also over pieces): a cap on a limb's load. With upper = 0 and each row coupled to a
/// parameter z with coefficient −1 (parameters.hpp) it is the epigraph |R_c / scale|² <= z of the peak load,
/// and minimizing z minimizes the largest load of the named contacts over the whole motion. Squared, the
/// rows stay smooth where a load vanishes.
class ContactResultantConstraint : public ConstraintTermT<ContactResultantConstraint> {
 public:
  /// \param scale N, > 0; \param upper (load / scale)², not NaN
  ContactResultantConstraint(const ForceDistribution& fd, const std::vector<std::string>& contact_names, double scale,
                             double upper = 0.0, std::string name = "contact_resultant")
      : resultants_(fd, contact_names, scale, "contact resultant constraint"), upper_(upper), name_(std::move(name)) {
    if (std::isnan(upper)) throw std::invalid_argument("contact resultant constraint: upper bound is NaN");
  }
  std::string name() const override { return name_; }
  int dim() const override { return resultants_.size(); }
  void bounds(Eigen::VectorXd& lo, Eigen::VectorXd& hi) const override {
    lo.setConstant(dim(), -std::numeric_limits<double>::infinity());
    hi.setConstant(dim(), upper_);
  }
  std::string row_label(int row) const override { return resultants_.name(row); }
  bool check_everywhere() const override { return true; }
  template <typename S, typename Out>
  void compute(const SampleView<S>& v, Out& out) const {
    for (int c = 0; c < resultants_.size(); ++c) out[c] = resultants_.squared(v, c);
  }

 private:
  ContactResultants resultants_;
  double upper_;
  std::string name_;
};

/// \brief Every contact frame on its environment frame (equalities). A spline with a few control points
/// cannot keep a closed chain exactly closed at every sample (more equations than unknowns), so the rows
/// are imposed at the middle Gauss node of every knot span (`every_node` = false) or at every node, and at
/// the ends if `at_ends`; the report checks them on a fine grid.
class ContactPlacementConstraint : public ConstraintTermT<ContactPlacementConstraint> {
 public:
  explicit ContactPlacementConstraint(std::vector<Contact> contacts, bool every_node = false, bool at_ends = false)
      : every_node_(every_node), at_ends_(at_ends) {
    for (const auto& c : contacts) {
      dim_ += contact_placement_dim(c);
      contacts_.emplace_back(c);
    }
  }
  std::string name() const override { return "contact_placement"; }
  bool check_everywhere() const override { return true; }
  bool active(const SampleInfo& i) const override {
    if (i.first || i.last) return at_ends_;
    return every_node_ || i.node == i.nodes_per_span / 2;
  }
  int dim() const override { return dim_; }
  void bounds(Eigen::VectorXd& lo, Eigen::VectorXd& hi) const override {
    lo.setZero(dim_);
    hi.setZero(dim_);
  }
  std::string row_label(int row) const override {
    for (const auto& cc : contacts_) {
      const int d = contact_placement_dim(cc.get<double>());
      if (row < d) return cc.get<double>().name + " row " + std::to_string(row);
      row -= d;
    }
    return "?";
  }
  template <typename S, typename Out>
  void compute(const SampleView<S>& v, Out& out) const {
    int r = 0;
    for (const auto& cc : contacts_) {
      const auto& c = cc.get<S>();
      const int d = contact_placement_dim(c);
      contact_placement_residual(v.model, v.data, c, out.segment(r, d));
      r += d;
    }
  }

 private:
  std::vector<ContactCopies> contacts_;
  bool every_node_, at_ends_;
  int dim_ = 0;
};

/// \brief The same residuals held within ±tolerance (m, rad) at the Gauss nodes where the exact placement
/// is not imposed (all but the middle one of each span): one exact sample per span leaves the closed
/// chains free to drift between samples; exact rows at every node over-determine the spline.
class ContactPlacementBand : public ContactPlacementConstraint {
 public:
  ContactPlacementBand(std::vector<Contact> contacts, double tolerance)
      : ContactPlacementConstraint(std::move(contacts)), tolerance_(tolerance) {
    if (!(tolerance > 0.0) || !std::isfinite(tolerance))
      throw std::invalid_argument("contact placement band: tolerance must be positive");
  }
  std::string name() const override { return "contact_placement_band"; }
  bool check_everywhere() const override { return false; }  // contact_placement reports the residuals everywhere
  /// |residual| <= tolerance holds everywhere when the contact does: over pieces it bounds the placement
  /// between the exact rows (docs/interval.md), which stay on the grid.
  bool holds_everywhere() const override { return true; }
  bool active(const SampleInfo& i) const override { return !i.first && !i.last && i.node != i.nodes_per_span / 2; }
  void bounds(Eigen::VectorXd& lo, Eigen::VectorXd& hi) const override {
    lo.setConstant(dim(), -tolerance_);
    hi.setConstant(dim(), tolerance_);
  }

 private:
  double tolerance_;
};

/// \brief Friction cones and unilaterality of every point force (eq. 5), divided by a force scale s (e.g.
/// the body weight) so that the rows are O(1) for the solver: the cone as (μF_n − sqrt(|F_t|² + δ²))/s ≥ 0
/// (Smooth, δ = 1e-3 s: its gradient stays finite at small forces) or (μ²F_n² − |F_t|²)/s² ≥ 0
/// (Quadratic: degenerate at F = 0, Ipopt's multipliers blow up on nearly unloaded points), and
/// (F_n − ε)/s ≥ 0.
class FrictionConstraint : public ConstraintTermT<FrictionConstraint> {
 public:
  enum class Cone { Smooth, Quadratic };
  FrictionConstraint(const ForceDistribution& fd, double epsilon, double force_scale = 1.0, Cone cone = Cone::Smooth)
      : epsilon_(epsilon), scale_(force_scale), cone_(cone) {
    if (!(force_scale > 0.0)) throw std::invalid_argument("friction constraint: force scale must be positive");
    for (int i = 0; i < fd.n_points(); ++i) {
      const auto& c = fd.contacts()[fd.point_contact(i)];
      const int k = i - fd.contact_first_point(fd.point_contact(i));
      mu_.push_back(c.points[k].mu);
      labels_.push_back(c.name + " point " + std::to_string(k));
      contact_of_point_.push_back(c.name);
    }
    unloaded_.assign(mu_.size(), 0);
  }
  /// Rows of the points unloaded at this end: the constant 1 (out of line: the loop above stays as it was).
  template <typename Out>
  void unloaded_rows(bool first, bool last, Out& out) const {
    using S = typename std::decay_t<decltype(out[0])>;
    for (std::size_t i = 0; i < mu_.size(); ++i)
      if ((unloaded_[i] & 1 && first) || (unloaded_[i] & 2 && last)) out[2 * i] = out[2 * i + 1] = S(1.0);
  }
  /// The contact's points carry no load at that end (an event row holds their forces at zero): both rows
  /// become the constant 1 there (satisfied, inactive; F_n ≥ ε cannot hold at a release).
  bool unload(const std::string& contact, bool at_end) override {
    bool any = false;
    for (std::size_t i = 0; i < mu_.size(); ++i)
      if (contact_of_point_[i] == contact) unloaded_[i] |= at_end ? 2 : 1, any = true;
    any_unloaded_ = any_unloaded_ || any;
    return any;
  }
  std::string name() const override { return "friction"; }
  int dim() const override { return 2 * static_cast<int>(mu_.size()); }
  void bounds(Eigen::VectorXd& lo, Eigen::VectorXd& hi) const override {
    lo.setZero(dim());
    hi.setConstant(dim(), std::numeric_limits<double>::infinity());
  }
  std::string row_label(int row) const override { return labels_[row / 2] + (row % 2 ? " unilaterality" : " cone"); }
  template <typename S, typename Out>
  void compute(const SampleView<S>& v, Out& out) const {
    const double inv = 1.0 / scale_;
    for (std::size_t i = 0; i < mu_.size(); ++i) {
      out[2 * i] = cone_ == Cone::Smooth
                       ? friction_cone_smooth<S>(v.forces.forces[i], S(mu_[i]), S(1e-3 * scale_)) * inv
                       : friction_cone<S>(v.forces.forces[i], S(mu_[i])) * (inv * inv);
      out[2 * i + 1] = unilaterality<S>(v.forces.forces[i], S(epsilon_)) * inv;
    }
    if (any_unloaded_ && (v.first || v.last)) unloaded_rows(v.first, v.last, out);
  }

 private:
  double epsilon_, scale_;
  Cone cone_;
  std::vector<double> mu_;
  std::vector<std::string> labels_, contact_of_point_;
  std::vector<int> unloaded_;  ///< per point: 1 unloaded at the start, 2 at the end (bits)
  bool any_unloaded_ = false;
};

/// \brief Rows Γ_k of the given coordinates: the part the torque-limit and held-torque terms share.
template <class Derived>
class JointTorqueRows : public ConstraintTermT<Derived> {
 public:
  JointTorqueRows(const Model& model, std::vector<int> coordinates) : coords_(std::move(coordinates)) {
    for (int k : coords_) labels_.push_back(model.coordinate_name(k));
  }
  int dim() const override { return static_cast<int>(coords_.size()); }
  std::string row_label(int row) const override { return labels_[row]; }
  template <typename S, typename Out>
  void compute(const SampleView<S>& v, Out& out) const {
    for (std::size_t r = 0; r < coords_.size(); ++r) out[r] = v.forces.tau[coords_[r]];
  }

 protected:
  std::vector<int> coords_;
  std::vector<std::string> labels_;
};

/// \brief |Γ_k| ≤ (1 − margin) · effort limit for the given coordinates. A margin keeps the torque within
/// its true limit between the samples too (the report checks the true limit).
class TorqueLimitConstraint : public JointTorqueRows<TorqueLimitConstraint> {
 public:
  TorqueLimitConstraint(const Model& model, std::vector<int> coordinates, double margin = 0.0)
      : JointTorqueRows(model, std::move(coordinates)) {
    if (!(margin >= 0.0 && margin < 1.0))
      throw std::invalid_argument("torque limit constraint: margin must be in [0, 1)");
    for (int k : coords_) {
      limit_.push_back((1.0 - margin) * model.effort_limit()[k]);
      true_limit_.push_back(model.effort_limit()[k]);
    }
  }
  std::string name() const override { return "torque_limit"; }
  void bounds(Eigen::VectorXd& lo, Eigen::VectorXd& hi) const override {
    hi = Eigen::Map<const Eigen::VectorXd>(limit_.data(), dim());
    lo = -hi;
  }
  void check_bounds(Eigen::VectorXd& lo, Eigen::VectorXd& hi) const override {
    hi = Eigen::Map<const Eigen::VectorXd>(true_limit_.data(), dim());
    lo = -hi;
  }

 private:
  std::vector<double> limit_, true_limit_;
};

/// \brief Γ_k = target_k (± tolerance) for the given coordinates at every sample: the actuator torque of a
/// passive or stimulated joint that the force distribution does not hold (Phase::hold_torques). Meant to
/// hold at every instant, so the fine-grid report checks it everywhere and interval evaluation may impose
/// it over pieces.
class HeldTorqueConstraint : public JointTorqueRows<HeldTorqueConstraint> {
 public:
  /// \param targets N·m, size coordinates.size(); \param tolerance N·m, >= 0
  HeldTorqueConstraint(const Model& model, std::vector<int> coordinates, const Eigen::VectorXd& targets,
                       double tolerance)
      : JointTorqueRows(model, std::move(coordinates)), targets_(targets), tolerance_(tolerance) {
    if (targets_.size() != static_cast<Eigen::Index>(coords_.size()))
      throw std::invalid_argument("held torque constraint: one target per coordinate");
  }
  std::string name() const override { return "held_torque"; }
  void bounds(Eigen::VectorXd& lo, Eigen::VectorXd& hi) const override {
    lo = targets_.array() - tolerance_;
    hi = targets_.array() + tolerance_;
  }
  bool check_everywhere() const override { return true; }

 private:
  Eigen::VectorXd targets_;
  double tolerance_;
};

/// \brief A frame on a target placement at the first sample, the last sample, or every sample.
class FramePlacementConstraint : public ConstraintTermT<FramePlacementConstraint> {
 public:
  enum class When { Start, End, Always };
  FramePlacementConstraint(const Model& model, const std::string& name, const std::string& frame, const SE3& target,
                           OrientationMatch orientation, When when)
      : name_(name), when_(when), contact_(make_contact(model, name, frame, {ContactPoint{}}, target, orientation)) {}
  std::string name() const override { return name_; }
  int dim() const override { return contact_placement_dim(contact_.get<double>()); }
  /// \brief Replaces the equalities by lower <= residual <= upper (e.g. a frame anywhere along a seat):
  /// rows as contact_placement_residual (masked world position rows, then orientation rows).
  void set_bounds(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) {
    if (lower.size() != dim() || upper.size() != dim() || (lower.array() > upper.array()).any())
      throw std::invalid_argument(name_ + ": bounds need " + std::to_string(dim()) + " rows with lower <= upper");
    lo_ = lower;
    hi_ = upper;
  }
  void bounds(Eigen::VectorXd& lo, Eigen::VectorXd& hi) const override {
    lo = lo_.size() ? lo_ : Eigen::VectorXd::Zero(dim());
    hi = hi_.size() ? hi_ : Eigen::VectorXd::Zero(dim());
  }
  std::string row_label(int row) const override {
    const char* pos[] = {"x", "y", "z"};
    int k = 0;
    for (int a = 0; a < 3; ++a)
      if (contact_.get<double>().position_mask[a] && k++ == row) return pos[a];
    return "orientation " + std::to_string(row - k);
  }
  bool active(const SampleInfo& i) const override {
    return when_ == When::Always || (when_ == When::Start && i.first) || (when_ == When::End && i.last);
  }
  template <typename S, typename Out>
  void compute(const SampleView<S>& v, Out& out) const {
    contact_placement_residual(v.model, v.data, contact_.get<S>(), out);
  }

 private:
  std::string name_;
  When when_;
  Eigen::VectorXd lo_, hi_;
  ContactCopies contact_;
};

/// \brief Box bounds on the centre of mass (world) at every sample (use ±inf for free axes).
class CenterOfMassConstraint : public ConstraintTermT<CenterOfMassConstraint> {
 public:
  CenterOfMassConstraint(const Eigen::Vector3d& lower, const Eigen::Vector3d& upper) : lo_(lower), hi_(upper) {
    if ((lower.array() > upper.array()).any())
      throw std::invalid_argument("centre-of-mass constraint: lower above upper");
  }
  std::string name() const override { return "center_of_mass"; }
  int dim() const override { return 3; }
  void bounds(Eigen::VectorXd& lo, Eigen::VectorXd& hi) const override {
    lo = lo_;
    hi = hi_;
  }
  std::string row_label(int row) const override { return std::string(1, "xyz"[row]); }
  template <typename S, typename Out>
  void compute(const SampleView<S>& v, Out& out) const {
    Vector3Tpl<S> c = Vector3Tpl<S>::Zero();
    S m(0);
    for (int b = 1; b < v.model.nbodies(); ++b) {
      const auto& I = v.model.inertia(b);
      c += I.mass * v.data.oMi[b].act(I.lever);
      m += I.mass;
    }
    out = c / m;
  }

 private:
  Eigen::Vector3d lo_, hi_;
};

}  // namespace nlp
}  // namespace mcmotion
