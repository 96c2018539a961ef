#pragma once
/// \file
/// \brief The interfaces of the terms of a phase (term_set.hpp holds a phase's terms, terms.hpp is the
/// library). One evaluation of a sample computes kinematics, dynamics and contact forces once
/// (SampleView); terms only read them. Terms are written once as a template `compute<Scalar>`
/// (Crocoddyl-style extension point) and instantiated for every scalar of scalars.hpp.

#include <memory>
#include <stdexcept>
#include <string>
#include <tuple>
#include <type_traits>

#include "mcmotion/contact/force_distribution.hpp"
#include "mcmotion/nlp/scalars.hpp"

namespace mcmotion {
namespace nlp {

/// How a constraint term is imposed: at the time samples (Grid) or over every piece of the motion through
/// the Bernstein coefficients of its polynomial on the piece (Interval, docs/interval.md).
enum class Evaluation { Grid, Interval };

/// The contacts of a term for each scalar of a ScalarList (cast once, when the term is built).
template <class List>
struct ContactCopiesOf;
template <typename... S>
struct ContactCopiesOf<ScalarList<S...>> {
  std::tuple<ContactTpl<S>...> copies;
  explicit ContactCopiesOf(const Contact& c) : copies(c.template cast<S>()...) {}
  template <typename T>
  const ContactTpl<T>& get() const {
    return std::get<ContactTpl<T>>(copies);
  }
};
using ContactCopies = ContactCopiesOf<TermScalars>;

/// \brief Everything known at one sample, for any scalar.
template <typename Scalar>
struct SampleView {
  using VectorX = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  const ModelTpl<Scalar>& model;
  /// Placements and joint Jacobian (oMi, J) of q. Terms read only these: the motion problem's
  /// derivative passes take the dynamics from their analytic derivatives, not from a Jet RNEA in `data`.
  const DataTpl<Scalar>& data;
  const ForceDistributionTpl<Scalar>& distribution;
  const ForceDistributionDataTpl<Scalar>& forces;  ///< forces and Γ (forces.tau)
  const VectorX &q, &v, &a;
  double s;          ///< normalized time of the sample
  int sample;        ///< its index
  bool first, last;  ///< s = 0, s = 1
};

/// \brief Where a sample sits: s, its index, whether it is an end, and which quadrature node of its span.
struct SampleInfo {
  double s;
  int index;
  bool first, last;
  int node;  ///< index of the Gauss node within its knot span (-1 at the ends)
  int nodes_per_span;
};

/// \brief A vector of constraint rows lower <= c(sample) <= upper at the samples where it is active.
class ConstraintTerm {
 public:
  virtual ~ConstraintTerm() = default;
  virtual std::string name() const = 0;
  virtual int dim() const = 0;
  /// Bounds of the rows (size dim()).
  virtual void bounds(Eigen::VectorXd& lower, Eigen::VectorXd& upper) const = 0;
  virtual bool active(const SampleInfo& info) const {
    (void)info;
    return true;
  }
  /// Bounds the fine-grid report checks (default: the optimization bounds; a term with a safety margin
  /// reports against its true limits).
  virtual void check_bounds(Eigen::VectorXd& lower, Eigen::VectorXd& upper) const { bounds(lower, upper); }
  /// Whether the fine-grid report checks the term at a time between the samples (default: where it is
  /// active; terms imposed at a subset of the samples but meant to hold everywhere return true).
  virtual bool check_everywhere() const { return false; }
  /// Whether the bounds are meant to hold at every instant, so an interval evaluation may impose them over
  /// whole pieces (default: check_everywhere()).
  virtual bool holds_everywhere() const { return check_everywhere(); }
  virtual std::string row_label(int row) const { return std::to_string(row); }
  /// \brief Told by the phase that an event row holds contact `contact`'s force at zero at the phase's end
  /// (`at_end`) or start (a release at zero load, an unloaded touch-down: events.hpp). A term whose rows
  /// need a positive load (friction, unilaterality) stops imposing them for that contact at that sample.
  /// \return whether the term changed its rows there (such a term has no interval evaluation in that phase)
  virtual bool unload(const std::string& contact, bool at_end) {
    (void)contact;
    (void)at_end;
    return false;
  }
  virtual void calc(const SampleView<double>& view, Eigen::Ref<Eigen::VectorXd> out) const = 0;
  virtual void calc(const SampleView<Jet>& view, Eigen::Ref<Eigen::Matrix<Jet, Eigen::Dynamic, 1>> out) const = 0;
  /// On a piece: `view` holds Taylor polynomials in τ (view.s is the piece centre).
  virtual void calc(const SampleView<TaylorJet>& view,
                    Eigen::Ref<Eigen::Matrix<TaylorJet, Eigen::Dynamic, 1>> out) const = 0;
  /// Second derivatives (the exact Hessian, sample_hessian.hpp). A term written directly against this
  /// interface, without a `compute<Scalar>` template, has none: the Hessian path reports it by name.
  virtual void calc(const SampleView<HessianJet>& view,
                    Eigen::Ref<Eigen::Matrix<HessianJet, Eigen::Dynamic, 1>> out) const {
    (void)view;
    (void)out;
    throw std::invalid_argument("constraint term '" + name() +
                                "' has no second derivatives (it overrides calc without a compute<Scalar> template): "
                                "use the limited-memory Hessian");
  }
};

/// \brief Implements both calc overloads from `template <typename S> void compute(view, out) const`.
template <class Derived>
class ConstraintTermT : public ConstraintTerm {
 public:
  void calc(const SampleView<double>& view, Eigen::Ref<Eigen::VectorXd> out) const final {
    static_cast<const Derived*>(this)->compute(view, out);
  }
  void calc(const SampleView<Jet>& view, Eigen::Ref<Eigen::Matrix<Jet, Eigen::Dynamic, 1>> out) const final {
    static_cast<const Derived*>(this)->compute(view, out);
  }
  void calc(const SampleView<TaylorJet>& view,
            Eigen::Ref<Eigen::Matrix<TaylorJet, Eigen::Dynamic, 1>> out) const final {
    static_cast<const Derived*>(this)->compute(view, out);
  }
  void calc(const SampleView<HessianJet>& view,
            Eigen::Ref<Eigen::Matrix<HessianJet, Eigen::Dynamic, 1>> out) const final {
    static_cast<const Derived*>(this)->compute(view, out);
  }
};

/// \brief A cost integrand L(sample): the problem adds weight · ∫₀ᵀ L dt (Gauss–Legendre on each knot span).
class IntegrandTerm {
 public:
  virtual ~IntegrandTerm() = default;
  virtual std::string name() const = 0;
  virtual double weight() const = 0;
  virtual double calc(const SampleView<double>& view) const = 0;
  virtual Jet calc(const SampleView<Jet>& view) const = 0;
  /// Second derivatives (see ConstraintTerm): none for an integrand without a compute<Scalar> template.
  virtual HessianJet calc(const SampleView<HessianJet>& view) const {
    (void)view;
    throw std::invalid_argument("integrand '" + name() +
                                "' has no second derivatives (it overrides calc without a compute<Scalar> template): "
                                "use the limited-memory Hessian");
  }
};

/// \brief Implements both calc overloads from `template <typename S> S compute(view) const`.
template <class Derived>
class IntegrandTermT : public IntegrandTerm {
 public:
  double calc(const SampleView<double>& view) const final { return static_cast<const Derived*>(this)->compute(view); }
  Jet calc(const SampleView<Jet>& view) const final { return static_cast<const Derived*>(this)->compute(view); }
  HessianJet calc(const SampleView<HessianJet>& view) const final {
    return static_cast<const Derived*>(this)->compute(view);
  }
};

}  // namespace nlp
}  // namespace mcmotion
