#!/usr/bin/env bash
# `kill -9` a calibration at several moments (mid-run too: the heap runs checkpoint in their
# run folders), `--resume` it, and compare with an uninterrupted one: the same history.
# Usage: kill_resume.sh POWDERBENCH
set -euo pipefail
PB=$1
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
{ cat "$(dirname "$0")/../support/beads_2mm.yaml"; cat <<'YAML'; } > "$dir/heap.yaml"
seed: 5
heap:
  box: {width: 0.05, depth: 0.016, height: 0.04, material: perspex}
  funnel: {top_diameter: 0.035, outlet_diameter: 0.013, stem_length: 0.004, outlet_height: 0.03}
  feed: [{shape: bead, material: glass, mass_rate: 0.05, total_mass: 0.002}]
  settle: {speed: 0.01, time: 0.05}
  max_time: 2.5
YAML
cat > "$dir/cal.yaml" <<'YAML'
calibrate:
  experiments:
    - test: heap
      config: heap.yaml
      targets: [{quantity: angle_of_repose, value: 14, sigma: 1.0}]
  parameters:
    - {path: "interactions[glass,glass].rolling_friction", bounds: [0.01, 0.3], start: 0.05}
  method: {strategy: surrogate, initial_design: 3, max_evaluations: 5}
  stop: {within_sigma: 0.001}
YAML
"$PB" -q calibrate "$dir/cal.yaml" --threads 1 -o "$dir/whole"
for delay in 0.7 1.9 3.1; do
  out="$dir/killed_$delay"
  "$PB" -q calibrate "$dir/cal.yaml" --threads 1 -o "$out" &
  pid=$!
  sleep "$delay"
  kill -9 "$pid" 2>/dev/null || true
  wait "$pid" 2>/dev/null || true
  "$PB" -q calibrate "$dir/cal.yaml" --threads 1 --resume -o "$out"
done
n=$(python3 "$(dirname "$0")/same_history.py" 5 "$dir/whole/history.jsonl" "$dir"/killed_*/history.jsonl)
echo "kill -9 and --resume: $n evaluations, identical to the uninterrupted history at 3 kill times"
