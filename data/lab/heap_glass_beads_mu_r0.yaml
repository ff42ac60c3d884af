# The glass-bead heap of heap_glass_beads.yaml without rolling friction: sliding friction,
# Hertz–Mindlin and restitution only, the contact physics powderbench and LIGGGHTS share
# exactly (their rolling-friction models differ; docs/validation.md). Twin of
# data/bench/liggghts_heap_glass_mu_r0.in.
include: heap_glass_beads.yaml
interactions:
  - {pair: [glass, glass],   restitution: 0.5, friction: 0.5, rolling_friction: 0.0}
  - {pair: [glass, perspex], restitution: 0.5, friction: 0.3, rolling_friction: 0.0}
heap:
  box: {width: 0.060, depth: 0.008, height: 0.050, material: perspex}
  funnel: {top_diameter: 0.030, outlet_diameter: 0.006, half_angle: 30, stem_length: 0.005, outlet_height: 0.045}
  feed:
    - {shape: bead, material: glass, mass_rate: 0.005, total_mass: 0.003}
  settle: {speed: 0.005, time: 0.1}
  max_time: 4
