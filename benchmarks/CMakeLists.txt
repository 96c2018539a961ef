find_package(benchmark REQUIRED)
foreach(b bench_dynamics bench_trajectory bench_contact bench_nlp bench_phases)
  add_executable(mcmotion_${b} ${b}.cpp)
  target_link_libraries(mcmotion_${b} PRIVATE mcmotion::mcmotion mcmotion_build_flags benchmark::benchmark_main)
  target_include_directories(mcmotion_${b} PRIVATE ${MCMOTION_CERES_JET_INCLUDE_DIR})
  target_compile_definitions(mcmotion_${b} PRIVATE MCMOTION_MODEL_DIR="${PROJECT_SOURCE_DIR}/tests/data")
endforeach()
# The sweep task's setup (examples/spt/spt_sweep.hpp): needs nlohmann_json, as the study does.
find_package(nlohmann_json 3 CONFIG QUIET)
if(nlohmann_json_FOUND)
  add_executable(mcmotion_bench_sweep bench_sweep.cpp)
  target_link_libraries(mcmotion_bench_sweep PRIVATE mcmotion::mcmotion mcmotion_build_flags benchmark::benchmark_main
                        nlohmann_json::nlohmann_json)
  target_include_directories(mcmotion_bench_sweep PRIVATE ${MCMOTION_CERES_JET_INCLUDE_DIR}
                             ${PROJECT_SOURCE_DIR}/examples/spt)
endif()
