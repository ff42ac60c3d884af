# Ch. 6 size scaling, quick: 1.2 g of TAED spheres (rolling friction, Table 3.2) poured from a
# feed above the centre of a 100 × 8 × 60 mm box (2,800 particles at scale 1 … 350 at 2).
include: ../binary_bp_taed_spheres.yaml
seed: 1
time_step: {rayleigh_fraction: 0.25}
heap:
  box: {width: 0.100, depth: 0.008, height: 0.060, material: perspex}
  funnel: false
  feed_region: {min: [0.046, 0.0, 0.048], max: [0.054, 0.008, 0.058]}
  feed:
    - {shape: TAED, material: TAED, mass_rate: 0.005, total_mass: 0.0012}
  settle: {speed: 0.005, time: 0.1}
  max_time: 4
