# TAED as 938 µm spheres (d_v, Table 3.1) heaped in the scaled-down thin box (60 × 8 × 50 mm)
# of data/lab/heap_glass_beads.yaml: the heap the study's sphere calibration (§3.3.3) uses,
# at a size that runs in minutes here.
include: ../study/binary_bp_taed_spheres.yaml
seed: 1
time_step: {rayleigh_fraction: 0.2}
heap:
  box: {width: 0.060, depth: 0.008, height: 0.050, material: perspex}
  funnel: {top_diameter: 0.030, outlet_diameter: 0.0065, half_angle: 30, stem_length: 0.005, outlet_height: 0.045}
  feed:
    - {shape: TAED, material: TAED, mass_rate: 0.0025, total_mass: 0.0015}
  settle: {speed: 0.005, time: 0.1}
  max_time: 4
