#!/usr/bin/env bash
# Restitution against the time step, both codes' schemes: one sphere (r = 0.5 mm, glass-like
# G = 10 MPa, nu = 0.25) hits a plane wall head on at v, no gravity, for e = 0.1 0.3 0.6 0.9,
# v = 0.1 0.5 2 m/s and dt = 2 %, 10 %, 20 % of the Rayleigh time (thesis eq. 3.3); each case
# from 8 start gaps k/8 v dt (the phase of the first contact step within dt). Prints, per
# code, dt and e, the largest and the mean |e_out/e - 1| over the speeds and phases. Codes:
# ours (normal_integration: substeps, the default), ours_verlet (one force evaluation per
# step), liggghts; CODES="ours" picks some, FRACS="0.04" other time steps (fractions of T_R),
# SPEEDS="2" other speeds [m/s].
# Usage: [CODES="ours ..."] [FRACS=...] [SPEEDS=...] scripts/restitution_vs_dt.sh [build dir]   (LIGGGHTS via scripts/liggghts_env.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
PB=$(realpath "${1:-build}")/app/powderbench
source scripts/liggghts_env.sh
find_liggghts
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
r=0.0005
TR=$(awk -v r=$r 'BEGIN { pi = atan2(0, -1); printf "%.12g", pi * r * sqrt(2500 / 1e7) / (0.1631 * 0.25 + 0.8766) }')

ours() {  # e v frac gap -> e_out
  local e=$1 v=$2 f=$3 gap=$4
  cat > "$work/s.yaml" <<EOF
seed: 1
normal_integration: ${NI:-substeps}
gravity: [0, 0, 0]
time_step: {rayleigh_fraction: $f}
duration: 0.0015
materials:
  glass: {density: 2500, shear_modulus: 1.0e7, poisson: 0.25}
interactions:
  - {pair: [glass, glass], restitution: $e, friction: 0.5}
shapes:
  bead: {sphere: $r}
particles:
  - {shape: bead, material: glass, position: [0, 0, $(awk -v r=$r -v g=$gap 'BEGIN { printf "%.15g", r + g }')], velocity: [0, 0, -$v]}
walls:
  - {plane: {point: [0, 0, 0], normal: [0, 0, 1]}, material: glass}
output: {every: 0, vtk: false, csv: true}
EOF
  "$PB" -q dem run "$work/s.yaml" -o "$work/out" >/dev/null
  awk -F, -v v=$v 'NR == 2 { printf "%.8g\n", $13 / v }' "$work/out/particles_final.csv"
}

liggghts() {  # e v frac gap -> e_out
  local e=$1 v=$2 f=$3 gap=$4
  local dt
  dt=$(awk -v t=$TR -v f=$f 'BEGIN { printf "%.12g", t * f }')
  cat > "$work/in.lig" <<EOF
atom_style granular
atom_modify map array
boundary f f f
newton off
communicate single vel yes
units si
region box block -0.002 0.002 -0.002 0.002 0 0.004 units box
create_box 1 box
neighbor 0.0001 bin
neigh_modify delay 0
fix m1 all property/global youngsModulus peratomtype 2.5e7
fix m2 all property/global poissonsRatio peratomtype 0.25
fix m3 all property/global coefficientRestitution peratomtypepair 1 $e
fix m4 all property/global coefficientFriction peratomtypepair 1 0.5
pair_style gran model hertz tangential history
pair_coeff * *
timestep $dt
fix w all wall/gran model hertz tangential history primitive type 1 zplane 0.0
create_atoms 1 single 0 0 $(awk -v r=$r -v g=$gap 'BEGIN { printf "%.15g", r + g }') units box
set group all diameter $(awk -v r=$r 'BEGIN { print 2 * r }') density 2500
velocity all set 0 0 -$v units box
fix integr all nve/sphere
thermo 100000
variable n equal ceil(0.0015/$dt)
run \${n}
variable vz equal vz[1]
print "VZ \${vz}"
EOF
  "$LIGGGHTS" -log none -echo none -in "$work/in.lig" 2>/dev/null | awk -v v=$v '/^VZ/ { printf "%.8g\n", $2 / v }'
}

ours_verlet() { NI=verlet ours "$@"; }  # one force evaluation per step, as LIGGGHTS

for code in ${CODES:-ours ours_verlet liggghts}; do
  echo "| $code: dt / T_R | e = 0.1 | e = 0.3 | e = 0.6 | e = 0.9 |"
  echo "|---|---|---|---|---|"
  for f in ${FRACS:-0.02 0.1 0.2}; do
    row="| $(awk -v f=$f 'BEGIN { printf "%g %%", 100 * f }')"
    for e in 0.1 0.3 0.6 0.9; do
      errs=""
      for v in ${SPEEDS:-0.1 0.5 2}; do
        for k in 0 1 2 3 4 5 6 7; do
          gap=$(awk -v k=$k -v v=$v -v t=$TR -v f=$f 'BEGIN { printf "%.12g", (k + 0.5) / 8 * v * t * f }')
          out=$($code $e $v $f $gap)
          errs+=" $(awk -v o=$out -v e=$e 'BEGIN { d = o / e - 1; printf "%.6g", d < 0 ? -d : d }')"
        done
      done
      row+=" | $(echo $errs | awk '{ m = 0; s = 0; for (i = 1; i <= NF; ++i) { s += $i; if ($i > m) m = $i } printf "%.1f %% (mean %.1f %%)", 100 * m, 100 * s / NF }')"
    done
    echo "$row |"
  done
  echo
done
