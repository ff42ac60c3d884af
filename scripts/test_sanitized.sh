#!/usr/bin/env bash
# The whole test suite built with AddressSanitizer and UndefinedBehaviorSanitizer (gcc,
# -DPB_SANITIZE=ON, in build-asan/). Any report fails the run. About 25 minutes on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPB_SANITIZE=ON > /dev/null
cmake --build build-asan -j"$(nproc)"
# Leaks: VTK, OSMesa and libgomp keep process-lifetime allocations; the suite checks errors.
export ASAN_OPTIONS=detect_leaks=0:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export OMP_WAIT_POLICY=PASSIVE
(cd build-asan && ctest -j"$(nproc)" --output-on-failure --timeout 1800)
