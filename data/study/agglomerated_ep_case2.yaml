# Ternary mixture with agglomerated EP (EP core + BP shell), size scale 1.587 (thesis §6.5,
# Table 6.3, case 2). SI units.
# Table 6.3: 205,774 BP / 1,517 TAED / 537 agglomerates; 36.83 / 2.22 / 0.95 g;
# 92.0 / 5.6 / 2.4 wt %; shapes 5-sphere / 5-sphere / 21-sphere; agglomerate density 1704
# (total mass / total volume, §6.5); agglomerates behave like BP on their surface.
materials:
  BP:          {density: 780,  shear_modulus: 1.0e7, poisson: 0.25}   # Table 6.3
  TAED:        {density: 850,  shear_modulus: 1.0e7, poisson: 0.25}   # Table 6.3
  agglomerate: {density: 1704, shear_modulus: 1.0e7, poisson: 0.25}   # Table 6.3
  perspex:     {density: 1180, shear_modulus: 1.0e9, poisson: 0.25}   # Table 6.3 (wall)
interactions:
  # CoF, CoR: Table 6.3; rolling friction BP 0.10, TAED 0.01, agglomerate 0.10, Perspex 0.01 (Table 6.3).
  - {pair: [BP, BP],                   restitution: 0.20, friction: 0.62, rolling_friction: 0.10}
  - {pair: [BP, TAED],                 restitution: 0.30, friction: 0.69, rolling_friction: 0.10}
  - {pair: [BP, agglomerate],          restitution: 0.20, friction: 0.62, rolling_friction: 0.10}
  - {pair: [BP, perspex],              restitution: 0.28, friction: 0.42, rolling_friction: 0.10}
  - {pair: [TAED, TAED],               restitution: 0.32, friction: 0.75, rolling_friction: 0.01}
  - {pair: [TAED, agglomerate],        restitution: 0.20, friction: 0.75, rolling_friction: 0.10}
  - {pair: [TAED, perspex],            restitution: 0.32, friction: 0.36, rolling_friction: 0.01}
  - {pair: [agglomerate, agglomerate], restitution: 0.20, friction: 0.69, rolling_friction: 0.10}
  - {pair: [agglomerate, perspex],     restitution: 0.28, friction: 0.42, rolling_friction: 0.10}
shapes:
  BP:          {sphere: 0.367e-3}   # 462.5 µm × 1.587 / 2 (5-sphere clumps in the study)
  TAED:        {sphere: 0.734e-3}   # 925 µm × 1.587 / 2 (5-sphere clumps in the study)
  agglomerate: {clump: shapes/agglomerate_7.json}   # 7 spheres (21 in the study: shapegen found 7 distinct), 850–1000 µm × 1.587
