#pragma once
/// \file
/// \brief Umbrella header of mcmotion (everything but the motion optimization: include
/// <mcmotion/nlp/motion_problem.hpp> and <mcmotion/nlp/ipopt_solver.hpp> for it, they are heavy to compile).

#include "mcmotion/algorithm/center_of_mass.hpp"
#include "mcmotion/algorithm/crba.hpp"
#include "mcmotion/algorithm/frames.hpp"
#include "mcmotion/algorithm/jacobian.hpp"
#include "mcmotion/algorithm/kinematics.hpp"
#include "mcmotion/algorithm/rnea.hpp"
#include "mcmotion/algorithm/rnea_derivatives.hpp"
#include "mcmotion/contact/constant_torque_rank.hpp"
#include "mcmotion/contact/contact.hpp"
#include "mcmotion/contact/force_distribution.hpp"
#include "mcmotion/contact/friction.hpp"
#include "mcmotion/human/anthropometry.hpp"
#include "mcmotion/human/human_model.hpp"
#include "mcmotion/human/passive_moments.hpp"
#include "mcmotion/io/atomic_file.hpp"
#include "mcmotion/math/gauss_legendre.hpp"
#include "mcmotion/math/rotation.hpp"
#include "mcmotion/math/scalar.hpp"
#include "mcmotion/multibody/data.hpp"
#include "mcmotion/multibody/lock_joints.hpp"
#include "mcmotion/multibody/mjcf.hpp"
#include "mcmotion/multibody/model.hpp"
#include "mcmotion/multibody/passive_torques.hpp"
#include "mcmotion/multibody/sample_models.hpp"
#include "mcmotion/multibody/urdf.hpp"
#include "mcmotion/spatial/spatial.hpp"
#include "mcmotion/trajectory/trajectory.hpp"
#if __has_include(<ceres/jet.h>)
#include "mcmotion/algorithm/kinematics_derivatives.hpp"
#include "mcmotion/math/jet.hpp"
#endif
