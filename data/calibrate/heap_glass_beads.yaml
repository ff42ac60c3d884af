# Calibrate the rolling friction and friction of the 1 mm glass beads (data/lab) to an angle
# of repose and a heap bulk density. The targets here are illustrative: put your measured
# values and their uncertainty (e.g. the spread of repeated lab heaps) in their place.
calibrate:
  experiments:
    - test: heap
      config: ../lab/heap_glass_beads.yaml
      targets:
        - {quantity: angle_of_repose, value: 24.0, sigma: 1.0}   # deg
        - {quantity: bulk_density, value: 1450, sigma: 30}       # kg/m³
  parameters:
    - {path: "interactions[glass,glass].rolling_friction", bounds: [0.01, 0.3], start: 0.05}
    - {path: "interactions[glass,*].friction", bounds: [0.2, 0.9]}
  method: {strategy: surrogate, initial_design: 6, max_evaluations: 16}
  replicates: 2
  stop: {within_sigma: 1.0}
