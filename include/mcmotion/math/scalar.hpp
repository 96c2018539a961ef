#pragma once
/// \file
/// \brief Scalar-generic helpers. Every numeric type of the library is a template over `Scalar`
/// (double, ceres::Jet, later a Taylor-series scalar). Code written against these helpers never
/// creates a `double` temporary that would cut a derivative.

#include <cmath>
#include <type_traits>

/// Force inlining of the small spatial operations of the hot loops (GCC otherwise outlines some).
#if defined(__GNUC__) || defined(__clang__)
#define MCMOTION_INLINE inline __attribute__((always_inline))
#else
#define MCMOTION_INLINE inline
#endif

namespace mcmotion {

/// \brief Customization point for scalar types. Specialize `value` for every non-builtin scalar
/// (see `math/jet.hpp` for ceres::Jet).
template <typename Scalar, typename Enable = void>
struct ScalarTraits {
  /// The plain value (the constant part of a Jet): used for branches, checks and diagnostics only.
  static double value(const Scalar& x) { return static_cast<double>(x); }
};

/// \brief The plain double value of any supported scalar.
template <typename Scalar>
inline double scalar_value(const Scalar& x) {
  return ScalarTraits<Scalar>::value(x);
}

/// \brief True when the plain value is finite (NaN and inf are rejected at public boundaries).
template <typename Scalar>
inline bool is_finite_value(const Scalar& x) {
  return std::isfinite(scalar_value(x));
}

}  // namespace mcmotion
