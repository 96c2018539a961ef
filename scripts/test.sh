#!/usr/bin/env bash
# Sets everything up and runs the whole test suite (CTest), then the sanitizer and fuzz jobs
# (scripts/sanitize.sh, docs/reliability.md).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
(cd build && ctest --output-on-failure -j "$(nproc)")
bash scripts/sanitize.sh
