#!/usr/bin/env bash
# DEM throughput against LIGGGHTS 3.8 on the same settled bed (issue 3): LIGGGHTS runs
# data/bench/liggghts_pour_10k.in on one process, powderbench runs `bench pour` on 1 and 2
# threads, in alternating rounds (this kind of VM drifts between fast and slow phases, so
# only rows taken back to back compare). Prints each round and the per-core ratio.
# Needs a build (scripts/build.sh); LIGGGHTS comes from scripts/liggghts_env.sh.
# Usage: bash scripts/liggghts_bench.sh [ROUNDS=3] [OUTDIR=liggghts_bench]
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/liggghts_env.sh
find_liggghts
B=$PWD/build/app/powderbench
ROUNDS=${1:-3}
OUT=$(realpath -m "${2:-liggghts_bench}")
mkdir -p "$OUT"
unset OMP_WAIT_POLICY  # sleeping threads would make the 2-thread row measure wake-ups
best_loop_rate() {  # LIGGGHTS log: best atom-steps/s over the timed `run` blocks (all but the first)
  awk '/^Loop time of/ {n++; if (n > 1) { r = $12 * $9 / $4; if (r > best) best = r } } END {printf "%.4g", best}' "$1"
}
echo "round  LIGGGHTS(1 proc)  powderbench(1 thread)  powderbench(2 threads)  ratio per core"
for r in $(seq "$ROUNDS"); do
  (cd "$OUT" && "$LIGGGHTS" -in "$OLDPWD/data/bench/liggghts_pour_10k.in" -log "liggghts_$r.log" > /dev/null)
  lg=$(best_loop_rate "$OUT/liggghts_$r.log")
  "$B" bench pour --threads 1,2 --repeat 5 --steps 1000 --bed "$OUT/bed10k.ckpt" --json "$OUT/powderbench_$r.json" > "$OUT/powderbench_$r.txt"
  read -r p1 p2 < <(python3 -c "import json,sys; r=json.load(open(sys.argv[1])); print(*('%.4g' % x['sphere_steps_per_s'] for x in r['rows']))" "$OUT/powderbench_$r.json")
  printf "%5d  %16s  %21s  %22s  %14.2f\n" "$r" "$lg" "$p1" "$p2" "$(python3 -c "print($p1 / $lg)")"
done
