#!/usr/bin/env bash
# Configures and builds GoS Studio into build/ (Release, Ninja, two jobs).
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build -j "${GOS_BUILD_JOBS:-2}"
