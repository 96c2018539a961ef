find_package(GTest REQUIRED)
include(GoogleTest)

# The core and parser tests the sanitizer job builds (scripts/sanitize.sh): ctest label "sanitize".
set(mcmotion_sanitizer_tests test_spatial test_joints test_kinematics test_dynamics test_closed_forms test_model test_io
    test_urdf test_urdf_hostile test_human test_isb_moments test_contact test_trajectory_basis test_trajectory_spline
    test_nlp test_hessian)
# Under the sanitizers these two run at -O1 (the rest at -O0, a third of -O1's compile time): their Jet
# derivative checks took 487 s for one humanoid Hessian test at -O0 (2.3 s in Release).
set(mcmotion_sanitizer_optimized test_nlp test_hessian)

# The whole transfer solved end to end: about 7 min alone on 2 cores, 25 min beside a study and a build.
set(mcmotion_long_tests test_spt_transfer)
# One executable per translation unit keeps the Jet instantiations spread out (2-core machine).
function(mcmotion_add_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE mcmotion::mcmotion mcmotion_build_flags mcmotion_test_support GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${MCMOTION_CERES_JET_INCLUDE_DIR})
  target_compile_definitions(${name} PRIVATE MCMOTION_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
  if(MCMOTION_SANITIZE AND name IN_LIST mcmotion_sanitizer_optimized)
    target_compile_options(${name} PRIVATE -O1)
  endif()
  if(name IN_LIST mcmotion_sanitizer_tests)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES LABELS sanitize)
  elseif(name IN_LIST mcmotion_long_tests)  # beyond CTest's default 1500 s when sharing the machine
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 3000)
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

foreach(t test_spatial test_joints test_dynamics test_dynamics_jet test_closed_forms test_kinematics
          test_jet_derivatives test_rnea_derivatives test_urdf test_urdf_hostile test_model test_io test_no_alloc
          test_trajectory_basis test_trajectory_spline test_contact test_contact_jet test_human test_isb_moments test_nlp test_row_layout test_posture test_taylor test_taylor_pipeline test_interval test_hessian test_phases test_phases_solve test_passive_torques test_passive_problem test_parameters test_condensed_kkt)
  mcmotion_add_test(${t})
endforeach()

if(MCMOTION_BUILD_EXAMPLES AND NOT MCMOTION_SANITIZE)
  # The worked example of phases runs to convergence (exit 0 only when Ipopt converged).
  add_test(NAME example_planar_phases COMMAND mcmotion_planar_phases)
endif()

if(MCMOTION_SANITIZE)
  # One target for the sanitizer job, so that its executables build in parallel (CMake's top-level
  # Makefile builds the targets named on one command line one after the other).
  add_custom_target(mcmotion_sanitizer_jobs)
  add_dependencies(mcmotion_sanitizer_jobs ${mcmotion_sanitizer_tests})
endif()

# Install the library into a scratch prefix and build a downstream project with find_package.
add_test(NAME install_and_find_package
  COMMAND ${CMAKE_COMMAND}
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/downstream_check
    -DDOWNSTREAM_DIR=${CMAKE_CURRENT_SOURCE_DIR}/downstream
    -DTEST_DATA_DIR=${CMAKE_CURRENT_SOURCE_DIR}/data
    -P ${CMAKE_CURRENT_SOURCE_DIR}/downstream/check_install.cmake)
set_tests_properties(install_and_find_package PROPERTIES TIMEOUT 600)

# The SPT study end to end (apps/spt: the study's library).
if(TARGET mcmotion_spt)
  mcmotion_add_test(test_spt)
  target_link_libraries(test_spt PRIVATE mcmotion_spt)
  mcmotion_add_test(test_spt_transfer)
  target_link_libraries(test_spt_transfer PRIVATE mcmotion_spt)
  target_compile_definitions(test_spt PRIVATE MCMOTION_SPT_DIR="${PROJECT_SOURCE_DIR}/apps/spt")
  mcmotion_add_test(test_spt_injury)
  target_link_libraries(test_spt_injury PRIVATE mcmotion_spt)
  target_compile_definitions(test_spt_injury PRIVATE MCMOTION_SPT_DIR="${PROJECT_SOURCE_DIR}/apps/spt")
  # Sweep files, cases and the merged summary (the files library alone: no solver).
  mcmotion_add_test(test_sweep)
  target_link_libraries(test_sweep PRIVATE mcmotion_spt_files)
