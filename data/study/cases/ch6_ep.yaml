# Thesis Ch. 6, second part: the ternary heap with round EP (case 1) and with agglomerated EP
# (case 2) (§6.5, Tables 6.2–6.3, Fig. 6.9–6.12).
#   powderbench study ch6_ep [--quick] -o study_ch6_ep
title: "Ch. 6 — round against agglomerated EP in the ternary heap"
chapter: ch6
thesis: ../thesis_results.yaml
variants:
  - {name: ep_round, label: "ternary, round EP (case 1)", config: ch6_ep_case1.yaml, quick_config: ch6_ep_case1_quick.yaml}
  - {name: ep_agglomerated, label: "ternary, agglomerated EP (case 2)", config: ch6_ep_case2.yaml, quick_config: ch6_ep_case2_quick.yaml}
compare:
  - {label: "EP front-view CoV cut by agglomeration (1 − agglomerated/round)", variant: ep_agglomerated, reduction_from: ep_round, ours: heap.segregation.front_view.materials.agglomerate.cov, reference_ours: heap.segregation.front_view.materials.EP.cov, thesis: ep_cov_reduction_agglomerated}
notes:
  - "Quick mode: 1 g in a 60 × 8 × 30 mm box, EP enriched to 10 wt % so a small heap holds about 80 EP granules."
