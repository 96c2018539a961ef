#!/usr/bin/env bash
# Installs the Debian packages mcmotion needs (only those missing). Run as root or with sudo.
# libopenblas0-serial: the BLAS/LAPACK behind libblas.so.3 and liblapack.so.3 (Debian's alternatives give it
# priority over ATLAS and the reference BLAS); single-threaded, so its results do not depend on a thread count.
set -euo pipefail
pkgs=(g++ clang-14 libfuzzer-14-dev libclang-rt-14-dev cmake make pkg-config ccache libeigen3-dev libceres-dev libtinyxml2-dev liburdfdom-dev coinor-libipopt-dev liblapack-dev libblas-dev libopenblas0-serial dpkg-dev libgtest-dev libbenchmark-dev nlohmann-json3-dev libcli11-dev python3-matplotlib python3-pil python3-numpy python3-dev python3-pybind11 python3-pytest libmujoco-dev libjs-three chromium slurmctld slurmd slurm-client munge)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
sudo=""
[ "$(id -u)" -ne 0 ] && sudo="sudo"
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y --no-install-recommends -o DPkg::Lock::Timeout=600 "${missing[@]}"
fi
# Ipopt's internal headers for the condensed KKT solver (from Debian's source package; nothing installed).
bash "$(dirname "$0")/fetch_ipopt_headers.sh"
# Node.js and playwright-core (pinned in tests/viewer/package-lock.json) for the viewer's browser test:
# it drives Debian's /usr/bin/chromium and never downloads a browser.
if ! command -v npm >/dev/null 2>&1; then
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y --no-install-recommends -o DPkg::Lock::Timeout=600 nodejs npm
fi
viewer_test="$(cd "$(dirname "$0")/.." && pwd)/tests/viewer"
if [ ! -f "$viewer_test/node_modules/playwright-core/package.json" ]; then
  (cd "$viewer_test" && npm ci --no-audit --no-fund --loglevel=error)
fi
