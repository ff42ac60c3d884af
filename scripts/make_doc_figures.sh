#!/usr/bin/env bash
# Remakes the figures in docs/figures/ with the commands that write them (nothing drawn by
# hand): the binary heap's profile and outlet stream, its front-view concentration maps and
# 3D layer bars, the discharge curve, a clump-quality sweep and a two-point lab sweep.
# About 4 minutes on 2 cores. Usage: bash scripts/make_doc_figures.sh [WORKDIR]
set -euo pipefail
cd "$(dirname "$0")/.."
B=$PWD/build/app/powderbench
W=${1:-$(mktemp -d)}
F=$PWD/docs/figures
mkdir -p "$W" "$F"
"$B" heap data/lab/heap_binary_demo.yaml -o "$W/bin_heap" --no-progress
"$B" render "$W/bin_heap/spheres_final.csv" --region 0,0,0,60,8,16 --px-per-mm 20 --slab 0:2mm \
  --colours BP=#f2f2f2,TAED=#1f4fd1 -o "$W/bin_id.png"
"$B" image analyse "$W/bin_id.png" --bin-mm 5 --spheres "$W/bin_heap/spheres_final.csv" -o "$W/front.json"
"$B" image bins3d "$W/bin_heap/particles_final.csv" --bins 6x2x3 --region 0,0,0,60,8,16 -o "$W/bins3d.json"
"$B" discharge data/lab/discharge_glass_beads.yaml -o "$W/discharge" --no-progress
"$B" grain bumpy -o "$W/bumpy.stl" --triangles 8000
"$B" shape "$W/bumpy.stl" --sweep 1..16 -o "$W/bumpy.clump.json" > /dev/null
"$B" drop data/lab/drop_taed.yaml --sweep "interactions[*].restitution=0.3,0.5,0.7" -o "$W/drop_sweep" --no-progress
cp "$W/bin_heap/heap.png" "$F/heap_binary_profile.png"
cp "$W/bin_heap/outlet.png" "$F/heap_binary_outlet.png"
cp "$W/front_map_TAED.png" "$F/front_map_TAED.png"
cp "$W/bins3d.png" "$F/bins3d_layers.png"
cp "$W/discharge/discharge.png" "$F/discharge_glass.png"
cp "$W/bumpy.clump_sweep.png" "$F/shape_sweep_bumpy.png"
cp "$W/drop_sweep/drop_sweep_restitution.png" "$F/drop_sweep_restitution.png"
echo "figures in $F (work files in $W)"
