#!/usr/bin/env bash
# The sanitizer and fuzz jobs (docs/reliability.md), run by scripts/test.sh after the test suite:
# 1. the core and parser tests (tests/CMakeLists.txt, mcmotion_sanitizer_tests) built by clang with
#    AddressSanitizer + UndefinedBehaviorSanitizer and asserts on (no NDEBUG), in ./build-asan; the first
#    report fails;
# 2. the libFuzzer harnesses (fuzz/: URDF loader, SPT configuration reader): each replays its committed
#    corpus, then fuzzes for MCMOTION_FUZZ_SECONDS (default 60) s; a crash, sanitizer report, leak or failed
#    round trip fails (the input is kept as build-asan/fuzz/crash_*).
# -O0 for the tests (a third of -O1's compile time under the sanitizers), -O1 for the fuzzers (speed).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
dir=build-asan
cmake -S . -B "$dir" -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O0 -g1" \
  -DMCMOTION_SANITIZE=ON -DMCMOTION_BUILD_FUZZERS=ON -DMCMOTION_BUILD_PYTHON=OFF -DMCMOTION_BUILD_EXAMPLES=OFF -DMCMOTION_BUILD_APPS=OFF -DMCMOTION_BUILD_BENCHMARKS=OFF \
  -DMCMOTION_FUZZ_SECONDS="${MCMOTION_FUZZ_SECONDS:-60}" > "$dir.log" 2>&1 || { cat "$dir.log"; exit 1; }
cmake --build "$dir" -j "$(nproc)" --target mcmotion_sanitizer_jobs
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
cd "$dir" && ctest --output-on-failure -L 'sanitize|fuzz' -j "$(nproc)"
