#!/usr/bin/env bash
# The acceptance of `powderbench export liggghts`: the glass-bead heap without rolling friction
# (data/lab/heap_glass_beads_mu_r0.yaml) exported, run in LIGGGHTS 3.8 with `mpirun -np 2`,
# read back with `import liggghts` and measured with `measure heap`, next to powderbench's own
# run of the same config. LIGGGHTS comes from scripts/liggghts_env.sh (unpacked, not installed).
# Usage: bash scripts/liggghts_export_check.sh [OUTDIR] [NP]
set -euo pipefail
cd "$(dirname "$0")/.."
B=$PWD/build/app/powderbench
OUT=${1:-$PWD/liggghts_export_check}
NP=${2:-2}
CONFIG=data/lab/heap_glass_beads_mu_r0.yaml
mkdir -p "$OUT"
source scripts/liggghts_env.sh
find_liggghts
"$B" export liggghts "$CONFIG" -o "$OUT/deck" --duration 2.0
t0=$(date +%s)
(cd "$OUT/deck" && mpirun --allow-run-as-root --oversubscribe -np "$NP" -x LD_LIBRARY_PATH "$LIGGGHTS" -in in.liggghts \
   -log log.txt > out.txt)
t1=$(date +%s)
"$B" import liggghts "$OUT/deck/final.dump" --deck "$OUT/deck" -o "$OUT/liggghts_spheres.csv"
"$B" measure heap "$OUT/liggghts_spheres.csv" --width-mm 60 --z-max-mm 45 -o "$OUT/liggghts_heap.json"
"$B" heap "$CONFIG" -o "$OUT/pb_heap" --no-progress
t2=$(date +%s)
python3 - "$OUT" "$((t1 - t0))" "$((t2 - t1))" "$NP" <<'PY'
import json, sys
out, t_l, t_p, np = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4]
l = json.load(open(f"{out}/liggghts_heap.json"))
p = json.load(open(f"{out}/pb_heap/heap.json"))
for key in ("angle_of_repose_deg", "angle_of_repose_fit_deg", "heap_height"):
    print(f"{key:26s} LIGGGHTS {l[key]:.4g}  powderbench {p[key]:.4g}  difference {l[key] - p[key]:+.3g}")
print(f"wall time: LIGGGHTS (mpirun -np {np}) {t_l} s, powderbench {t_p} s")
PY
