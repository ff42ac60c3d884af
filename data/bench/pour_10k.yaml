# DEM throughput benchmark (issue 3): 10,000 d = 1 mm spheres poured into a 30 x 16 x 60 mm box.
# `powderbench bench pour --spheres 10000` builds the same materials, box and time step in
# code (bodies start on a lattice so the bed settles sooner) and times the settled bed;
# `powderbench dem run data/bench/pour_10k.yaml` runs this file as a normal scenario.
seed: 1
gravity: [0, 0, -9.81]
time_step: {rayleigh_fraction: 0.2}   # ~3.4e-6 s
duration: 0.6
materials:
  glass: {density: 1000, shear_modulus: 1.0e7, poisson: 0.25}   # E = 2G(1+nu) = 25 MPa
interactions:
  - {pair: [glass, glass], restitution: 0.3, friction: 0.5, rolling_friction: 0.05}
shapes:
  bead: {sphere: 0.5e-3}
factories:
  - shape: bead
    material: glass
    count: 10000
    region: {box: {min: [0.0005, 0.0005, 0.02], max: [0.0295, 0.0155, 0.059]}}
    velocity: [0, 0, -0.5]
walls:
  - {box: {min: [0, 0, 0], max: [0.030, 0.016, 0.060]}, material: glass}
output: {every: 0.05, vtk: true, csv: false, checkpoint_every: 0.1}
