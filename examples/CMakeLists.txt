include(GNUInstallDirs)
add_executable(mcmotion_inverse_dynamics inverse_dynamics.cpp)
target_link_libraries(mcmotion_inverse_dynamics PRIVATE mcmotion::mcmotion mcmotion_build_flags)
# The example reads the project's own copy of the model.
target_compile_definitions(mcmotion_inverse_dynamics PRIVATE
  MCMOTION_DEFAULT_MODEL="${PROJECT_SOURCE_DIR}/tests/data/human38.urdf")

add_executable(mcmotion_planar_transfer planar_transfer.cpp)
target_link_libraries(mcmotion_planar_transfer PRIVATE mcmotion::mcmotion mcmotion_build_flags mcmotion_test_support)
target_include_directories(mcmotion_planar_transfer PRIVATE ${MCMOTION_CERES_JET_INCLUDE_DIR})

# The planar transfer in three contact phases (seated, lifted, seated: docs/nlp.md "Phases").
add_executable(mcmotion_planar_phases planar_phases.cpp)
target_link_libraries(mcmotion_planar_phases PRIVATE mcmotion::mcmotion mcmotion_build_flags mcmotion_test_support)
target_include_directories(mcmotion_planar_phases PRIVATE ${MCMOTION_CERES_JET_INCLUDE_DIR})
