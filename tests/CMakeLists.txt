find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per translation unit keeps the Jet instantiations spread out (2-core machine).
function(mcmotion_add_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE mcmotion::mcmotion mcmotion_build_flags GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${MCMOTION_CERES_JET_INCLUDE_DIR})
  target_compile_definitions(${name} PRIVATE MCMOTION_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

foreach(t test_spatial test_joints test_dynamics test_dynamics_jet test_closed_forms test_kinematics
          test_jet_derivatives test_urdf test_model test_no_alloc
          test_trajectory_basis test_trajectory_spline test_contact test_contact_jet test_human test_nlp test_posture)
  mcmotion_add_test(${t})
endforeach()

# Install the library into a scratch prefix and build a downstream project with find_package.
add_test(NAME install_and_find_package
  COMMAND ${CMAKE_COMMAND}
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/downstream_check
    -DDOWNSTREAM_DIR=${CMAKE_CURRENT_SOURCE_DIR}/downstream
    -DTEST_DATA_DIR=${CMAKE_CURRENT_SOURCE_DIR}/data
    -P ${CMAKE_CURRENT_SOURCE_DIR}/downstream/check_install.cmake)
set_tests_properties(install_and_find_package PROPERTIES TIMEOUT 600)
