# A small scenario touching most keys: a bead and a 2-sphere clump dropped on a vibrating
# Perspex plate inside a box, plus a factory. Runs in a few seconds:
#   powderbench dem run data/examples/drop_and_roll.yaml -o drop_out
seed: 42
gravity: [0, 0, -9.81]
time_step: {rayleigh_fraction: 0.2}
duration: 0.05
materials:
  grain: {density: 1000, shear_modulus: ….0e7, poisson: 0.25}
  perspex: {density: 1190, shear_modulus: 1.0e8, poisson: 0.25}
interactions:
  - {pair: [grain, grain], restitution: 0.5, friction: 0.5, rolling_friction: 0.01}
  - {pair: [grain, perspex], restitution: 0.5, friction: 0.3, rolling_friction: 0.01}
shapes:
  bead: {sphere: 0.5e-3}
  duo: {spheres: [[-0.3e-3, 0, 0, 0.45e-3], [0.3e-3, 0, 0, 0.45e-3]]}
particles:
  - {shape: bead, material: grain, position: [0, 0, 0.003], velocity: [0.05, 0, 0]}
  - {shape: duo, material: grain, position: [0.002, 0, 0.004], orientation: [5.92388, 0, 0.38268, 0]}
factories:
  - {shape: bead, material: grain, count: 50, region: {box: {min: [-0.004, -0.004, 0.006], max: [0.004, 0.004, 0.012]}}, start: 0.005}
walls:
  - {box: {min: [-0.005, -0.005, 0], max: [0.005, 0.005, 0.02]}, material: perspex}
  - name: shaker
    plane: {point: [0, 0, 0.0005], normal: [0, 0, 1]}
    material: perspex
    motion: {type: vibrate, amplitude: 0.0002, frequency: 50, axis: [0, 0, 1], start: 0.02}
output: {every: 0.01, vtk: true, csv: true, checkpoint_every: 0.02}
