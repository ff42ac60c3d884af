# A small binary BP/TAED heap (spheres with the study's calibrated rolling friction,
# Tables 3.2/4.1) in a 60 × 8 × 50 mm box: the demo of scripts/setup.sh (about 2 min on 2
# cores), followed by render + image analyse + image bins3d.
include: ../study/binary_bp_taed_spheres.yaml
seed: 1
time_step: {rayleigh_fraction: 0.25}
heap:
  box: {width: 0.060, depth: 0.008, height: 0.050, material: perspex}
  funnel: {top_diameter: 0.030, outlet_diameter: 0.007, half_angle: 30, stem_length: 0.005, outlet_height: 0.045, material: perspex}
  feed:
    - {shape: BP,   material: BP,   mass_rate: 0.004, total_mass: 0.0006}
    - {shape: TAED, material: TAED, mass_rate: 0.004, total_mass: 0.0006}
  settle: {speed: 0.005, time: 0.1}
  max_time: 3
  # The study's analysis of the final heap (docs/lab.md): front view as the camera sees it,
  # four 2 mm layers across the depth, the whole heap; files in <out>/segregation/.
  segregation:
    colours: {BP: "#f2f2f2", TAED: "#1f4fd1"}
    front_view: {px_per_mm: 20, bin_mm: 5, min_fill: 0.5, slab_mm: 2}
    layers: {thickness_mm: 2, bins_x: 6, bins_z: 3}
    whole: {bins: [6, 1, 3]}
