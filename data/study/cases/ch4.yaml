# Thesis Ch. 4: the binary BP/TAED heap with clumped spheres and with spheres plus rolling
# friction, then 6 mm / 8 Hz vertical vibration (§4.3–4.4, Fig. 4.12–4.15).
#   powderbench study ch4 [--quick] [--replicates N] -o study_ch4
title: "Ch. 4 — binary BP/TAED heap: clumped spheres against spheres with rolling friction"
chapter: ch4
thesis: ../thesis_results.yaml
variants:
  - name: clumps
    label: clumped spheres
    config: ch4_heap_clumps.yaml
    quick_config: ch4_heap_clumps_quick.yaml
    vibrate: {amplitude: 0.006, frequency: 8, duration: 10, quick_duration: 0.5}
  - name: rolling
    label: spheres + rolling friction
    config: ch4_heap_spheres.yaml
    quick_config: ch4_heap_spheres_quick.yaml
    vibrate: {amplitude: 0.006, frequency: 8, duration: 10, quick_duration: 0.5}
compare:
  - {label: "front view CoV before vibration, BP", variant: clumps, ours: heap.segregation.front_view.materials.BP.cov, thesis: front_view_cov_before_BP}
  - {label: "front view CoV before vibration, TAED", variant: clumps, ours: heap.segregation.front_view.materials.TAED.cov, thesis: front_view_cov_before_TAED}
  - {label: "front view CoV before vibration, BP", variant: rolling, ours: heap.segregation.front_view.materials.BP.cov, thesis: front_view_cov_before_BP}
  - {label: "front view CoV before vibration, TAED", variant: rolling, ours: heap.segregation.front_view.materials.TAED.cov, thesis: front_view_cov_before_TAED}
  - {label: "front view CoV after vibration, BP", variant: clumps, ours: vibrated.front_view.materials.BP.cov, thesis: front_view_cov_after_BP}
  - {label: "front view CoV after vibration, TAED", variant: clumps, ours: vibrated.front_view.materials.TAED.cov, thesis: front_view_cov_after_TAED}
  - {label: "middle layer CoV (number), BP", variant: clumps, ours: heap.segregation.middle_layer.materials.BP.number.cov, thesis: middle_layer_cov}
  - {label: "middle layer CoV (number), TAED", variant: clumps, ours: heap.segregation.middle_layer.materials.TAED.number.cov, thesis: middle_layer_cov}
  - {label: "CoV_r front layer, TAED", variant: clumps, ours: heap.segregation.front_layer.materials.TAED.number.cov_r, thesis: cov_r_front_layer_clumps}
  - {label: "CoV_r front layer, TAED", variant: rolling, ours: heap.segregation.front_layer.materials.TAED.number.cov_r, thesis: cov_r_front_layer_rolling}
  - {label: "CoV_r front view, TAED", variant: clumps, ours: heap.segregation.front_view.materials.TAED.cov_r, thesis: cov_r_front_view_clumps}
notes:
  - "The shapes are shapegen clumps of synthetic grains (data/study/shapes), not the study's XRT scans; the thesis' front-view CoVs are the experiment's."
  - "The thesis reports the rolling-friction model ~35 % below experiment at the front and ~24 % below during vibration: compare the two variants' front-view rows."
