# Heap of 1 mm glass beads in a scaled-down thin box (60 × 8 × 50 mm) fed by a funnel.
#   powderbench heap data/lab/heap_glass_beads.yaml -o glass_heap
include: glass_beads.yaml
seed: 1
time_step: {rayleigh_fraction: 0.2}
heap:
  box: {width: 0.060, depth: 0.008, height: 0.050, material: perspex}
  funnel: {top_diameter: 0.030, outlet_diameter: 0.006, half_angle: 30, stem_length: 0.005, outlet_height: 0.045}
  feed:
    - {shape: bead, material: glass, mass_rate: 0.005, total_mass: 0.003}
  settle: {speed: 0.005, time: 0.1}
  max_time: 4
