# libFuzzer harnesses (clang only), with ASan and UBSan: the URDF loader, the SPT configuration reader,
# the solution-file reader and the sweep-file reader.
# Each gets two tests: replaying its committed corpus, and fuzzing for MCMOTION_FUZZ_SECONDS from it
# (new inputs go to the build folder, never into the repository). docs/reliability.md: running longer.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "MCMOTION_BUILD_FUZZERS needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14")
endif()
set(MCMOTION_FUZZ_SECONDS 60 CACHE STRING "seconds each fuzz test runs")
set(fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)

function(mcmotion_add_fuzzer name corpus)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE mcmotion::mcmotion)
  target_compile_options(${name} PRIVATE ${fuzz_flags} -O1 -g)
  target_link_options(${name} PRIVATE ${fuzz_flags})
  target_include_directories(${name} PRIVATE ${MCMOTION_CERES_JET_INCLUDE_DIR} ${ARGN})
  set(seeds ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${corpus})
  set(found ${CMAKE_CURRENT_BINARY_DIR}/found_${corpus})
  if(TARGET mcmotion_sanitizer_jobs)
    add_dependencies(mcmotion_sanitizer_jobs ${name})
  endif()
  add_test(NAME ${name}_replay_corpus COMMAND ${name} -runs=0 ${seeds})
  set_tests_properties(${name}_replay_corpus PROPERTIES LABELS fuzz)
  add_test(NAME ${name}_fuzz
    COMMAND ${name} -max_total_time=${MCMOTION_FUZZ_SECONDS} -timeout=20 -rss_limit_mb=3000 -max_len=20000
            -dict=${CMAKE_CURRENT_SOURCE_DIR}/${corpus}.dict -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/crash_${name}_
            -print_final_stats=1 ${found} ${seeds})
  # libFuzzer writes new inputs into the first folder: make it before the run
  set_tests_properties(${name}_fuzz PROPERTIES FIXTURES_REQUIRED ${name}_dir TIMEOUT 900 LABELS fuzz
    ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1;UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
  add_test(NAME ${name}_make_dir COMMAND ${CMAKE_COMMAND} -E make_directory ${found})
  set_tests_properties(${name}_make_dir PROPERTIES FIXTURES_SETUP ${name}_dir LABELS fuzz)
endfunction()

mcmotion_add_fuzzer(fuzz_urdf urdf)
# The study's readers: the library mcmotion_spt_files (apps/spt), compiled with the fuzzers' coverage.
if(NOT TARGET mcmotion_spt_files)
  message(FATAL_ERROR "MCMOTION_BUILD_FUZZERS: the SPT study's library needs nlohmann-json (nlohmann-json3-dev)")
endif()
foreach(f config solution sweep)
  mcmotion_add_fuzzer(fuzz_spt_${f} spt_${f})
  target_link_libraries(fuzz_spt_${f} PRIVATE mcmotion_spt_files)
endforeach()
