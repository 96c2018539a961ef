find_package(benchmark REQUIRED)
foreach(b bench_dynamics bench_trajectory bench_contact bench_nlp bench_phases bench_kkt)
  add_executable(mcmotion_${b} ${b}.cpp)
  target_link_libraries(mcmotion_${b} PRIVATE mcmotion::mcmotion mcmotion_build_flags mcmotion_test_support
                        benchmark::benchmark_main)
  target_include_directories(mcmotion_${b} PRIVATE ${MCMOTION_CERES_JET_INCLUDE_DIR})
  target_compile_definitions(mcmotion_${b} PRIVATE MCMOTION_MODEL_DIR="${PROJECT_SOURCE_DIR}/tests/data")
endforeach()
# The sweep task's setup (apps/spt: mcmotion/spt/sweep.hpp).
if(TARGET mcmotion_spt_files)
  add_executable(mcmotion_bench_sweep bench_sweep.cpp)
  target_link_libraries(mcmotion_bench_sweep PRIVATE mcmotion_spt_files mcmotion_build_flags benchmark::benchmark_main)
endif()
