#!/usr/bin/env bash
# Sets everything up and runs the main job: for now, inverse dynamics of the humanoid for a random state.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh --target mcmotion_inverse_dynamics
./build/examples/mcmotion_inverse_dynamics "$@"
