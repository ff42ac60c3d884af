# Ch. 6 size scaling: the TAED heap of Table 6.1 (5-sphere clumps, the full box, 20.7 g fed);
# the case sets heap.scale to each scaling group's diameter scale (1, 1.26, 1.587, 2).
include: ../binary_bp_taed_clumps.yaml
seed: 1
time_step: {rayleigh_fraction: 0.25}
heap:
  box: {width: 0.191, depth: 0.016, height: 0.200, material: perspex}
  funnel: {top_diameter: 0.075, outlet_diameter: 0.014, half_angle: 30, stem_length: 0.020, outlet_height: 0.200}
  feed:
    - {shape: TAED, material: TAED, mass_rate: 0.015, total_mass: 0.02072}
  settle: {speed: 0.005, time: 0.1}
  max_time: 6
