#!/usr/bin/env bash
# Configures (Release, Ninja) and builds powderbench into ./build.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${PB_JOBS:-$(nproc)}
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$jobs"
