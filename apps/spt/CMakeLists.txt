# The sitting pivot transfer study, the project's main application (docs/spt.md): two compiled libraries
# (namespace mcmotion::spt) and the mcmotion-spt command line. The tests, benchmarks, fuzzers and the
# Python module link the libraries instead of compiling the study's code again.
include(GNUInstallDirs)

# The study's files: configuration, solution files and sweeps (read, checked, written; sweep cases run as
# processes). No solver: the fuzzers and the sweep tests link this one alone.
add_library(mcmotion_spt_files STATIC
  src/config.cpp src/files.cpp src/solution_file.cpp src/sweep.cpp src/sweep_summary.cpp src/sweep_run.cpp)
# The study: scenario problems, solves, measurements, outputs and the scene for MuJoCo and the viewer.
add_library(mcmotion_spt STATIC src/problem.cpp src/injury.cpp src/objectives.cpp src/outputs.cpp src/scene.cpp src/study.cpp src/transfer.cpp
  src/transfer_study.cpp)
add_library(mcmotion::spt_files ALIAS mcmotion_spt_files)
add_library(mcmotion::spt ALIAS mcmotion_spt)
target_include_directories(mcmotion_spt_files PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           ${MCMOTION_CERES_JET_INCLUDE_DIR})
target_link_libraries(mcmotion_spt_files PUBLIC mcmotion::mcmotion nlohmann_json::nlohmann_json
                      PRIVATE mcmotion_build_flags)
target_link_libraries(mcmotion_spt PUBLIC mcmotion_spt_files PRIVATE mcmotion_build_flags)
foreach(lib mcmotion_spt_files mcmotion_spt)
  # Position-independent: the Python extension links them. Without semantic interposition GCC still
  # inlines within each source file as it did when these were headers.
  set_target_properties(${lib} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(${lib} PRIVATE -fno-semantic-interposition)
  endif()
endforeach()
if(MCMOTION_BUILD_FUZZERS)
  # The fuzzers' coverage must reach the readers they drive (libFuzzer links in the fuzzers themselves).
  target_compile_options(mcmotion_spt_files PRIVATE -fsanitize=fuzzer-no-link -O1 -g)
endif()

# The command line (needs CLI11, Debian libcli11-dev); sweep_command.cpp (sweeps, Slurm, merge) is apart
# from the study's command.
if(NOT MCMOTION_BUILD_APPS)
  return()
endif()
find_package(CLI11 CONFIG QUIET)
if(CLI11_FOUND)
  add_executable(mcmotion-spt cli/mcmotion_spt.cpp cli/sweep_command.cpp)
  target_link_libraries(mcmotion-spt PRIVATE mcmotion_spt mcmotion_build_flags CLI11::CLI11)
  install(TARGETS mcmotion-spt RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  # `merge` draws the sweep's figures with plot_sweep.py found next to the program or in share/mcmotion.
  configure_file(plot_sweep.py ${CMAKE_CURRENT_BINARY_DIR}/plot_sweep.py COPYONLY)
  configure_file(atomic_write.py ${CMAKE_CURRENT_BINARY_DIR}/atomic_write.py COPYONLY)
  install(PROGRAMS plot_sweep.py DESTINATION ${CMAKE_INSTALL_DATADIR}/mcmotion)
  install(FILES atomic_write.py DESTINATION ${CMAKE_INSTALL_DATADIR}/mcmotion)
else()
  message(STATUS "mcmotion: CLI11 not found (Debian: libcli11-dev); the mcmotion-spt command line is not built")
endif()
