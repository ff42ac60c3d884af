#!/usr/bin/env bash
# Builds (if needed) and runs the whole test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
# Tests run in parallel and each may start OpenMP threads: let idle threads sleep instead of
# spinning, or oversubscribed cores slow every test down several-fold.
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-PASSIVE}
ctest --test-dir build --output-on-failure -j "${PB_JOBS:-$(nproc)}"
