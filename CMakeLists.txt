cmake_minimum_required(VERSION 3.16)
project(mcmotion VERSION 0.1.0 LANGUAGES CXX)

# Header-only library: multi-contact motion generation with passive joints.
option(MCMOTION_BUILD_TESTS "Build the GoogleTest suite" ON)
option(MCMOTION_BUILD_BENCHMARKS "Build the Google Benchmark suite" ON)
option(MCMOTION_BUILD_EXAMPLES "Build the examples" ON)
option(MCMOTION_BUILD_APPS "Build and install the mcmotion-spt command line (apps/spt)" ON)
option(MCMOTION_NATIVE "Compile tests, examples and benchmarks with -march=native" OFF)
option(MCMOTION_EIGEN_ALWAYS_INLINE "Compile the project's binaries with Eigen's EIGEN_STRONG_INLINE as always_inline (cmake/mcmotion_eigen_always_inline.h)" ON)
option(MCMOTION_SANITIZE "Compile the project's binaries with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MCMOTION_BUILD_FUZZERS "Build the libFuzzer harnesses in fuzz/ (clang)" OFF)
set(MCMOTION_BUILD_PYTHON AUTO CACHE STRING "Build the Python module: AUTO (when pybind11, NumPy and Python's headers are found), ON, OFF")
set_property(CACHE MCMOTION_BUILD_PYTHON PROPERTY STRINGS AUTO ON OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(mcmotionDependencies)

add_library(mcmotion INTERFACE)
add_library(mcmotion::mcmotion ALIAS mcmotion)
target_compile_features(mcmotion INTERFACE cxx_std_17)
target_include_directories(mcmotion INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(mcmotion INTERFACE Eigen3::Eigen tinyxml2::tinyxml2 Threads::Threads mcmotion::ipopt)

# Flags for the project's own binaries (not propagated to users).
add_library(mcmotion_build_flags INTERFACE)
target_compile_options(mcmotion_build_flags INTERFACE -Wall -Wextra -Wpedantic)
# No floating-point contraction (FMA): GCC contracts a*b+c by default in C++, and where it does depends on
# inlining, so a refactor that changes no arithmetic changed the last bits of the Jacobian (docs/nlp.md,
# "Phases": one phase bit-identical before and after). Without contraction the bits follow the source.
target_compile_options(mcmotion_build_flags INTERFACE -ffp-contract=off)
if(MCMOTION_EIGEN_ALWAYS_INLINE AND NOT MCMOTION_SANITIZE)
  # Before any Eigen include: the portable build's exact Hessian 3x cheaper (benchmarks/README.md, "The
  # portable build"). Not in the sanitizer job's -O0 builds, where it would only cost compile time.
  target_compile_options(mcmotion_build_flags INTERFACE
    "SHELL:-include \"${CMAKE_CURRENT_SOURCE_DIR}/cmake/mcmotion_eigen_always_inline.h\"")
endif()
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  # GoogleTest's typed-test macros take an empty variadic argument
  target_compile_options(mcmotion_build_flags INTERFACE -Wno-gnu-zero-variadic-macro-arguments)
endif()
if(MCMOTION_NATIVE)
  # -Wno-maybe-uninitialized: false positives from GCC 12 inside its AVX-512 intrinsics headers.
  target_compile_options(mcmotion_build_flags INTERFACE -O3 -march=native -Wno-maybe-uninitialized)
endif()

if(MCMOTION_SANITIZE)
  # -fno-sanitize-recover: the first report fails the test (scripts/sanitize.sh, docs/reliability.md)
  set(mcmotion_sanitize_flags -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_compile_options(mcmotion_build_flags INTERFACE ${mcmotion_sanitize_flags})
  target_link_options(mcmotion_build_flags INTERFACE ${mcmotion_sanitize_flags})
endif()

# Fixtures shared by the tests, the benchmarks and the examples (tests/support: small motion problems and
# the seated humanoid).
add_library(mcmotion_test_support INTERFACE)
target_include_directories(mcmotion_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/tests/support
                           ${MCMOTION_CERES_JET_INCLUDE_DIR})

# The SPT study (apps/spt: the libraries mcmotion_spt_files and mcmotion_spt, which the tests, fuzzers and
# the Python module link, and with MCMOTION_BUILD_APPS the mcmotion-spt command line): needs nlohmann-json
# (Debian nlohmann-json3-dev; scripts/install_deps.sh installs it).
find_package(nlohmann_json 3 CONFIG QUIET)
if(nlohmann_json_FOUND)
  add_subdirectory(apps/spt)
else()
  message(STATUS "mcmotion: nlohmann_json not found; the SPT study (apps/spt) is not built")
endif()
if(MCMOTION_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
# Python bindings (python/, docs/python.md): need the SPT study's library for the study bindings.
set(MCMOTION_HAVE_PYTHON OFF)
if(NOT MCMOTION_BUILD_PYTHON STREQUAL "OFF")
  include(mcmotionPython)
  if(MCMOTION_PYTHON_FOUND AND TARGET mcmotion_spt)
    add_subdirectory(python)
    set(MCMOTION_HAVE_PYTHON ON)
  elseif(MCMOTION_BUILD_PYTHON STREQUAL "ON")
    message(FATAL_ERROR "MCMOTION_BUILD_PYTHON=ON: pybind11, NumPy, Python's headers or nlohmann-json not found "
                        "(Debian: python3-pybind11 python3-numpy python3-dev nlohmann-json3-dev)")
  else()
    message(STATUS "mcmotion: pybind11, NumPy or Python's headers not found; the Python module is not built")
  endif()
endif()
if(MCMOTION_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MCMOTION_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(MCMOTION_BUILD_FUZZERS)
  enable_testing()
  add_subdirectory(fuzz)
endif()

include(mcmotionInstall)
