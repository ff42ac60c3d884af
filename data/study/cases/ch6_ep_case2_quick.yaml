# Ch. 6 agglomerated EP, case 2, quick: 1 g in a 60 × 8 × 30 mm box, EP enriched to 10 wt %.
include: ../agglomerated_ep_case2.yaml
seed: 1
time_step: {rayleigh_fraction: 0.25}
heap:
  box: {width: 0.060, depth: 0.008, height: 0.030, material: perspex}
  funnel: {top_diameter: 0.030, outlet_diameter: 0.0075, half_angle: 30, stem_length: 0.004, outlet_height: 0.026, material: perspex}
  feed:
    - {shape: BP,   material: BP,   mass_rate: 0.004, total_mass: 0.00084}
    - {shape: TAED, material: TAED, mass_rate: 0.0003, total_mass: 0.00006}
    - {shape: agglomerate, material: agglomerate, mass_rate: 0.0005, total_mass: 0.00010}
  settle: {speed: 0.005, time: 0.1}
  max_time: 3
  segregation:
    colours: {BP: "#f2f2f2", TAED: "#1f4fd1", agglomerate: "#d12f2f"}
    front_view: {px_per_mm: 20, bin_mm: 5, min_fill: 0.5, slab_mm: 2}
    layers: {thickness_mm: 2, bins_x: 6, bins_z: 3}
    whole: {bins: [6, 1, 3]}
    min_particles: 5
