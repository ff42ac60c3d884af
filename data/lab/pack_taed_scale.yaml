# Packing density vs size scale (the study's Table 6.1 trend): 1.5 g of 5-sphere TAED clumps
# poured into a 16 mm cylinder at diameter scales 1, 1.26, 1.587, 2 (fixed mass, so fewer,
# larger particles and a relatively thicker wall layer at larger scales).
#   powderbench pack data/lab/pack_taed_scale.yaml --sweep scale=1,1.26,1.587,2 -o taed_scale
include: ../study/binary_bp_taed_clumps.yaml
seed: 1
time_step: {rayleigh_fraction: 0.25}
pack:
  cylinder: {diameter: 0.016, height: 0.05, material: perspex}
  feed: [{shape: TAED, material: TAED, mass_rate: 0.1, total_mass: 0.0015}]
  pour_height: 0.04
  core_margin: 0.004
  settle: {speed: 0.005, time: 0.05}
  max_time: 3
