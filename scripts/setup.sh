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
echo "Outputs are in demo/ (open demo/peanut.clump.vtp in ParaView with a Sphere glyph scaled by 'diameter')."
