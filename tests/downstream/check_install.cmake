# Configure + install mcmotion (headers and package config only) into a scratch prefix, then build and
# run a downstream project that uses find_package(mcmotion CONFIG REQUIRED).
file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed: ${ARGN}\n${out}\n${err}")
  endif()
endfunction()
run(${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${WORK_DIR}/lib -DCMAKE_INSTALL_PREFIX=${prefix}
    -DMCMOTION_BUILD_TESTS=OFF -DMCMOTION_BUILD_BENCHMARKS=OFF -DMCMOTION_BUILD_EXAMPLES=OFF -DMCMOTION_BUILD_APPS=OFF
    -DMCMOTION_BUILD_PYTHON=OFF)
run(${CMAKE_COMMAND} --install ${WORK_DIR}/lib)
run(${CMAKE_COMMAND} -S ${DOWNSTREAM_DIR} -B ${WORK_DIR}/app -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release)
run(${CMAKE_COMMAND} --build ${WORK_DIR}/app)
run(${WORK_DIR}/app/downstream_app ${TEST_DATA_DIR}/human38.urdf)
message(STATUS "downstream project built and ran against the installed mcmotion")
