#!/usr/bin/env bash
# A calibration under `mpirun -np 3` (rank 0 drives, two ranks evaluate) gives the same
# history as `--jobs 1` on one process. Usage: mpi_history.sh POWDERBENCH (an MPI build).
set -euo pipefail
PB=$1
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
{ cat "$(dirname "$0")/../support/beads_2mm.yaml"; cat <<'YAML'; } > "$dir/drop.yaml"
time_step: {rayleigh_fraction: 0.1}
drop: {shape: bead, material: glass, plate_material: perspex, height: 0.01}
YAML
cat > "$dir/cal.yaml" <<'YAML'
calibrate:
  experiments:
    - {test: drop, config: drop.yaml, targets: [{quantity: restitution, value: 0.62, sigma: 0.002}]}
  parameters:
    - {path: "interactions[glass,perspex].restitution", bounds: [0.2, 0.9], start: 0.3}
  method: {strategy: surrogate, initial_design: 4, max_evaluations: 8}
  stop: {within_sigma: 0.01}
YAML
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
"$PB" -q calibrate "$dir/cal.yaml" --jobs 1 -o "$dir/one"
mpirun --oversubscribe -np 3 "$PB" -q calibrate "$dir/cal.yaml" -o "$dir/mpi"
n=$(python3 "$(dirname "$0")/same_history.py" 8 "$dir/one/history.jsonl" "$dir/mpi/history.jsonl")
echo "mpi history: $n evaluations, identical to --jobs 1"
