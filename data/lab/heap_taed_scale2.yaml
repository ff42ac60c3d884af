# TAED heap at diameter scale 2 (thesis Table 6.1, scaling group 4: 6,025 particles, 17.6 g,
# packing density 428 kg/m³, angle of repose 32.8°; 1.1 h in the study's software for 1.5 s
# of process). 6,000 five-sphere clumps poured through the funnel into the full-size box.
#   powderbench heap data/lab/heap_taed_scale2.yaml -o taed_scale2     (also: bench heap)
include: ../study/binary_bp_taed_clumps.yaml
seed: 1
time_step: {rayleigh_fraction: 0.25}
heap:
  scale: 2
  box: {width: 0.191, depth: 0.016, height: 0.200, material: perspex}
  funnel: {top_diameter: 0.075, outlet_diameter: 0.014, half_angle: 30, stem_length: 0.020, outlet_height: 0.200}
  feed:
    - {shape: TAED, material: TAED, mass_rate: 0.015, total_mass: 0.02072}   # 6,000 clumps of 3.453 mg
  settle: {speed: 0.005, time: 0.1}
  max_time: 6
