#pragma once
/// \file
/// \brief Argument checks at the public boundary of the algorithms (cheap: sizes only).

#include <Eigen/Core>
#include <stdexcept>
#include <string>

#include "mcmotion/multibody/data.hpp"

namespace mcmotion {

/// Read-only vector argument; plain vectors and contiguous segments bind without a copy.
template <typename Scalar>
using ConstVectorRef = Eigen::Ref<const typename ModelTpl<Scalar>::VectorX>;

namespace detail {
template <typename Scalar>
inline void check_size(const ConstVectorRef<Scalar>& x, int n, const char* fn, const char* what) {
  if (x.size() != n)
    throw std::invalid_argument(std::string(fn) + ": " + what + " has size " + std::to_string(x.size()) +
                                ", expected " + std::to_string(n));
}
template <typename Scalar>
inline void check_data(const ModelTpl<Scalar>& model, const DataTpl<Scalar>& data, const char* fn) {
  if (data.nv != model.nv() || static_cast<int>(data.v.size()) != model.nbodies() ||
      static_cast<int>(data.oMf.size()) != model.nframes())
    throw std::invalid_argument(std::string(fn) + ": data was built for another model");
}
template <typename Scalar>
inline void check_frame(const ModelTpl<Scalar>& model, int frame, const char* fn) {
  if (frame < 0 || frame >= model.nframes())
    throw std::invalid_argument(std::string(fn) + ": frame index " + std::to_string(frame) + " out of range");
}
}  // namespace detail
}  // namespace mcmotion
