# Dependencies of the header-only library, all from Debian packages.
# Ceres is used only for its header <ceres/jet.h>: never link Ceres::ceres (it drags in
# the static libceres, glog and gflags). The header needs nothing but Eigen.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(tinyxml2 REQUIRED CONFIG)
find_path(MCMOTION_CERES_JET_INCLUDE_DIR ceres/jet.h)
if(NOT MCMOTION_CERES_JET_INCLUDE_DIR)
  message(FATAL_ERROR "ceres/jet.h not found: install libceres-dev")
endif()
find_package(Threads REQUIRED)
include(${CMAKE_CURRENT_LIST_DIR}/mcmotionIpopt.cmake)
