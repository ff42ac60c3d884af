# Ch. 5 ternary heap (Table 5.1 masses 28.53 / 1.71 / 0.61 g at 18.5 / 1.1 / 0.4 g/s) in the
# full box, at the study's diameter scale 1.587 (Ch. 6: 4× the volume). Surface energies as in
# ../ternary_bp_taed_ep.yaml (the case's variants override them).
include: ../ternary_bp_taed_ep.yaml
seed: 1
time_step: {rayleigh_fraction: 0.25}
heap:
  scale: 1.587
  box: {width: 0.191, depth: 0.016, height: 0.200, material: perspex}
  funnel: {top_diameter: 0.075, outlet_diameter: 0.014, half_angle: 30, stem_length: 0.020, outlet_height: 0.200}
  feed:
    - {shape: BP,   material: BP,   mass_rate: 0.0185, total_mass: 0.02853}
    - {shape: TAED, material: TAED, mass_rate: 0.0011, total_mass: 0.00171}
    - {shape: EP,   material: EP,   mass_rate: 0.0004, total_mass: 0.00061}
  settle: {speed: 0.005, time: 0.1}
  max_time: 8
  segregation:
    colours: {BP: "#f2f2f2", TAED: "#1f4fd1", EP: "#d12f2f"}
    front_view: {px_per_mm: 10, bin_mm: 10, min_fill: 0.5, slab_mm: 2}
    layers: {thickness_mm: 2, bins_x: 10, bins_z: 5}
    whole: {bins: [7, 1, 3]}
