# Thesis Ch. 6, first part: size scaling of the TAED heap (Table 6.1, Fig. 6.4). The second
# part, round against agglomerated EP, is ch6_ep.yaml.
#   powderbench study ch6 [--quick] -o study_ch6
title: "Ch. 6 — size scaling of the TAED heap"
chapter: ch6
thesis: ../thesis_results.yaml
variants:
  - {name: group1, label: "TAED, diameter ×1", config: ch6_taed_heap.yaml, quick_config: ch6_taed_heap_quick.yaml, set: {heap.scale: 1}}
  - {name: group2, label: "TAED, diameter ×1.26", config: ch6_taed_heap.yaml, quick_config: ch6_taed_heap_quick.yaml, set: {heap.scale: 1.26}}
  - {name: group3, label: "TAED, diameter ×1.587", config: ch6_taed_heap.yaml, quick_config: ch6_taed_heap_quick.yaml, set: {heap.scale: 1.587}}
  - {name: group4, label: "TAED, diameter ×2", config: ch6_taed_heap.yaml, quick_config: ch6_taed_heap_quick.yaml, set: {heap.scale: 2}}
compare:
  - {label: "angle of repose [°], group 1", variant: group1, ours: heap.angle_of_repose_deg, thesis: angle_group1_deg}
  - {label: "angle of repose [°], group 4", variant: group4, ours: heap.angle_of_repose_deg, thesis: angle_group4_deg}
  - {label: "bulk density [kg/m³], group 1", variant: group1, ours: heap.bulk_density, thesis: density_group1}
  - {label: "bulk density [kg/m³], group 4", variant: group4, ours: heap.bulk_density, thesis: density_group4}
  - {label: "particles in the heap, group 4", variant: group4, ours: heap.run.inserted, thesis: particles_group4}
notes:
  - "Quick mode pours TAED spheres with rolling friction (not the study's clumps) into a smaller box without a funnel, so its angles and densities are not Table 6.1's."
