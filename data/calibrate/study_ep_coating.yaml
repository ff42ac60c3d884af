# The study's calibration 3 (§5.4.2, Fig. 5.6): the EP–EP surface energy of PEG-coated EP
# granules to the coated heap's angle of repose, 37.6° at 0.5 wt % PEG. The simulation runs EP
# at E_sim = 0.25 GPa (G = 100 MPa) while the granules have 1.6 GPa (Table 5.2), so the
# surface energy here is the measured-scale Γ: each run uses Γ_sim = Γ (E*_sim/E*_exp)^{2/5}
# (eq. 5.1, constant Cohesion number; ×0.476). The start is Γ = 2 γ_PEG = 0.086 J/m², the
# study's initial value (0.046 J/m² in its simulation, which gave 37.6°).
#   powderbench calibrate data/calibrate/study_ep_coating.yaml -o OUT
calibrate:
  experiments:
    - test: heap
      config: heap_ep_spheres.yaml
      measured_youngs_modulus: {EP: 1.6e9}   # Pa, Table 5.2
      targets:
        - {quantity: angle_of_repose, value: 37.6, sigma: 1.0}   # deg, 0.5 wt % PEG
  parameters:
    - {path: "interactions[EP,EP].surface_energy", bounds: [0.0, 0.1], start: 0.086}
  method: {strategy: surrogate, initial_design: 3, max_evaluations: 5}
  replicates: 1
