# TAED size scaling (thesis §6.4, Table 6.1): heaps of TAED particles at four diameter scales.
# Reference values for `docs/validation.md`, not a scenario. Use the `heap.scale` key of a
# lab config to run them (data/lab/heap_taed_scale.yaml).
table: "6.1"
scale:            [1, 1.26, 1.587, 2]            # diameter scale
volume_scale:     [1, 2, 4, 8]
heap_volume_m3:   [3.24e-5, 3.64e-5, 3.92e-5, 4.12e-5]
heap_mass_kg:     [0.0143, 0.0159, 0.0170, 0.0176]
packing_density:  [443, 438, 433, 428]           # kg/m³
angle_of_repose:  [31.2, 31.2, 31.6, 32.8]       # degrees
particles:        [39165, 21779, 11598, 6025]
study_cpu_hours:  [18, 9, 4, 1.1]                # for 1.5 s of process
