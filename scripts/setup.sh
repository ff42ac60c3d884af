#!/usr/bin/env bash
# Newcomer's first command: install dependencies, build, and run a real demo.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
mkdir -p demo
echo
echo "== demo: a two-lobed (peanut) grain, 60k triangles, as a tomography scan would give =="
./build/app/powderbench grain peanut -o demo/peanut.stl
echo
echo "== demo: medial-axis sphere clump with 10 spheres, all exports =="
./build/app/powderbench shape demo/peanut.stl --spheres 10 --export csv,liggghts,yade,edem,vtk -o demo/peanut.clump.json
echo
echo "== demo: quality vs number of spheres (1..6) =="
./build/app/powderbench -q shape demo/peanut.stl --sweep 1..6 -o demo/peanut.sweep.json
echo
echo "== demo: a DEM run — beads and clumps dropped into a box on a vibrating plate =="
./build/app/powderbench dem run data/examples/drop_and_roll.yaml -o demo/drop_out --no-progress
echo
echo "== demo: an off-screen picture of the final state (OSMesa) =="
./build/app/powderbench render demo/drop_out/spheres_final.csv --px-per-mm 40 --mode shaded -o demo/drop_out/final.png
echo
echo "== demo: a binary BP/TAED heap (spheres, Table 4.1), then the segregation analysis =="
B=./build/app/powderbench
$B heap data/lab/heap_binary_demo.yaml -o demo/heap --no-progress
$B render demo/heap/spheres_final.csv --region 0,0,0,60,8,16 --px-per-mm 20 --mode shaded \
   --colours BP=#f2f2f2,TAED=#1f4fd1 -o demo/heap/front_shaded.png
$B render demo/heap/spheres_final.csv --region 0,0,0,60,8,16 --px-per-mm 20 --slab 0:2mm \
   --colours BP=#f2f2f2,TAED=#1f4fd1 -o demo/heap/front_id.png
$B image analyse demo/heap/front_id.png --bin-mm 5 --spheres demo/heap/spheres_final.csv -o demo/heap/front_analysis.json
$B image bins3d demo/heap/particles_final.csv --bins 6x2x3 --region 0,0,0,60,8,16 -o demo/heap/bins3d.json
echo
echo "Outputs are in demo/: open demo/peanut.clump.vtp (Glyph: Sphere, scale by 'diameter') or"
echo "demo/drop_out/spheres.pvd (Glyph: Sphere, scale by 'radius', factor 2) in ParaView;"
echo "the heap: demo/heap/heap.json (angle of repose), front_shaded.png, front_analysis.json (CoV, S_n)."
