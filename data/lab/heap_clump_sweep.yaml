# Angle of repose vs spheres per clump (the study's Fig. 3.10 check): 700 ellipsoidal grains
# (d_v 1.5 mm, 2:1.4:1 synthetic ellipsoid) as shapegen clumps of N spheres, in a
# 50 × 10 × 40 mm box. The clumps: shapes/ellipsoid_N.json (`powderbench grain ellipsoid
# --dv-mm 1.5`, then `shape --spheres N`; IoU 0.68, 0.82, 0.85, 0.89, 0.94 for N = 1, 2, 3, 5, 8).
#   powderbench heap data/lab/heap_clump_sweep.yaml --sweep shape:grain=data/lab/shapes/ellipsoid_1.json,… -o sweep
seed: 1
time_step: {rayleigh_fraction: 0.25}
materials:
  grain:   {density: 1000, shear_modulus: 1.0e7, poisson: 0.25}
  perspex: {density: 1190, shear_modulus: 1.0e8, poisson: 0.25}
interactions:
  - {pair: [grain, grain],   restitution: 0.3, friction: 0.6, rolling_friction: 0.01}
  - {pair: [grain, perspex], restitution: 0.3, friction: 0.4, rolling_friction: 0.01}
shapes:
  grain: {clump: shapes/ellipsoid_5.json}
heap:
  box: {width: 0.050, depth: 0.010, height: 0.040, material: perspex}
  funnel: {top_diameter: 0.030, outlet_diameter: 0.009, half_angle: 30, stem_length: 0.005, outlet_height: 0.036}
  feed:
    - {shape: grain, material: grain, mass_rate: 0.005, total_mass: 0.00124}
  settle: {speed: 0.005, time: 0.1}
  max_time: 4
