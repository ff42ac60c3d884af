# 3,000 glass beads (d = 1 mm) poured into a 16 mm cylinder from 30 mm: bulk density and solid
# fraction in the core. Twin of data/bench/liggghts_pack_glass.in.
#   powderbench pack data/lab/pack_glass_beads.yaml -o glass_pack
include: glass_beads.yaml
seed: 1
time_step: {rayleigh_fraction: 0.2}
pack:
  cylinder: {diameter: 0.016, height: 0.04, material: perspex}
  feed: [{shape: bead, material: glass, count: 3000}]
  pour_height: 0.03
  core_margin: 0.003
  settle: {speed: 0.005, time: 0.05}
  max_time: 2
