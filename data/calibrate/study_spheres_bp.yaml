# The study's calibration 1 (§3.3.3, Table 3.1/3.2): the rolling friction of BP spheres
# (every BP pair, as the study's Table 3.2 uses one value for BP–BP and BP–wall) to the BP
# angle of repose, 33.0° ± 1° (Table 3.1). The study found 0.064 in its full-size box.
calibrate:
  experiments:
    - test: heap
      config: heap_bp_spheres.yaml
      targets:
        - {quantity: angle_of_repose, value: 33.0, sigma: 1.0}
  parameters:
    - {path: "interactions[BP,*].rolling_friction", bounds: [0.01, 0.3], start: 0.064}
  method: {strategy: surrogate, initial_design: 3, max_evaluations: 8}
  replicates: 1
