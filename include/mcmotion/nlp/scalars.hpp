#pragma once
/// \file
/// \brief The scalars a motion problem is evaluated with, defined once: double (values), Jet (first
/// derivatives over kJetWidth directions), TaylorJet (a piece's Taylor polynomial carrying Jet derivatives,
/// interval_rows.hpp) and HessianJet (second derivatives, sample_hessian.hpp). Every term is instantiated
/// for TermScalars, every integrand for IntegrandScalars (term_interfaces.hpp).

#include "mcmotion/math/jet.hpp"
#include "mcmotion/math/taylor.hpp"

namespace mcmotion {
namespace nlp {

/// Jet width of the derivative passes (widths other than 4, 8, 16 compile badly with GCC 12).
constexpr int kJetWidth = 8;
using Jet = ceres::Jet<double, kJetWidth>;
/// Truncation order of the whole-interval evaluation (one above the default spline degree 5, so q itself is
/// exact on a piece) and its scalar: Taylor coefficients carrying Jet derivatives.
constexpr int kIntervalOrder = 6;
using TaylorJet = Taylor<Jet, kIntervalOrder>;
/// Scalar of the second-order passes (sample_hessian.hpp): first order along one direction u whose value and
/// slope are Jets over a chunk of directions, so x.c[1].v[j] is the mixed second derivative ∂²x/∂u∂z_j.
/// (A nested ceres::Jet<Jet, N> would share the value part over N directions u, but ceres' explicit
/// constructors reject the double constants of the library's templates.)
using HessianJet = Taylor<Jet, 1>;

/// A list of scalar types.
template <typename... S>
struct ScalarList {};
/// The scalars of the constraint terms and of the integrands (an integrand is never imposed over pieces).
using TermScalars = ScalarList<double, Jet, TaylorJet, HessianJet>;
using IntegrandScalars = ScalarList<double, Jet, HessianJet>;

}  // namespace nlp
}  // namespace mcmotion
