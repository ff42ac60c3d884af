# The study's calibration 1 (§3.3.3, Table 3.1/3.2) for TAED: the rolling friction of TAED
# spheres (every TAED pair; only TAED–TAED and TAED–wall occur here) to the TAED angle of
# repose, 36.0° ± 1° (Table 3.1). The study found 0.082 in its full-size box.
calibrate:
  experiments:
    - test: heap
      config: heap_taed_spheres.yaml
      targets:
        - {quantity: angle_of_repose, value: 36.0, sigma: 1.0}
  parameters:
    - {path: "interactions[TAED,*].rolling_friction", bounds: [0.01, 0.3], start: 0.082}
  method: {strategy: surrogate, initial_design: 3, max_evaluations: 8}
  replicates: 1
