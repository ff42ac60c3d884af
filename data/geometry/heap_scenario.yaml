# The study's heap test as a plain `dem run` scenario on the STL geometry of this folder:
# the 191 × 16 × 200 mm Perspex box (open top) and the default funnel above its centre
# (75 mm mouth, 60° cone, 10 mm stem bore, 20 mm stem, outlet at 200 mm; the study gives no
# funnel dimensions — `powderbench geometry --help` makes others). BP and TAED spheres of
# Table 4.1 are fed into the funnel at 10 g/s each. `powderbench heap` runs the same set-up
# with its own stop criterion and measurements; this file is for custom studies.
#   powderbench dem run data/geometry/heap_scenario.yaml -o heap_run
include: ../study/binary_bp_taed_spheres.yaml
seed: 1
time_step: {rayleigh_fraction: 0.2}
duration: 4.0
walls:
  - {name: box, mesh: heap_box.stl, units: mm, material: perspex}
  - {name: funnel, mesh: funnel.stl, units: mm, material: perspex}
factories:   # inside the upper cone (funnel axis at x = 95.5 mm, y = 8 mm)
  - {shape: BP,   material: BP,   mass_rate: 0.010, total_mass: 0.032,
     region: {box: {min: [0.0845, -0.003, 0.252], max: [0.1065, 0.019, 0.273]}}}
  - {shape: TAED, material: TAED, mass_rate: 0.010, total_mass: 0.025,
     region: {box: {min: [0.0845, -0.003, 0.252], max: [0.1065, 0.019, 0.273]}}}
domain: {min: [-0.01, -0.05, -0.01], max: [0.2, 0.07, 0.3]}
output: {every: 0.1, vtk: true, csv: true, checkpoint_every: 0.5}
