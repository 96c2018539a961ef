#pragma once
/// \file
/// \brief Named frames rigidly attached to a body: body frames, frames of merged fixed links and
/// user-defined operational frames (contacts, joint centres).

#include <string>

#include "mcmotion/spatial/se3.hpp"

namespace mcmotion {

enum class FrameType { Body, Fixed, Operational };

template <typename Scalar>
struct FrameTpl {
  std::string name;
  int body = 0;                 ///< the body the frame moves with (0 = world)
  SE3Tpl<Scalar> body_T_frame;  ///< placement in that body's frame
  FrameType type = FrameType::Operational;

  template <typename NewScalar>
  FrameTpl<NewScalar> cast() const {
    return FrameTpl<NewScalar>{name, body, body_T_frame.template cast<NewScalar>(), type};
  }
};

/// \brief In which frame a frame velocity, acceleration or Jacobian is expressed.
enum class ReferenceFrame {
  Local,              ///< the frame itself
  LocalWorldAligned,  ///< at the frame origin, with world axes (linear part = velocity of the origin)
  World               ///< world frame, at the world origin
};

}  // namespace mcmotion
