# Ch. 4 binary heap, spheres model, at the study's scaling group 4 (diameter ×2, Table 6.1): the
# full box (191 × 16 × 200 mm) and the study's 32 g BP + 25 g TAED (Tables 3.1/4.2).
include: ../binary_bp_taed_spheres.yaml
seed: 1
time_step: {rayleigh_fraction: 0.25}
heap:
  scale: 2
  box: {width: 0.191, depth: 0.016, height: 0.200, material: perspex}
  funnel: {top_diameter: 0.075, outlet_diameter: 0.014, half_angle: 30, stem_length: 0.020, outlet_height: 0.200}
  feed:
    - {shape: BP,   material: BP,   mass_rate: 0.015, total_mass: 0.032}
    - {shape: TAED, material: TAED, mass_rate: 0.015, total_mass: 0.025}
  settle: {speed: 0.005, time: 0.1}
  max_time: 8
  segregation:   # the study's analysis (§3.4): 10 mm bins on the front view, eight 2 mm layers
    colours: {BP: "#f2f2f2", TAED: "#1f4fd1"}
    front_view: {px_per_mm: 10, bin_mm: 10, min_fill: 0.5, slab_mm: 2}
    layers: {thickness_mm: 2, bins_x: 10, bins_z: 5}
    whole: {bins: [7, 1, 3]}
