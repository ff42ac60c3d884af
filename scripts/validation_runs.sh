#!/usr/bin/env bash
# The runs behind docs/validation.md (about 1 h on 2 cores): the sensitivity trends of the
# study reproduced with our own clumps and spheres. Usage: bash scripts/validation_runs.sh [OUTDIR]
set -euo pipefail
cd "$(dirname "$0")/.."
B=$PWD/build/app/powderbench
OUT=${1:-$PWD/validation_out}
mkdir -p "$OUT"
S=data/lab/shapes
"$B" heap data/lab/heap_glass_beads.yaml --no-progress --sweep "interactions[*].rolling_friction=0.01,0.05,0.1" -o "$OUT/rolling_friction"
"$B" heap data/lab/heap_clump_sweep.yaml --no-progress \
  --sweep shapes.grain.clump=$S/ellipsoid_1.json,$S/ellipsoid_2.json,$S/ellipsoid_3.json,$S/ellipsoid_5.json,$S/ellipsoid_8.json \
  -o "$OUT/spheres_per_clump"
"$B" pack data/lab/pack_taed_scale.yaml --no-progress --sweep pack.scale=1,1.26,1.587,2 -o "$OUT/size_scale"
"$B" drop data/lab/drop_taed.yaml --no-progress --replicates 5 -o "$OUT/drop_taed"
"$B" discharge data/lab/discharge_glass_beads.yaml --no-progress -o "$OUT/discharge"
"$B" heap data/lab/heap_taed_scale.yaml --no-progress --sweep heap.scale=1.26,1.587,2 -o "$OUT/heap_size_scale"
