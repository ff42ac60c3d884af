# Ch. 6 agglomerated EP, case 2 (Table 6.3): the ternary heap at diameter scale 1.587 in
# the full box (the study's 92 / 5.6 / 2.4 wt %, 40 g).
include: ../agglomerated_ep_case2.yaml
seed: 1
time_step: {rayleigh_fraction: 0.25}
heap:
  box: {width: 0.191, depth: 0.016, height: 0.200, material: perspex}
  funnel: {top_diameter: 0.075, outlet_diameter: 0.014, half_angle: 30, stem_length: 0.020, outlet_height: 0.200}
  feed:
    - {shape: BP,   material: BP,   mass_rate: 0.0185, total_mass: 0.0370}
    - {shape: TAED, material: TAED, mass_rate: 0.0011, total_mass: 0.0022}
    - {shape: agglomerate, material: agglomerate, mass_rate: 0.0005, total_mass: 0.00095}
  settle: {speed: 0.005, time: 0.1}
  max_time: 8
  segregation:
    colours: {BP: "#f2f2f2", TAED: "#1f4fd1", agglomerate: "#d12f2f"}
    front_view: {px_per_mm: 10, bin_mm: 10, min_fill: 0.5, slab_mm: 2}
    layers: {thickness_mm: 2, bins_x: 10, bins_z: 5}
    whole: {bins: [7, 1, 3]}
