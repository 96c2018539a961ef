# The `mcmotion` Python extension (pybind11): one translation unit per topic so that they compile in
# parallel; the study bindings (bind_spt.cpp) link the study's library (apps/spt).
pybind11_add_module(mcmotion_python MODULE NO_EXTRAS
  src/module.cpp src/bind_spatial.cpp src/bind_model.cpp src/bind_algorithms.cpp src/bind_contact.cpp
  src/bind_human.cpp src/bind_trajectory.cpp src/bind_spt.cpp)
set_target_properties(mcmotion_python PROPERTIES OUTPUT_NAME mcmotion
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)  # importable from the build tree: PYTHONPATH=build/python
target_link_libraries(mcmotion_python PRIVATE mcmotion::mcmotion mcmotion_spt mcmotion_build_flags)
target_include_directories(mcmotion_python PRIVATE ${MCMOTION_CERES_JET_INCLUDE_DIR})
target_compile_definitions(mcmotion_python PRIVATE MCMOTION_VERSION="${PROJECT_VERSION}")
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC 12 false positives inside pybind11's Eigen type caster (fixed-size matrices it fills itself)
  target_compile_options(mcmotion_python PRIVATE -Wno-maybe-uninitialized)
endif()
install(TARGETS mcmotion_python LIBRARY DESTINATION ${MCMOTION_PYTHON_INSTALL_DIR} COMPONENT python)
