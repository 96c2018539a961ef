#pragma once
/// \file
/// \brief Support for `ceres::Jet<T, N>` as a library scalar. Only the header <ceres/jet.h> is used;
/// libceres is never linked.

#include <ceres/jet.h>

#include "mcmotion/math/scalar.hpp"

namespace mcmotion {

template <typename T, int N>
struct ScalarTraits<ceres::Jet<T, N>> {
  static double value(const ceres::Jet<T, N>& x) { return ScalarTraits<T>::value(x.a); }
};

}  // namespace mcmotion
