#!/usr/bin/env bash
# Sets everything up, builds the benchmarks with -O3 -march=native in ./build-bench and runs them.
# Extra arguments go to every benchmark binary (e.g. --benchmark_filter=Rnea).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
cmake -S . -B build-bench -DCMAKE_BUILD_TYPE=Release -DMCMOTION_NATIVE=ON -DMCMOTION_BUILD_TESTS=OFF > build-bench.log 2>&1 || { cat build-bench.log; exit 1; }
cmake --build build-bench -j "$(nproc)" --target mcmotion_bench_dynamics mcmotion_bench_trajectory mcmotion_bench_contact mcmotion_bench_nlp mcmotion_bench_phases mcmotion_bench_kkt mcmotion_bench_sweep
for b in dynamics trajectory contact nlp phases kkt sweep; do ./build-bench/benchmarks/mcmotion_bench_$b "$@"; done
