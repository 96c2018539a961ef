#pragma once
/// \file
/// \brief Spatial algebra: SE3, motions, forces, inertias.
#include "mcmotion/spatial/force.hpp"
#include "mcmotion/spatial/inertia.hpp"
#include "mcmotion/spatial/motion.hpp"
#include "mcmotion/spatial/se3.hpp"
