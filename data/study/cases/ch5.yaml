# Thesis Ch. 5: the ternary BP/TAED/EP heap with uncoated EP, EP coated with 2.5 wt % PEG
# (Γ EP–EP 0.25, EP–BP 0.037, EP–TAED 0.060 J/m²) and every EP surface energy 0.25 J/m²
# (§5.8–5.9, Fig. 5.10–5.13, 5.20).   powderbench study ch5 [--quick] -o study_ch5
title: "Ch. 5 — ternary BP/TAED/EP heap: uncoated, coated and very sticky EP"
chapter: ch5
thesis: ../thesis_results.yaml
variants:
  - name: uncoated
    label: uncoated EP
    config: ch5_heap.yaml
    quick_config: ch5_heap_quick.yaml
    set: {"interactions[EP,*].surface_energy": 0}
  - name: coated
    label: coated EP (2.5 wt % PEG)
    config: ch5_heap.yaml
    quick_config: ch5_heap_quick.yaml
  - name: sticky
    label: all EP surface energies 0.25 J/m²
    config: ch5_heap.yaml
    quick_config: ch5_heap_quick.yaml
    set: {"interactions[EP,EP].surface_energy": 0.25, "interactions[EP,BP].surface_energy": 0.25, "interactions[EP,TAED].surface_energy": 0.25}
compare:
  - {label: "angle of repose [°], uncoated EP", variant: uncoated, ours: heap.angle_of_repose_deg, thesis: angle_uncoated_deg}
  - {label: "angle of repose [°], coated EP", variant: coated, ours: heap.angle_of_repose_deg, thesis: angle_coated_deg}
  - {label: "TAED front-view CoV, uncoated EP", variant: uncoated, ours: heap.segregation.front_view.materials.TAED.cov, thesis: taed_cov_uncoated}
  - {label: "TAED front-view CoV, coated EP", variant: coated, ours: heap.segregation.front_view.materials.TAED.cov, thesis: taed_cov_coated}
  - {label: "EP front-view CoV cut by coating (1 − coated/uncoated)", variant: coated, reduction_from: uncoated, ours: heap.segregation.front_view.materials.EP.cov, thesis: ep_cov_reduction_by_coating}
  - {label: "CoV_r of EP, whole heap (number)", variant: uncoated, ours: heap.segregation.whole.materials.EP.number.cov_r, thesis: cov_r_whole_EP}
  - {label: "CoV_r of EP, front layer (number)", variant: uncoated, ours: heap.segregation.front_layer.materials.EP.number.cov_r, thesis: cov_r_front_layer_EP}
  - {label: "S_n of EP, whole heap (mass)", variant: sticky, ours: heap.segregation.whole.materials.EP.mass.s_n, thesis: sticky_s_n_EP}
  - {label: "CoV of EP, whole heap (mass)", variant: sticky, ours: heap.segregation.whole.materials.EP.mass.cov, thesis: sticky_cov_EP}
notes:
  - "Quick mode: 1 g in a 60 × 8 × 30 mm box, EP enriched to 10 wt % (84 / 6 / 10) so the heap holds about 80 EP and 40 TAED granules; the thesis' heap holds 1,401 EP among 640,000 particles. Its CoVs are dominated by the bins' counting noise (compare CoV_r)."
  - "Spheres of the sieve-cut mid sizes with the rolling friction of Table 5.1 stand in for the study's 5-sphere BP and TAED clumps."
  - "The surface energies are not re-scaled for the diameter scale 1.587 (the Cohesion-number scaling of docs/calibration.md would change them)."
