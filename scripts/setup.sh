#!/usr/bin/env bash
# Installs every Debian 12 package gantryplan uses, then configures and builds a Release tree.
# Idempotent; run as root on a fresh Debian 12 machine.
#   scripts/setup.sh            install + build (build dir: ./build)
#   SKIP_APT=1 scripts/setup.sh build only
set -euo pipefail
cd "$(dirname "$0")/.."

PACKAGES=(
  build-essential cmake pkg-config git
  libeigen3-dev libgtest-dev libgmock-dev libbenchmark-dev
  nlohmann-json3-dev libcli11-dev
  libompl-dev libfcl-dev libccd-dev liboctomap-dev libassimp-dev
  libboost-serialization-dev libboost-filesystem-dev libboost-system-dev
  libboost-program-options-dev
  libtorch-dev libopenblas0-pthread libgloo-dev
  coinor-libcbc-dev coinor-libcgl-dev coinor-libclp-dev coinor-libosi-dev coinor-libcoinutils-dev
  libtbb-dev
  python3-dev pybind11-dev python3-numpy python3-pytest
  python3-venv python3-pip python3-setuptools python3-wheel  # the Python package's install test
  clang-format  # scripts/check-format.sh (git clang-format-14), run by the test suite
  zlib1g-dev chromium  # the plan viewer's browser test: headless page load, PNG decoding
)

if [[ "${SKIP_APT:-0}" != "1" ]]; then
  missing=()
  for p in "${PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if ((${#missing[@]})); then
    echo "setup: installing ${#missing[@]} packages: ${missing[*]}"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    apt-get install -y -qq --no-install-recommends "${missing[@]}"
  else
    echo "setup: all Debian packages present"
  fi
fi

BUILD_DIR="${BUILD_DIR:-build}"
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release
cmake --build "$BUILD_DIR" -j"$(nproc)"
