#!/usr/bin/env bash
# Installs dependencies, configures and builds (Release) in ./build. Extra arguments go to cmake --build.
# MCMOTION_BUILD_DIR (default build) and MCMOTION_CMAKE_ARGS (e.g. -DMCMOTION_NATIVE=ON) choose another
# build folder and configuration (scripts/main.sh builds the study in build-main with -march=native).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
dir="${MCMOTION_BUILD_DIR:-build}"
# shellcheck disable=SC2086  # MCMOTION_CMAKE_ARGS is a list of arguments
cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release ${MCMOTION_CMAKE_ARGS:-} > "$dir.log" 2>&1 || { cat "$dir.log"; exit 1; }
cmake --build "$dir" -j "$(nproc)" "$@"
