# Angle of repose vs size scale (the study's Table 6.1 trend), reduced to fit this machine:
# 2.6 g of 5-sphere TAED clumps (3,000 at scale 1.26 … 750 at scale 2) poured from a
# 8 × 8 mm feed above the centre of a 100 × 8 × 60 mm box (no funnel: its stem would not fit
# the 8 mm depth), so the largest scale still builds a heap ~10 diameters high.
#   powderbench heap data/lab/heap_taed_scale.yaml --sweep scale=1.26,1.587,2 -o taed_heap_scale
include: ../study/binary_bp_taed_clumps.yaml
seed: 1
time_step: {rayleigh_fraction: 0.25}
heap:
  box: {width: 0.100, depth: 0.008, height: 0.060, material: perspex}
  funnel: false
  feed_region: {min: [0.046, 0.0, 0.048], max: [0.054, 0.008, 0.058]}
  feed:
    - {shape: TAED, material: TAED, mass_rate: 0.005, total_mass: 0.0026}
  settle: {speed: 0.005, time: 0.1}
  max_time: 4