endif()
if(TARGET mcmotion-spt)
  # The command line reports bad input with exit code 2 and a message, without crashing.
  add_test(NAME spt_cli_rejects_missing_config COMMAND mcmotion-spt --config ${CMAKE_CURRENT_BINARY_DIR}/no_such_file.json)
  set_tests_properties(spt_cli_rejects_missing_config PROPERTIES PASS_REGULAR_EXPRESSION "cannot open")
  # Hostile command lines and configurations: exit 2, a message naming the file and key, nothing written;
  # unwritable outputs: exit 3 with the results kept (tests/cli/spt_cli_hostile.sh).
  add_test(NAME spt_cli_hostile_input
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/spt_cli_hostile.sh $<TARGET_FILE:mcmotion-spt>
            ${CMAKE_CURRENT_BINARY_DIR}/spt_cli_hostile)
  set_tests_properties(spt_cli_hostile_input PROPERTIES TIMEOUT 600)
  add_test(NAME spt_cli_rejects_unknown_scenario COMMAND mcmotion-spt -s Sc9 -o ${CMAKE_CURRENT_BINARY_DIR}/spt_cli)
  set_tests_properties(spt_cli_rejects_unknown_scenario PROPERTIES PASS_REGULAR_EXPRESSION "unknown scenario 'Sc9'")
  # Sweeps (docs/sweeps.md): bad input exits 2 and writes nothing; --jobs runs, isolates failures, resumes,
  # stops cleanly and warm-starts; --slurm on a real single-node Slurm equals the local run (skipped, 77,
  # where no Slurm can start: not root, packages missing).
  set(_sweep ${CMAKE_CURRENT_SOURCE_DIR}/sweep)
  add_test(NAME spt_sweep_rejects_bad_input
    COMMAND bash ${_sweep}/sweep_hostile.sh $<TARGET_FILE:mcmotion-spt> ${CMAKE_CURRENT_BINARY_DIR}/sweep_hostile)
  add_test(NAME spt_sweep_local
    COMMAND bash ${_sweep}/test_sweep_local.sh $<TARGET_FILE:mcmotion-spt> ${CMAKE_CURRENT_BINARY_DIR}/sweep_local)
  add_test(NAME spt_sweep_slurm
    COMMAND bash ${_sweep}/test_sweep_slurm.sh $<TARGET_FILE:mcmotion-spt> ${CMAKE_CURRENT_BINARY_DIR}/sweep_slurm)
  set_tests_properties(spt_sweep_rejects_bad_input spt_sweep_local PROPERTIES TIMEOUT 600)
  set_tests_properties(spt_sweep_slurm PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77)
endif()

# The exported URDF read by urdfdom (the parser ROS tools use), when it is installed (scripts/install_deps.sh).
find_package(urdfdom CONFIG QUIET)
if(urdfdom_FOUND AND TARGET mcmotion_spt)
  mcmotion_add_test(test_urdf_urdfdom)
  target_link_libraries(test_urdf_urdfdom PRIVATE urdfdom::urdfdom_model mcmotion_spt)
endif()

