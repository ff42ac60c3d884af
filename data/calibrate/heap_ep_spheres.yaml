# Enzyme-placebo (EP) granules as 650 µm spheres (the 600–700 µm sieve cut, Table 5.1/5.2)
# with the study's simulation properties (ternary_bp_taed_ep.yaml: G = 100 MPa, ν = 0.25,
# i.e. E_sim = 0.25 GPa against the granules' 1.6 GPa; μ 0.75, μr 0.05, e 0.1), heaped in a
# scaled-down thin box (50 × 8 × 40 mm, 1.2 g ≈ 3,600 granules) so a run takes minutes here.
# Fed from an 8 × 8 mm region above the centre, not through a funnel: coated EP at the
# 0.5 wt % surface energy arches in a funnel outlet that fits this 8 mm deep box (a 5 mm one
# passed 643 of 3,600 granules and then held). The EP–EP surface energy is what the coating changes (§5.4.2); this
# file leaves the included value, so set it: --set 'interactions[EP,EP].surface_energy=0'.
include: ../study/ternary_bp_taed_ep.yaml
seed: 1
time_step: {rayleigh_fraction: 0.2}
heap:
  box: {width: 0.050, depth: 0.008, height: 0.040, material: perspex}
  funnel: false
  feed_region: {min: [0.021, 0.0, 0.030], max: [0.029, 0.008, 0.038]}
  feed:
    - {shape: EP, material: EP, mass_rate: 0.006, total_mass: 0.0012}
  settle: {speed: 0.01, time: 0.05}   # a cohesive heap creeps: 1 cm/s rms is at rest here
  max_time: 1.5
