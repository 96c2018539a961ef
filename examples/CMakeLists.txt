include(GNUInstallDirs)
add_executable(mcmotion_inverse_dynamics inverse_dynamics.cpp)
target_link_libraries(mcmotion_inverse_dynamics PRIVATE mcmotion::mcmotion mcmotion_build_flags)
# The example reads the project's own copy of the model.
target_compile_definitions(mcmotion_inverse_dynamics PRIVATE
  MCMOTION_DEFAULT_MODEL="${PROJECT_SOURCE_DIR}/tests/data/human38.urdf")

add_executable(mcmotion_planar_transfer planar_transfer.cpp)
target_link_libraries(mcmotion_planar_transfer PRIVATE mcmotion::mcmotion mcmotion_build_flags)
target_include_directories(mcmotion_planar_transfer PRIVATE ${MCMOTION_CERES_JET_INCLUDE_DIR})

# The planar transfer in three contact phases (seated, lifted, seated: docs/nlp.md "Phases").
add_executable(mcmotion_planar_phases planar_phases.cpp)
target_link_libraries(mcmotion_planar_phases PRIVATE mcmotion::mcmotion mcmotion_build_flags)
target_include_directories(mcmotion_planar_phases PRIVATE ${MCMOTION_CERES_JET_INCLUDE_DIR})

# The sitting pivot transfer study (the project's main job): needs nlohmann-json and CLI11 (Debian:
# nlohmann-json3-dev, libcli11-dev; scripts/install_deps.sh installs them).
find_package(nlohmann_json 3 CONFIG QUIET)
find_package(CLI11 CONFIG QUIET)
if(nlohmann_json_FOUND AND CLI11_FOUND)
  # sweep_command.cpp (sweeps, Slurm, merge) is its own translation unit: it needs no solver headers.
  add_executable(mcmotion-spt spt/mcmotion_spt.cpp spt/sweep_command.cpp)
  target_link_libraries(mcmotion-spt PRIVATE mcmotion::mcmotion mcmotion_build_flags nlohmann_json::nlohmann_json CLI11::CLI11)
  target_include_directories(mcmotion-spt PRIVATE ${MCMOTION_CERES_JET_INCLUDE_DIR})
  install(TARGETS mcmotion-spt RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  # `merge` draws the sweep's figures with plot_sweep.py found next to the program or in share/mcmotion.
  configure_file(spt/plot_sweep.py ${CMAKE_CURRENT_BINARY_DIR}/plot_sweep.py COPYONLY)
  configure_file(spt/atomic_write.py ${CMAKE_CURRENT_BINARY_DIR}/atomic_write.py COPYONLY)
  install(PROGRAMS spt/plot_sweep.py DESTINATION ${CMAKE_INSTALL_DATADIR}/mcmotion)
  install(FILES spt/atomic_write.py DESTINATION ${CMAKE_INSTALL_DATADIR}/mcmotion)
  set(MCMOTION_HAVE_SPT ON PARENT_SCOPE)
else()
  message(STATUS "mcmotion: nlohmann_json or CLI11 not found; the SPT study (mcmotion-spt) is not built")
endif()
