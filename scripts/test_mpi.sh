#!/usr/bin/env bash
# Builds powderbench with Open MPI (-DPB_WITH_MPI=ON, into ./build-mpi) and checks that
# `mpirun -np 3 powderbench calibrate …` gives the same history as one process.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${PB_JOBS:-$(nproc)}
cmake -S . -B build-mpi -G Ninja -DCMAKE_BUILD_TYPE=Release -DPB_WITH_MPI=ON -DPB_BUILD_TESTS=OFF >/dev/null
cmake --build build-mpi -j "$jobs" --target powderbench
bash tests/calibrate/mpi_history.sh build-mpi/app/powderbench