# The exported MJCF read by MuJoCo (Debian libmujoco-dev), an independent engine: its inverse and forward
# dynamics and site placements against ours, and the SPT contact forces (multibody/mjcf.hpp).
# Not Debian's mujoco::mujoco CMake target: it names /usr/include/libqhull_r/, which exists only with
# libqhull-dev (not a dependency of libmujoco-dev), and CMake refuses a target with a missing folder.
find_path(MCMOTION_MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
find_library(MCMOTION_MUJOCO_LIBRARY mujoco)
if(MCMOTION_MUJOCO_INCLUDE_DIR AND MCMOTION_MUJOCO_LIBRARY AND TARGET mcmotion_spt)
  mcmotion_add_test(test_mjcf_mujoco)
  target_link_libraries(test_mjcf_mujoco PRIVATE ${MCMOTION_MUJOCO_LIBRARY} mcmotion_spt)
  target_include_directories(test_mjcf_mujoco PRIVATE ${MCMOTION_MUJOCO_INCLUDE_DIR})
else()
  message(STATUS "mcmotion: MuJoCo not found (Debian: libmujoco-dev); the MJCF test is not built")
endif()

# What a study writes for other tools, from a short study (Sc1 and Sc5, 3 iterations each): MuJoCo
# replays model.xml and the keyframes (spt_mujoco_replay); make_viewer.py writes the page and Debian's
# chromium draws it (tests/viewer/test_viewer.mjs, playwright-core from scripts/install_deps.sh; exit 77,
# a skip, only when chromium cannot start).
if(TARGET mcmotion-spt)
  set(_spt_out ${CMAKE_CURRENT_BINARY_DIR}/spt_outputs)
  add_test(NAME spt_outputs_study
    COMMAND bash -c "rm -rf \"$1\" && \"$0\" -s Sc1 -s Sc5 --max-iterations 3 -q -o \"$1\"; [ $? -le 1 ]"
            $<TARGET_FILE:mcmotion-spt> ${_spt_out})
  set_tests_properties(spt_outputs_study PROPERTIES FIXTURES_SETUP spt_outputs TIMEOUT 900)
  if(MCMOTION_MUJOCO_INCLUDE_DIR AND MCMOTION_MUJOCO_LIBRARY)
    add_executable(spt_mujoco_replay spt_mujoco_replay.cpp)
    target_link_libraries(spt_mujoco_replay PRIVATE ${MCMOTION_MUJOCO_LIBRARY} Eigen3::Eigen GTest::gtest_main)
    target_include_directories(spt_mujoco_replay PRIVATE ${MCMOTION_MUJOCO_INCLUDE_DIR})
    add_test(NAME spt_mujoco_replay COMMAND ${CMAKE_COMMAND} -E env MCMOTION_SPT_OUTPUTS=${_spt_out}
             $<TARGET_FILE:spt_mujoco_replay>)
    set_tests_properties(spt_mujoco_replay PROPERTIES FIXTURES_REQUIRED spt_outputs TIMEOUT 300)
  endif()
  find_package(Python3 COMPONENTS Interpreter QUIET)
  set(_py3 /usr/bin/python3)
  if(NOT EXISTS ${_py3})
    set(_py3 ${Python3_EXECUTABLE})
  endif()
  # The whole transfer's files and figures as scripts/main.sh makes them (2 iterations: the layout, not
  # the optimum; test_spt_transfer solves one): exit 1 (not accepted), the summaries and the four PNGs.
  set(_transfer_out ${CMAKE_CURRENT_BINARY_DIR}/spt_transfer_outputs)
  add_test(NAME spt_transfer_figures
    COMMAND bash -c "rm -rf \"$1\" && \"$0\" -q -s Sc5 --max-iterations 2 -o \"$1\" --transfer \"$1/transfer\"; rc=$?; [ $rc -eq 1 ] && \"$2\" \"$3\" \"$1/transfer\" \"$1\" && for f in transfer_summary.json transfer_summary.csv Sc5_summary.json Sc5_trajectory.csv Sc5_skeleton.csv Sc5_solution.json Sc5_motion.xml model.xml model.urdf viewer_scene.json transfer_forces.png fig3_transfer_arm_moments.png fig4_transfer_peak_hand_forces.png transfer_vs_lift_peaks.png; do [ -s \"$1/transfer/$f\" ] || { echo missing $f; exit 1; }; done"
            $<TARGET_FILE:mcmotion-spt> ${_transfer_out} ${_py3} ${PROJECT_SOURCE_DIR}/apps/spt/plot_transfer.py)
  set_tests_properties(spt_transfer_figures PROPERTIES TIMEOUT 600 FIXTURES_SETUP spt_transfer_outputs)
  add_test(NAME spt_transfer_viewer_page COMMAND ${_py3} ${PROJECT_SOURCE_DIR}/apps/spt/make_viewer.py ${_transfer_out}/transfer)
  set_tests_properties(spt_transfer_viewer_page PROPERTIES FIXTURES_REQUIRED spt_transfer_outputs
                       FIXTURES_SETUP spt_transfer_viewer TIMEOUT 300)
  add_test(NAME spt_viewer_page COMMAND ${_py3} ${PROJECT_SOURCE_DIR}/apps/spt/make_viewer.py ${_spt_out})
  set_tests_properties(spt_viewer_page PROPERTIES FIXTURES_REQUIRED spt_outputs FIXTURES_SETUP spt_viewer TIMEOUT 300)
  add_test(NAME spt_viewer_rejects_bad_input
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/viewer/make_viewer_hostile.sh ${_py3}
            ${PROJECT_SOURCE_DIR}/apps/spt/make_viewer.py ${_spt_out} ${CMAKE_CURRENT_BINARY_DIR}/viewer_hostile
            ${_transfer_out}/transfer)
  # After both pages are written: a copy of a folder must not catch a page's temporary file.
  set_tests_properties(spt_viewer_rejects_bad_input PROPERTIES
                       FIXTURES_REQUIRED "spt_outputs;spt_viewer;spt_transfer_outputs;spt_transfer_viewer"
                       FIXTURES_SETUP spt_viewer_odd TIMEOUT 300)
  find_program(MCMOTION_NODE node)
  if(MCMOTION_NODE)
    add_test(NAME spt_viewer_browser
      COMMAND ${MCMOTION_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/viewer/test_viewer.mjs ${_spt_out} ${_spt_out}/screenshots)
    set_tests_properties(spt_viewer_browser PROPERTIES FIXTURES_REQUIRED spt_viewer SKIP_RETURN_CODE 77 TIMEOUT 300)
    # The page of scenarios named 'constructor' and '__proto__' (written by make_viewer_hostile.sh).
    add_test(NAME spt_viewer_browser_odd_names
      COMMAND ${MCMOTION_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/viewer/test_viewer.mjs ${CMAKE_CURRENT_BINARY_DIR}/viewer_hostile/odd_names
              ${CMAKE_CURRENT_BINARY_DIR}/viewer_hostile/odd_names/screenshots)
    set_tests_properties(spt_viewer_browser_odd_names PROPERTIES FIXTURES_REQUIRED spt_viewer_odd SKIP_RETURN_CODE 77
                         TIMEOUT 300 RESOURCE_LOCK chromium)
    set_tests_properties(spt_viewer_browser PROPERTIES RESOURCE_LOCK chromium)
    add_test(NAME spt_transfer_viewer_browser
      COMMAND ${MCMOTION_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/viewer/test_viewer.mjs ${_transfer_out}/transfer
              ${_transfer_out}/transfer/screenshots)
    set_tests_properties(spt_transfer_viewer_browser PROPERTIES FIXTURES_REQUIRED spt_transfer_viewer
                         SKIP_RETURN_CODE 77 TIMEOUT 300 RESOURCE_LOCK chromium)
  else()
    message(STATUS "mcmotion: node not found (scripts/install_deps.sh installs it); the browser test is not registered")
  endif()
endif()

# The Python module (python/, docs/python.md): pytest against C++ reference values, finite differences,
# an SPT solve and the errors; then `cmake --install` of the module and an import from the prefix.
if(MCMOTION_HAVE_PYTHON)
  execute_process(COMMAND "${Python_EXECUTABLE}" -c "import pytest" RESULT_VARIABLE _pytest_rc OUTPUT_QUIET ERROR_QUIET)
  if(_pytest_rc EQUAL 0)
    add_executable(mcmotion_python_reference python/reference_values.cpp)
    target_link_libraries(mcmotion_python_reference PRIVATE mcmotion::mcmotion mcmotion_build_flags
                          nlohmann_json::nlohmann_json)
    target_include_directories(mcmotion_python_reference PRIVATE ${MCMOTION_CERES_JET_INCLUDE_DIR})
    add_dependencies(mcmotion_python_reference mcmotion_python)  # built with the module ("make all" order)
    set(_py_env PYTHONPATH=${CMAKE_BINARY_DIR}/python PYTHONDONTWRITEBYTECODE=1
        MCMOTION_REFERENCE=$<TARGET_FILE:mcmotion_python_reference> MCMOTION_TEST_DATA_DIR=${CMAKE_CURRENT_SOURCE_DIR}/data
        MCMOTION_SPT_DIR=${PROJECT_SOURCE_DIR}/apps/spt MCMOTION_TEST_WORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/python_work)
    if(TARGET mcmotion-spt)  # test_reproducible.py compares the module's bits with the CLI's
      list(APPEND _py_env MCMOTION_SPT_CLI=$<TARGET_FILE:mcmotion-spt>)
    endif()
    set(_pytest ${CMAKE_COMMAND} -E env ${_py_env} ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider)
    set(_py ${CMAKE_CURRENT_SOURCE_DIR}/python)
    add_test(NAME python_library COMMAND ${_pytest} ${_py}/test_reference.py ${_py}/test_dynamics.py
             ${_py}/test_model.py ${_py}/test_human_contact.py ${_py}/test_trajectory.py ${_py}/test_hostile.py)
    add_test(NAME python_spt COMMAND ${_pytest} ${_py}/test_spt.py ${_py}/test_example.py ${_py}/test_reproducible.py)
    set_tests_properties(python_library python_spt PROPERTIES TIMEOUT 900 LABELS python)
    add_test(NAME python_install
      COMMAND bash ${_py}/check_install.sh ${Python_EXECUTABLE} ${CMAKE_BINARY_DIR} ${CMAKE_INSTALL_PREFIX}
              ${MCMOTION_PYTHON_INSTALL_DIR} ${CMAKE_CURRENT_BINARY_DIR}/python_install)
    set_tests_properties(python_install PROPERTIES TIMEOUT 300 LABELS python)
  else()
    message(STATUS "mcmotion: pytest not found (Debian: python3-pytest); the Python tests are not registered")
  endif()
endif()
