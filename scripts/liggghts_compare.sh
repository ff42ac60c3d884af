#!/usr/bin/env bash
# Runs the LIGGGHTS 3.8 twins of the glass-bead heap and pack (data/bench/liggghts_*.in) and
# measures their final states with powderbench's own code (`powderbench measure`), next to
# powderbench's runs of data/lab/heap_glass_beads.yaml and pack_glass_beads.yaml.
# LIGGGHTS comes from scripts/liggghts_env.sh (Debian's package, unpacked, not installed).
# Usage: bash scripts/liggghts_compare.sh [OUTDIR]
set -euo pipefail
cd "$(dirname "$0")/.."
B=$PWD/build/app/powderbench
OUT=${1:-$PWD/liggghts_compare}
mkdir -p "$OUT"
source scripts/liggghts_env.sh
find_liggghts
dump_to_csv() {  # LIGGGHTS custom dump (id type x y z radius) -> particle,material,x,y,z,r
  awk 'BEGIN{print "particle,material,x,y,z,r"} /ITEM: ATOMS/{on=1; next} on && NF==6 {print $1",glass,"$3","$4","$5","$6}' "$1" > "$2"
}
(cd data/bench && "$LIGGGHTS" -in liggghts_heap_glass.in -log "$OUT/liggghts_heap.log" > /dev/null && mv liggghts_heap_glass.dump "$OUT/")
dump_to_csv "$OUT/liggghts_heap_glass.dump" "$OUT/liggghts_heap_spheres.csv"
"$B" measure heap "$OUT/liggghts_heap_spheres.csv" --width-mm 60 --z-max-mm 45 -o "$OUT/liggghts_heap.json"
(cd data/bench && "$LIGGGHTS" -in liggghts_pack_glass.in -log "$OUT/liggghts_pack.log" > /dev/null && mv liggghts_pack_glass.dump "$OUT/")
dump_to_csv "$OUT/liggghts_pack_glass.dump" "$OUT/liggghts_pack_spheres.csv"
"$B" measure pack "$OUT/liggghts_pack_spheres.csv" --radius-mm 8 --margin-mm 3 -o "$OUT/liggghts_pack.json"
"$B" heap data/lab/heap_glass_beads.yaml -o "$OUT/pb_heap" --no-progress
"$B" pack data/lab/pack_glass_beads.yaml -o "$OUT/pb_pack" --no-progress
echo "LIGGGHTS heap: $(grep -m1 angle_of_repose_fit_deg "$OUT/liggghts_heap.json")"
echo "powderbench heap: $(grep -m1 angle_of_repose_fit_deg "$OUT/pb_heap/heap.json")"
echo "LIGGGHTS pack: $(grep -m1 solid_fraction_core "$OUT/liggghts_pack.json")"
echo "powderbench pack: $(grep -m1 solid_fraction_core "$OUT/pb_pack/pack.json")"
