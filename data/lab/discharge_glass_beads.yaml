# Funnel discharge of 2 g of 1 mm glass beads through a 6 mm outlet (the heap funnel of
# heap_glass_beads.yaml): discharge time and mass flow rate.
include: glass_beads.yaml
seed: 1
time_step: {rayleigh_fraction: 0.2}
discharge:
  funnel: {top_diameter: 0.030, outlet_diameter: 0.006, half_angle: 30, stem_length: 0.005, outlet_height: 0.02, material: perspex}
  fill: [{shape: bead, material: glass, count: 1500}]
  settle: {speed: 0.005, time: 0.05}
  fill_time: 1.0
  max_time: 3
