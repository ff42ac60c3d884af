# The study's calibration 2 (Table 6.1, scaling group 4): the TAED stand-in clump (a 5-sphere
# shapegen clump of a synthetic grain, data/study/shapes/taed_5.json) heaped at diameter
# scale 2 in the study's full-size 191 × 16 × 200 mm box (data/lab/heap_taed_scale2.yaml:
# 6,000 clumps, ≈ 15 min a run on 2 threads here), calibrated to the study's simulated angle
# of repose and heap packing density for that group: 32.8° and 428 kg/m³. With the study's
# Table 4.1 values (μr 0.01 for clumps) our rounder stand-in gives ≈ 26° and 509 kg/m³.
# Rolling friction of every TAED pair and the TAED–TAED sliding friction (Table 4.1: 0.76).
#   powderbench calibrate data/calibrate/study_taed_clump.yaml --jobs 2 -o OUT
calibrate:
  experiments:
    - test: heap
      config: ../lab/heap_taed_scale2.yaml
      targets:
        - {quantity: angle_of_repose, value: 32.8, sigma: 1.0}   # deg, Table 6.1 group 4
        - {quantity: bulk_density, value: 428, sigma: 10}        # kg/m³, Table 6.1 group 4
  parameters:
    - {path: "interactions[TAED,*].rolling_friction", bounds: [0.01, 0.3], start: 0.1}
    - {path: "interactions[TAED,TAED].friction", bounds: [0.5, 1.0], start: 0.76}
  method: {strategy: surrogate, initial_design: 4, max_evaluations: 5}
  replicates: 1
  stop: {within_sigma: 1.0}
