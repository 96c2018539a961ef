#pragma once
/// \file
/// \brief B-spline trajectories: knots, basis, splines over a free duration, boundary conditions,
/// exact bounds, jerk integral, fitting, per-span polynomials.
#include "mcmotion/trajectory/basis.hpp"
#include "mcmotion/trajectory/boundary_conditions.hpp"
#include "mcmotion/trajectory/bounds.hpp"
#include "mcmotion/trajectory/fit.hpp"
#include "mcmotion/trajectory/jerk.hpp"
#include "mcmotion/trajectory/knot_vector.hpp"
#include "mcmotion/trajectory/span_polynomial.hpp"
#include "mcmotion/trajectory/spline.hpp"
